#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "isph/run/simulation.hpp"

namespace isph {

struct RunCommandOptions {
  std::string case_file;
  std::vector<std::string> overrides;
  RunOptions run;
  std::uint64_t max_memory = 0;  ///< bytes (0: default_memory_budget)
};

/// `isph run`: validates the case, refuses physics the particle solver does not implement yet, and
/// runs it (isph/run/simulation.hpp). Returns the exit code (0 done, 3 failed, 130 interrupted).
int run_run(const RunCommandOptions &options, std::ostream &out, std::ostream &err);

}  // namespace isph
