#include "isph/app/case_budget.hpp"

#include "isph/setup/case_schema.hpp"

namespace isph {

SolverUse run_solvers(const Case &c) {
  return c.isph.initial_state == InitialState::seepage ? SolverUse::both : SolverUse::particles;
}

Case load_case_within_budget(const std::string &file, const std::vector<std::string> &overrides,
                             std::uint64_t max_memory, SolverUse use) {
  Case c = load_case(file, overrides);
  require_within_memory_budget(c, estimate_resources(c), use, max_memory);
  return c;
}

Case load_case_for_run(const std::string &file, const std::vector<std::string> &overrides, std::uint64_t max_memory) {
  Case c = load_case(file, overrides);
  require_within_memory_budget(c, estimate_resources(c), run_solvers(c), max_memory);
  return c;
}

}  // namespace isph
