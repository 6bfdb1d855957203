#pragma once
// `isph compare` on a case with measured profiles (case key `measured`): the particle run, or a
// study of `--set` variants, scored against the data (coupling/comparison/profile_comparison.hpp).
#include <ostream>

#include "isph/app/compare_command.hpp"

namespace isph {

/// Reads the data and checks every variant before anything runs, runs (or reuses) the particle
/// runs, and writes OUT/scores.csv, OUT/gauge.csv, OUT/profiles.png, OUT/gauge.png and OUT/report.md.
/// A defective data file throws DataError (exit 2 at the command line).
int compare_with_measured(const CompareOptions &options, std::ostream &out, std::ostream &err);

}  // namespace isph
