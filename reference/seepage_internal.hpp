#pragma once
// Internal to the seepage reference's translation units (not part of reference/seepage.hpp): the number
// format of the case errors (§5.1, §7.2), NonConvergence messages and progress lines (§3.3, §5.2).
#include <iomanip>
#include <sstream>
#include <string>

namespace isph::reference::internal {

inline std::string format(double value, int precision = 4) {
  std::ostringstream s;
  s << std::setprecision(precision) << value;
  return s.str();
}

}  // namespace isph::reference::internal
