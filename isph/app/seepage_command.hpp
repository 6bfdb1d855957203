#pragma once
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "coupling/case/case.hpp"

namespace isph {

namespace reference {
class Seepage;
}

struct SeepageOptions {
  std::string case_file;
  std::vector<std::string> overrides;
  std::string output_directory;
  std::uint64_t max_memory = 0;  ///< bytes (0: default_memory_budget)
};

/// `isph seepage`: solves the steady Darcy–Forchheimer seepage of the case with the continuum
/// reference (seepage-reference.md) and writes OUT/seepage.vtu, OUT/probes.csv,
/// OUT/phreatic_line.csv and OUT/summary.json. Returns exit_code::diverged (3) with a one-line
/// diagnosis when the solve does not converge (nothing is written then).
int run_seepage(const SeepageOptions &options, std::ostream &out, std::ostream &err);

}  // namespace isph

namespace isph {
/// Writes the results of a solved reference into `directory` (the files of `isph seepage`).
void write_seepage_results(const Case &c, const reference::Seepage &seepage, const std::filesystem::path &directory);
}  // namespace isph
