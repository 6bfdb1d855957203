#include "isph/run/run_outputs.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "isph/build_info/build_info.hpp"
#include "isph/diagnostics/volumes.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/io/particle_snapshot.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace isph {

void RunOutputs::record_probes(const IsphSolver<2> &solver) {
  const ProbeSampler<2> probes = solver.probes();
  std::vector<double> row{solver.time()};
  for (const PointProbe &p : case_.probe_points) row.push_back(probes.pressure_head(p.position));
  for (const GaugeStation &s : case_.gauge_stations) row.push_back(probes.surface_elevation(s.x));
  state_.probe_rows.push_back(std::move(row));
}

void RunOutputs::write_snapshot(const IsphSolver<2> &solver) {
  char name[64];
  std::snprintf(name, sizeof name, "snapshots/particles_%06zu.h5", state_.snapshots.size());
  write_particle_snapshot(directory_ / name, solver.particles(), {solver.time(), solver.step(), case_.name});
  state_.snapshots.push_back({name, solver.time(), solver.particles().size()});
}

void RunOutputs::write_growing_files() {
  write_xdmf_index(directory_ / "particles.xdmf", state_.snapshots);
  std::ostringstream csv;
  csv << "time";
  for (const PointProbe &p : case_.probe_points) csv << "," << p.name;
  for (const GaugeStation &s : case_.gauge_stations) csv << "," << s.name;
  csv << "\n" << std::setprecision(10);
  for (const auto &row : state_.probe_rows) {
    for (std::size_t k = 0; k < row.size(); ++k) csv << (k ? "," : "") << row[k];
    csv << "\n";
  }
  write_text_atomically(directory_ / "probes.csv", csv.str());
}

void RunOutputs::write_checkpoint(const IsphSolver<2> &solver, double wall_seconds) {
  const IsphSolver<2>::Checkpoint c = solver.checkpoint();
  RunCheckpoint out = state_;
  out.case_name = case_.name;
  out.particles = solver.particles();
  out.time = c.time;
  out.step = c.step;
  out.linear_solver = c.linear_solver;
  out.wall_seconds = wall_seconds;
  isph::write_checkpoint(directory_ / "checkpoint.h5", out);
}

void RunOutputs::write_summary(const IsphSolver<2> &solver, const std::string &status, const std::string &diagnosis,
                               double wall) {
  const ParticleSet<2> &p = solver.particles();
  nlohmann::json j;
  j["case"] = case_.name;
  j["case_file"] = case_.file;
  j["version"] = version();
  j["commit"] = git_commit();
  j["status"] = status;
  if (!diagnosis.empty()) j["diagnosis"] = diagnosis;
  j["steps"] = solver.step();
  j["simulated_time"] = solver.time();
  j["wall_time"] = wall;
  j["threads"] = thread_count();
  j["particles"] = p.size();
  j["fluid_particles"] = p.count(ParticleKind::fluid);
  j["particle_steps_per_second"] = wall > 0 ? state_.particle_steps / wall : 0.0;
  j["fluid_particle_steps_per_second"] = wall > 0 ? state_.fluid_particle_steps / wall : 0.0;
  j["ppe_iterations_mean"] =
      state_.statistics_steps ? double(state_.ppe_iterations_total) / double(state_.statistics_steps) : 0.0;
  j["ppe_iterations_max"] = state_.ppe_iterations_max;
  j["max_divergence_error"] = state_.max_divergence_error;
  j["fluid_volume_start"] = state_.initial_fluid_volume;
  j["fluid_volume_end"] = fluid_volume(p);
  j["smoothing_length"] = solver.smoothing_length();
  for (const PointProbe &q : case_.probe_points) j["probes"]["points"][q.name] = {q.position.x(), q.position.y()};
  for (const GaugeStation &s : case_.gauge_stations) j["probes"]["stations"][s.name] = s.x;
  j["outputs"] = {{"snapshots", "particles.xdmf"}, {"probes", "probes.csv"}, {"checkpoint", "checkpoint.h5"}};
  write_text_atomically(directory_ / "summary.json", j.dump(2) + "\n");
}

int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buffer;
}

}  // namespace isph
