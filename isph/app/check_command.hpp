#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace isph {

struct CheckOptions {
  std::string case_file;
  std::vector<std::string> overrides;
  std::string output_directory;  ///< empty: validate and print only
  std::uint64_t max_memory = 0;  ///< bytes (0: default_memory_budget)
};

/// `isph check`: validates the case, prints the derived set-up and, with an output directory,
/// writes initial.h5 + initial.xdmf (the initial particles) and setup.json.
int run_check(const CheckOptions &options, std::ostream &out, std::ostream &err);

}  // namespace isph
