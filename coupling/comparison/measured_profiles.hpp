#pragma once
// Measured free-surface profiles η(x) at given times (benchmarks.md §3.3): one text file per time,
// '#' lines are comments, every other non-blank line is "x eta" in metres. What `isph compare`
// scores a run against (benchmarks.md §3.6).
//
// The digitised Liu (1999) profiles step back in x by up to 3 mm where the surface drops down a
// dam face (t = 1.6 s); a step back within the digitisation noise (5 mm) is read as a vertical face
// and kept in file order. Anything else out of order is an error, as is a file that is missing,
// holds no points, or has a line that is not two finite numbers.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/geometry/vec.hpp"

namespace isph {

/// A defect of a data file: what() is one line "FILE:LINE: message" (or "FILE: message").
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MeasuredProfile {
  double time;               ///< [s]
  std::filesystem::path file;
  std::vector<Vec2> points;  ///< (x, η) in file order [m]
};

/// The largest step back in x read as a vertical face: the digitisation noise of benchmarks.md §3.3.
constexpr double profile_face_allowance = 5e-3;

/// Reads one profile. Throws DataError.
MeasuredProfile read_measured_profile(const std::filesystem::path &file, double time);

/// η(x) of a profile by linear interpolation between neighbouring points (at a vertical face, the
/// first point reached); NaN outside [x_first, x_last].
double interpolate_profile(const MeasuredProfile &profile, double x);

}  // namespace isph
