#include "isph/app/run_command.hpp"

#include "isph/app/case_budget.hpp"
#include "isph/app/exit_codes.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {

int run_run(const RunCommandOptions &options, std::ostream &out, std::ostream &err) {
  const Case c = load_case_for_run(options.case_file, options.overrides, options.max_memory);
  switch (run_simulation(c, options.run, out, err)) {
    case RunOutcome::completed: return exit_code::ok;
    case RunOutcome::failed: return exit_code::diverged;
    case RunOutcome::interrupted: return exit_code::interrupted;
  }
  return exit_code::failure;
}

}  // namespace isph
