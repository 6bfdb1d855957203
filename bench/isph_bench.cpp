// Performance harness (not a test): a shipped case at a chosen resolution and thread count, a fixed
// number of steps after a warm-up. Writes one CSV row per run: the set-up time (case, layout or FE
// start, solver), fluid particle-steps per second and the time per step split by stage (the pair
// loops without the porous state's skeleton sums, which have their own column).
//
//   isph_bench --fluid 100000 --threads 2 --steps 20            (the dam break at 10^5 fluid)
//   isph_bench --case liu1999_porous_dam_break --set isph.particle_spacing=0.0025 --steps 100
//   isph_bench --case rockfill_dam --set isph.particle_spacing=0.02 --set isph.initial_state=seepage
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "coupling/case/case.hpp"
#include "coupling/discretisation/particle_layout.hpp"
#include "isph/projection/isph_solver.hpp"
#include "isph/setup/case_schema.hpp"
#include "isph/setup/initial_particles.hpp"
#include "isph/setup/seepage_start.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string case_path(const std::string &name_or_file) {
  if (name_or_file.find('/') != std::string::npos || name_or_file.find(".yaml") != std::string::npos)
    return name_or_file;
  return std::string(ISPH_SOURCE_DIR) + "/cases/" + name_or_file + "/case.yaml";
}

isph::ParticleSet<2> initial_particles(const isph::Case &c) {
  if (c.isph.initial_state == isph::InitialState::seepage) return isph::make_seepage_start(c, nullptr).particles;
  return isph::make_initial_particles(c, isph::make_particle_layout(c));
}

/// The density error of the step just taken, as IISPH measures its own (its tolerance, a relative
/// compression |⟨ρ⟩ − ρ_0|/ρ_0): the deviations ε_i = Γ_i/Γ_lat − 1 of state k over the interior fluid
/// (the surface's Shepard deficit is no compression), their mean's magnitude and their magnitudes'
/// mean. None after an exchange (the state then belongs to the particles before it).
struct DensityError {
  double mean = 0.0, mean_magnitude = 0.0;
  bool measured = false;
};

DensityError density_error(const isph::IsphSolver<2> &solver) {
  const auto &p = solver.particles();
  const std::vector<double> &epsilon = solver.last_density_deviation();
  DensityError e;
  if (epsilon.size() != p.size()) return e;
  double sum = 0.0, magnitudes = 0.0;
  long interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == isph::ParticleKind::fluid && p.free_surface[i] == 0) {
      sum += epsilon[i];
      magnitudes += std::abs(epsilon[i]);
      ++interior;
    }
  if (interior == 0) return e;
  return {std::abs(sum) / static_cast<double>(interior), magnitudes / static_cast<double>(interior), true};
}

}  // namespace

int main(int argc, char **argv) {
  CLI::App app{"isph_bench: throughput of a shipped case at a given resolution and thread count"};
  std::string case_name = "dam_break", csv, label;
  std::vector<std::string> overrides;
  long fluid = 0;
  int threads = 1, steps = 20, warmup = 5;
  app.add_option("--case", case_name, "a shipped case's name or a case file (default dam_break)");
  app.add_option("--set", overrides, "KEY=VALUE override, as for isph run (repeatable)");
  app.add_option("--fluid", fluid, "dam break only: the fluid count the column's spacing is chosen for");
  app.add_option("--threads", threads, "OpenMP threads");
  app.add_option("--steps", steps, "measured steps")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "steps before measuring")->check(CLI::NonNegativeNumber);
  app.add_option("--label", label, "free text for the CSV row (default: the overrides)");
  app.add_option("--csv", csv, "append the result row to this CSV file");
  CLI11_PARSE(app, argc, argv);
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
  if (fluid > 0) {
    if (case_name != "dam_break") {
      std::cerr << "isph_bench: --fluid applies to the dam break only\n";
      return 2;
    }
    // The Koshizuka & Oka column of 0.146 m × 0.292 m: d0 for the requested count.
    std::ostringstream spacing;
    spacing.precision(17);
    spacing << "isph.particle_spacing=" << std::sqrt(0.146 * 0.292 / static_cast<double>(fluid));
    overrides.insert(overrides.begin(), spacing.str());
  }
  if (label.empty())
    for (const std::string &o : overrides) label += (label.empty() ? "" : " ") + o;

  const auto set_up = Clock::now();
  const isph::Case c = isph::load_case(case_path(case_name), overrides);
  auto particles = initial_particles(c);
  const auto construct = Clock::now();
  isph::IsphSolver<2> solver(c, std::move(particles));
  const double setup_seconds = seconds_since(set_up), construct_seconds = seconds_since(construct);
  const auto &table = solver.skeleton_table_accuracy();
  std::cerr << "set-up " << setup_seconds << " s, of which the solver " << construct_seconds << " s";
  if (table.nodes > 0)
    std::cerr << " (skeleton table: spacing " << table.spacing << " m, " << table.nodes << " nodes, "
              << static_cast<double>(table.bytes) / 1048576.0 << " MiB, |Δφ| ≤ " << table.max_phi_error << " at "
              << table.samples << " checks)";
  std::cerr << "\n";
  for (int k = 0; k < warmup; ++k) solver.advance();

  isph::StageSeconds total;
  long iterations = 0, fluid_steps = 0, density_steps = 0;
  double simulated = 0.0, density_error_mean = 0.0, density_error_magnitude = 0.0, measuring = 0.0;
  const auto start = Clock::now();
  for (int k = 0; k < steps; ++k) {
    fluid_steps += static_cast<long>(solver.particles().count(isph::ParticleKind::fluid));
    const isph::StepReport r = solver.advance();
    total.add(r);
    iterations += r.ppe.iterations;
    simulated += r.dt;
    const auto measure = Clock::now();  // not the solver's time: taken out of the wall time below
    const DensityError e = density_error(solver);
    if (e.measured) density_error_mean += e.mean, density_error_magnitude += e.mean_magnitude, ++density_steps;
    measuring += seconds_since(measure);
  }
  const double wall = seconds_since(start) - measuring;
  if (density_steps > 0) density_error_mean /= density_steps, density_error_magnitude /= density_steps;
  // What a peer needs to run the same steps (bench/peers/): the mean Δt, and the simulated time per
  // wall second.
  std::cerr << "measured steps: mean dt " << simulated / steps << " s, " << simulated / wall
            << " simulated s per wall s\n";
  const auto &p = solver.particles();
  auto ms = [&](double t) { return 1e3 * t / steps; };
  std::ostringstream row;
  row.precision(6);
  std::string quoted_label = label;
  for (char &ch : quoted_label)
    if (ch == ',' || ch == '"') ch = ';';
  row << c.name << "," << quoted_label << "," << fluid_steps / steps << "," << p.size() << "," << threads << ","
      << steps << "," << setup_seconds << "," << static_cast<double>(fluid_steps) / wall << ","
      << static_cast<double>(p.size()) * steps / wall << "," << ms(wall) << "," << ms(total.neighbours) << ","
      << ms(total.porous_state) << "," << ms(total.pair_loops) << "," << ms(total.ppe_assembly) << ","
      << ms(total.ppe_transfer) << "," << ms(total.amg_setup) << "," << ms(total.krylov) << ","
      << double(iterations) / steps << "," << total.amg_rebuilds << "," << density_error_mean << ","
      << density_error_magnitude;
  const std::string header =
      "case,label,fluid_particles,particles,threads,steps,setup_s,fluid_particle_steps_per_s,particle_steps_per_s,"
      "ms_per_step,ms_neighbours,ms_porous_state,ms_pair_loops,ms_ppe_assembly,ms_ppe_transfer,ms_amg_setup,"
      "ms_krylov,ppe_iterations,amg_rebuilds,density_error,density_error_magnitude";
  std::cout << header << "\n" << row.str() << "\n";
  if (!csv.empty()) {
    const bool fresh = !std::ifstream(csv).good();
    std::ofstream out(csv, std::ios::app);
    if (fresh) out << header << "\n";
    out << row.str() << "\n";
  }
  return 0;
}
