#include "isph/app/run_command.hpp"

#include "isph/app/exit_codes.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {

namespace {

/// A case that asks for physics the solver does not implement is refused, never run wrong.
void refuse_unimplemented(const Case &c) {
  const char *what = "open boundaries are not implemented in the particle solver yet (formulation §14): the buffer "
                     "would run as a moving wall and nothing would leave; `isph check` and `isph seepage` accept "
                     "this case";
  if (c.boundaries.inflow) c.fail("boundaries.inflow", what);
  if (c.boundaries.outflow) c.fail("boundaries.outflow", what);
}

}  // namespace

int run_run(const RunCommandOptions &options, std::ostream &out, std::ostream &err) {
  const Case c = load_case(options.case_file, options.overrides);
  refuse_unimplemented(c);
  switch (run_simulation(c, options.run, out, err)) {
    case RunOutcome::completed: return exit_code::ok;
    case RunOutcome::failed: return exit_code::diverged;
    case RunOutcome::interrupted: return exit_code::interrupted;
  }
  return exit_code::failure;
}

}  // namespace isph
