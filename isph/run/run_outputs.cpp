#include "isph/run/run_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "isph/build_info/build_info.hpp"
#include "isph/diagnostics/volumes.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "isph/run/steady_state.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace isph {

namespace {
/// The fluid volumes through the inlet and the outlet since the start: each particle carries φV = V_0.
std::pair<double, double> volumes_through_open_boundaries(const Case &c, const IsphSolver<2> &solver) {
  const double V0 = c.reference_volume();
  return {V0 * static_cast<double>(solver.open_boundary_counts().entered),
          V0 * static_cast<double>(solver.open_boundary_counts().left)};
}
}  // namespace

void RunOutputs::record_probes(const IsphSolver<2> &solver) {
  const ProbeSampler<2> probes = solver.probes();
  std::vector<double> row{solver.time()};
  for (const PointProbe &p : case_.probe_points) row.push_back(probes.pressure_head(p.position));
  for (const GaugeStation &s : case_.gauge_stations) row.push_back(probes.surface_elevation(s.x));
  if (solver.has_open_boundaries()) {
    // Volumes through the open boundaries since the start, the discharges as their change over the
    // probe interval, and the fluid volume Σ φ_i V_i.
    const auto [in, out] = volumes_through_open_boundaries(case_, solver);
    const std::vector<double> *last = state_.probe_rows.empty() ? nullptr : &state_.probe_rows.back();
    const double dt = last ? solver.time() - last->front() : 0.0;
    const std::size_t k = row.size();  // index of Q_in in this row layout
    row.push_back(dt > 0 ? (in - (*last)[k + 2]) / dt : 0.0);
    row.push_back(dt > 0 ? (out - (*last)[k + 3]) / dt : 0.0);
    row.push_back(in);
    row.push_back(out);
    row.push_back(fluid_volume(solver.particles()));
  }
  state_.probe_rows.push_back(std::move(row));
}

std::vector<std::string> probe_columns(const Case &c) {
  std::vector<std::string> columns{"time"};
  for (const PointProbe &p : c.probe_points) columns.push_back(p.name);
  for (const GaugeStation &s : c.gauge_stations) columns.push_back(s.name);
  if (c.boundaries.inflow || c.boundaries.outflow)
    for (const char *name : {"Q_in", "Q_out", "V_in", "V_out", "fluid_volume"}) columns.push_back(name);
  return columns;
}

void RunOutputs::write_snapshot(const IsphSolver<2> &solver) {
  const std::string name = snapshot_file_name(state_.snapshots.size());
  write_particle_snapshot(directory_ / name, solver.particles(), {solver.time(), solver.step(), case_.name});
  state_.snapshots.push_back({name, solver.time(), solver.particles().size()});
}

void RunOutputs::write_growing_files() {
  // A run restarted into another folder indexes only the snapshots that folder holds.
  std::vector<SnapshotRecord> present;
  for (const SnapshotRecord &s : state_.snapshots)
    if (std::filesystem::exists(directory_ / s.file)) present.push_back(s);
  write_xdmf_index(directory_ / "particles.xdmf", present);
  std::ostringstream csv;
  const std::vector<std::string> columns = probe_columns(case_);
  for (std::size_t k = 0; k < columns.size(); ++k) csv << (k ? "," : "") << columns[k];
  csv << "\n" << std::setprecision(15);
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
  out.case_identity = case_.restart_identity;
  out.particles = solver.particles();
  out.time = c.time;
  out.step = c.step;
  out.linear_solver = c.linear_solver;
  out.fluid_entered = c.open_boundaries.entered;
  out.fluid_left = c.open_boundaries.left;
  out.next_id = c.next_id;
  out.resorted_at_step = c.resorted_at_step;
  out.wall_seconds = wall_seconds;
  isph::write_checkpoint(directory_ / "checkpoint.h5", out);
}

namespace {
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

// The fluid-volume bookkeeping of the open boundaries, and the steady window with the time-averaged
// probes (formulation §14.3).
void RunOutputs::write_open_boundary_summary(const IsphSolver<2> &solver, nlohmann::json &j) const {
  const auto [in, out] = volumes_through_open_boundaries(case_, solver);
  const double now = fluid_volume(solver.particles());
  nlohmann::json &b = j["open_boundaries"];
  if (case_.boundaries.inflow) b["unit_discharge"] = case_.boundaries.inflow->unit_discharge;
  b["inflow_speed"] = case_.boundaries.inflow ? case_.inflow_speed() : 0.0;
  b["particles_entered"] = solver.open_boundary_counts().entered;
  b["particles_left"] = solver.open_boundary_counts().left;
  b["volume_in"] = in;
  b["volume_out"] = out;
  // in − out − (change in the domain): zero but for the round-off of Σ φ_i V_i
  b["volume_balance"] = in - out - (now - state_.initial_fluid_volume);

  const ProbeLayout layout(case_);
  nlohmann::json &st = j["steady_state"];
  const SteadyStateSettings &settings = case_.isph.steady_state;
  st["window"] = settings.window;
  st["tolerance"] = settings.tolerance;
  st["discharge_tolerance"] = settings.discharge_tolerance;
  st["reached"] = state_.steady_time >= 0.0;
  if (state_.steady_time < 0.0 || state_.probe_rows.empty()) return;
  const double from = state_.steady_time - settings.window, to = state_.probe_rows.back().front();
  st["time"] = state_.steady_time;
  st["averaged_over"] = {from, to};
  for (std::size_t k = 1; k <= layout.values; ++k) {
    const ColumnStatistics c = column_statistics(state_.probe_rows, k, from, to);
    st["probes"][layout.names[k]] = {{"mean", number_or_null(c.mean)}, {"std", number_or_null(c.std)}};
  }
  if (layout.v_in) st["discharge_in"] = number_or_null(mean_discharge(state_.probe_rows, *layout.v_in, from, to));
  if (layout.v_out) st["discharge_out"] = number_or_null(mean_discharge(state_.probe_rows, *layout.v_out, from, to));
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
  // Where the stepping's wall time went: the step's stages, and the rest (probes, snapshots,
  // checkpoints, the time step and the state check).
  StageSeconds::visit(state_.stages, [&](const char *name, double t) { j["stage_seconds"][name] = t; });
  j["stage_seconds"]["outputs_and_other"] = std::max(0.0, wall - state_.stages.total());
  j["amg_rebuilds"] = state_.stages.amg_rebuilds;
  j["max_divergence_error"] = state_.max_divergence_error;
  j["fluid_volume_start"] = state_.initial_fluid_volume;
  j["fluid_volume_end"] = fluid_volume(p);
  j["smoothing_length"] = solver.smoothing_length();
  for (const PointProbe &q : case_.probe_points) j["probes"]["points"][q.name] = {q.position.x(), q.position.y()};
  for (const GaugeStation &s : case_.gauge_stations) j["probes"]["stations"][s.name] = s.x;
  if (solver.has_open_boundaries()) write_open_boundary_summary(solver, j);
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
