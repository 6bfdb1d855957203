#pragma once
#include <cstdint>
// `isph compare`: the particle solver against the continuum reference on one case
// (coupling/comparison/seepage_comparison.hpp), or on a study of `--set` variants.
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace isph {

struct CompareOptions {
  std::string case_file;
  std::vector<std::string> overrides;
  std::string output_directory;
  std::optional<std::string> run_directory;  ///< reuse this `isph run` output instead of running
  std::string study;                         ///< KEY=V1,V2,…: one variant per value
  double tolerance = 0.05;                   ///< of H1, for the verdict
  int threads = 0;
  double progress_seconds = 10.0;
  std::uint64_t max_memory = 0;  ///< bytes (0: default_memory_budget)
};

/// Solves the reference, runs (or reuses) the particle run, and writes OUT/compare.csv, the profile,
/// phreatic-line and interface tables, the plots and OUT/report.md with a one-line verdict.
int run_compare(const CompareOptions &options, std::ostream &out, std::ostream &err);

}  // namespace isph
