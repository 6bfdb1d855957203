#pragma once
// Every command loads its case through here: validated, then refused (exit 2, the estimate in the
// message) if what it will run cannot fit the memory limit (--max-memory).
#include <cstdint>
#include <string>
#include <vector>

#include "coupling/case/case.hpp"
#include "coupling/discretisation/resource_estimate.hpp"

namespace isph {

/// What `isph run` (and `isph check`, which vouches for it) uses: the particles, and the FE
/// reference too when the run starts from the seepage state.
SolverUse run_solvers(const Case &c);

/// load_case, then require_within_memory_budget for the solvers `use` (max_memory 0: default).
Case load_case_within_budget(const std::string &file, const std::vector<std::string> &overrides,
                             std::uint64_t max_memory, SolverUse use);
/// The same for a command that runs exactly what `isph run` runs.
Case load_case_for_run(const std::string &file, const std::vector<std::string> &overrides, std::uint64_t max_memory);

}  // namespace isph
