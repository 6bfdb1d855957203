#pragma once
#include <ostream>

namespace isph {

/// `isph schemes`: the registered schemes of the step (isph/schemes/registry.cpp) with their roles,
/// citations and case keys; with `markdown` the case-key table docs/case-format.md carries.
int list_schemes(bool markdown, std::ostream &out);

}  // namespace isph
