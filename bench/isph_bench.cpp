// Performance harness (not a test): the dam break of cases/dam_break at a chosen particle count,
// a chosen thread count, a fixed number of steps after a warm-up. Writes one CSV row per run with
// particle-steps per second and the time per step split by stage.
//
//   isph_bench --fluid 100000 --threads 2 --steps 20 [--warmup 5] [--csv bench/results.csv]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "coupling/case/case.hpp"
#include "coupling/discretisation/particle_layout.hpp"
#include "isph/setup/initial_particles.hpp"
#include "isph/projection/isph_solver.hpp"
#include "isph/setup/case_schema.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

int main(int argc, char **argv) {
  CLI::App app{"isph_bench: dam-break throughput at a given size and thread count"};
  long fluid = 10000;
  int threads = 1, steps = 20, warmup = 5;
  std::string csv, case_file = std::string(ISPH_SOURCE_DIR) + "/cases/dam_break/case.yaml", preconditioner = "amg";
  app.add_option("--fluid", fluid, "target number of fluid particles");
  app.add_option("--threads", threads, "OpenMP threads");
  app.add_option("--steps", steps, "measured steps");
  app.add_option("--warmup", warmup, "steps before measuring");
  app.add_option("--preconditioner", preconditioner, "amg or jacobi");
  app.add_option("--csv", csv, "append the result row to this CSV file");
  CLI11_PARSE(app, argc, argv);
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
  // Column of 0.146 m × 0.292 m: d0 for the requested count.
  const double d0 = std::sqrt(0.146 * 0.292 / static_cast<double>(fluid));
  std::ostringstream spacing;
  spacing.precision(17);
  spacing << "isph.particle_spacing=" << d0;
  const isph::Case c = isph::load_case(case_file, {spacing.str(), "isph.ppe.preconditioner=" + preconditioner});
  isph::IsphSolver<2> solver(c, isph::make_initial_particles(c, isph::make_particle_layout(c)));
  for (int k = 0; k < warmup; ++k) solver.advance();

  isph::StepReport total;
  long iterations = 0, rebuilds = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    const isph::StepReport r = solver.advance();
    total.t_neighbours += r.t_neighbours;
    total.t_pairs += r.t_pairs;
    total.t_assembly += r.t_assembly;
    total.t_ppe_transfer += r.t_ppe_transfer;
    total.t_ppe_setup += r.t_ppe_setup;
    total.t_ppe_solve += r.t_ppe_solve;
    iterations += r.ppe.iterations;
    rebuilds += r.ppe.preconditioner_rebuilt;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto &p = solver.particles();
  const double n_fluid = static_cast<double>(p.count(isph::ParticleKind::fluid)), n_all = static_cast<double>(p.size());
  auto ms = [&](double t) { return 1e3 * t / steps; };
  std::ostringstream row;
  row.precision(6);
  row << static_cast<long>(n_fluid) << "," << static_cast<long>(n_all) << "," << threads << "," << preconditioner << ","
      << steps << "," << n_fluid * steps / wall << "," << n_all * steps / wall << "," << ms(wall) << ","
      << ms(total.t_neighbours) << "," << ms(total.t_pairs) << "," << ms(total.t_assembly) << ","
      << ms(total.t_ppe_transfer) << "," << ms(total.t_ppe_setup) << "," << ms(total.t_ppe_solve) << ","
      << double(iterations) / steps << "," << rebuilds;
  const std::string header =
      "fluid_particles,particles,threads,preconditioner,steps,fluid_particle_steps_per_s,particle_steps_per_s,ms_per_step,"
      "ms_neighbours,ms_pair_loops,ms_ppe_assembly,ms_ppe_transfer,ms_amg_setup,ms_krylov,ppe_iterations,amg_rebuilds";
  std::cout << header << "\n" << row.str() << "\n";
  if (!csv.empty()) {
    const bool fresh = !std::ifstream(csv).good();
    std::ofstream out(csv, std::ios::app);
    if (fresh) out << header << "\n";
    out << row.str() << "\n";
  }
  return 0;
}
