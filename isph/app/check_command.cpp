#include "isph/app/check_command.hpp"

#include <filesystem>

#include "coupling/case/case.hpp"
#include "coupling/discretisation/particle_layout.hpp"
#include "isph/app/case_budget.hpp"
#include "isph/app/exit_codes.hpp"
#include "isph/app/setup_report.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "isph/setup/case_schema.hpp"
#include "isph/setup/initial_particles.hpp"
#include "isph/setup/seepage_start.hpp"

namespace isph {

int run_check(const CheckOptions &options, std::ostream &out, std::ostream &) {
  const Case c = load_case(options.case_file, options.overrides);
  const ResourceEstimate estimate = estimate_resources(c);
  require_within_memory_budget(c, estimate, run_solvers(c), options.max_memory);
  check_seepage_start(c);
  const ParticleLayout layout = make_particle_layout(c);
  print_setup(out, c, layout);
  print_resource_estimate(out, estimate);
  if (c.isph.initial_state == InitialState::seepage)
    out << "initial    the FE seepage state (solved by `isph run`; the layout shown is the case's fluid regions)\n";
  if (options.output_directory.empty()) return exit_code::ok;

  const std::filesystem::path dir(options.output_directory);
  std::filesystem::create_directories(dir);
  remove_stale_temporaries(dir);
  const ParticleSet<2> particles = make_initial_particles(c, layout);
  write_particle_snapshot(dir / "initial.h5", particles, {0.0, 0, c.name});
  write_xdmf_index(dir / "initial.xdmf", {{"initial.h5", 0.0, particles.size()}});
  write_text_atomically(dir / "setup.json", setup_json(c, layout).dump(2) + "\n");
  out << "wrote      " << (dir / "initial.xdmf").string() << " (+ initial.h5, setup.json)\n";
  return exit_code::ok;
}

}  // namespace isph
