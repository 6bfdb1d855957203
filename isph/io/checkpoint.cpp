#include "isph/io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <stdexcept>
#include <type_traits>

#include "coupling/case/case.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/io/hdf5_file.hpp"
#include "isph/io/particle_fields.hpp"

namespace isph {

namespace {
/// 2: the whole particle field table; 3: open-boundary counts; 4: the case identity, checked on read;
/// 5: a CRC-32 per dataset; 6: the global ids of the AMG set-up matrix's rows, the stage split;
/// 7: the step last re-sorted.
const char *const format = "isph-checkpoint-7";
[[noreturn]] void fail(const std::filesystem::path &file, const std::string &dataset, const std::string &what) {
  throw std::runtime_error(file.string() + ": " + dataset + ": " + what + " (the checkpoint is damaged; restart from an earlier one or rerun)");
}

template <typename T>
void require_finite(const std::filesystem::path &file, const std::string &dataset, const std::vector<T> &values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    bool finite = true;
    if constexpr (std::is_floating_point_v<T>) finite = std::isfinite(values[i]);
    else finite = values[i].allFinite();
    if (!finite) fail(file, dataset, "entry " + std::to_string(i) + " is not finite");
  }
}

/// What the solver relies on, checked before it sees any of it.
void check_contents(const std::filesystem::path &file, const RunCheckpoint &c) {
  if (!std::isfinite(c.time) || c.time < 0.0) fail(file, "time", "expected a finite time >= 0");
  if (c.step < 0) fail(file, "step", "expected a step count >= 0");
  // A run re-sorts at least every reorder_interval steps; a fresh one holds −reorder_interval.
  if (c.resorted_at_step > c.step || c.resorted_at_step < c.step - max_reorder_interval)
    fail(file, "resorted_at_step",
         "expected a step in [step − " + std::to_string(max_reorder_interval) + ", step] = [" +
             std::to_string(c.step - max_reorder_interval) + ", " + std::to_string(c.step) + "]");
  StageSeconds::visit(c.stages, [&](const char *name, double t) {
    if (!std::isfinite(t) || t < 0.0) fail(file, std::string("stage_seconds_") + name, "expected a finite time >= 0");
  });
  if (c.stages.amg_rebuilds < 0) fail(file, "amg_rebuilds", "expected a count >= 0");
  for (const auto &[name, v] : {std::pair<const char *, double>{"next_output", c.next_output},
                                {"next_probe", c.next_probe},
                                {"next_checkpoint", c.next_checkpoint}}) {
    if (!std::isfinite(v) || v < c.time - 1e-9) fail(file, name, "expected a finite time not before the checkpoint's");
  }
  const ParticleSet<2> &p = c.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto kind = static_cast<unsigned>(p.kind[i]);
    if (kind > static_cast<unsigned>(ParticleKind::buffer)) fail(file, "kind", "particle " + std::to_string(i) + " has kind " + std::to_string(kind));
    if (p.free_surface[i] > 3) fail(file, "free_surface", "particle " + std::to_string(i) + " has code " + std::to_string(p.free_surface[i]));
    if (p.free_slip[i] > 1) fail(file, "free_slip", "particle " + std::to_string(i) + " has flag " + std::to_string(p.free_slip[i]));
    if (p.material[i] < -1 || (p.kind[i] == ParticleKind::skeleton && p.material[i] < 0))
      fail(file, "material", "particle " + std::to_string(i) + " has material " + std::to_string(p.material[i]));
    if (!(p.volume[i] > 0.0) || !std::isfinite(p.volume[i])) fail(file, "volume", "particle " + std::to_string(i) + " has no positive finite volume");
    if (!(p.mass[i] >= 0.0) || !std::isfinite(p.mass[i])) fail(file, "mass", "particle " + std::to_string(i) + " has no finite mass >= 0");
    if (p.kind[i] != ParticleKind::fluid) continue;
    if (!(p.mass[i] > 0.0)) fail(file, "mass", "fluid particle " + std::to_string(i) + " has no positive mass");
    if (!(p.volume_fraction[i] > 0.0 && p.volume_fraction[i] <= 1.0))
      fail(file, "volume_fraction", "particle " + std::to_string(i) + " has φ outside (0, 1]");
  }
  require_finite(file, "position", p.position);
  require_finite(file, "velocity", p.velocity);
  require_finite(file, "pressure", p.pressure);
  require_finite(file, "wall_normal", p.wall_normal);
  require_finite(file, "resistance", p.resistance);
  require_finite(file, "acceleration", p.acceleration);
  std::vector<std::uint64_t> ids = p.id;
  std::sort(ids.begin(), ids.end());
  if (const auto twin = std::adjacent_find(ids.begin(), ids.end()); twin != ids.end())
    fail(file, "id", "two particles have id " + std::to_string(*twin));
  if (!ids.empty() && ids.back() >= c.next_id) fail(file, "next_id", "a particle already has id " + std::to_string(ids.back()));
  for (std::size_t k = 0; k < c.snapshots.size(); ++k)
    if (c.snapshots[k].file != snapshot_file_name(k) || !std::isfinite(c.snapshots[k].time))
      fail(file, "snapshot_files", "record " + std::to_string(k) + " is not snapshot " + snapshot_file_name(k));
  const CsrMatrix &m = c.linear_solver.setup_matrix;
  if (m.rows < 0 || (m.rows > 0 && m.row_offsets.size() != static_cast<std::size_t>(m.rows) + 1) || (m.rows == 0 && m.row_offsets.size() > 1) ||
      (m.rows && (m.row_offsets.front() != 0 || static_cast<std::size_t>(m.row_offsets.back()) != m.columns.size())))
    fail(file, "solver_row_offsets", "not the row offsets of a " + std::to_string(m.rows) + "-row matrix");
  for (std::size_t r = 0; r + 1 < m.row_offsets.size(); ++r)
    if (m.row_offsets[r + 1] < m.row_offsets[r]) fail(file, "solver_row_offsets", "decrease at row " + std::to_string(r));
  for (const auto col : m.columns)
    if (col < 0 || col >= m.rows) fail(file, "solver_columns", "column " + std::to_string(col) + " outside the matrix");
  if (m.values.size() != m.columns.size()) fail(file, "solver_values", "not one value per column index");
  require_finite(file, "solver_values", m.values);
  const auto &row_ids = c.linear_solver.setup_row_ids;
  if (!row_ids.empty() && row_ids.size() != static_cast<std::size_t>(m.rows))
    fail(file, "solver_row_ids", std::to_string(row_ids.size()) + " ids for " + std::to_string(m.rows) + " rows");
  std::vector<std::uint64_t> sorted_ids = row_ids;
  std::sort(sorted_ids.begin(), sorted_ids.end());
  if (const auto twin = std::adjacent_find(sorted_ids.begin(), sorted_ids.end()); twin != sorted_ids.end())
    fail(file, "solver_row_ids", "two rows have id " + std::to_string(*twin));
}

}  // namespace

void write_checkpoint(const std::filesystem::path &file, const RunCheckpoint &c) {
  write_atomically(file, [&](const std::filesystem::path &temporary) {
    Hdf5File f(temporary, Hdf5File::Mode::create);
    f.set_attribute("format", std::string(format));
    f.set_attribute("case", c.case_name);
    std::string identity;
    for (const std::string &line : c.case_identity) identity += line + "\n";
    f.set_attribute("case_identity", identity);
    f.set_attribute("time", c.time);
    f.set_attribute("step", static_cast<std::int64_t>(c.step));
    f.set_attribute("next_output", c.next_output);
    f.set_attribute("next_probe", c.next_probe);
    f.set_attribute("next_checkpoint", c.next_checkpoint);
    f.set_attribute("ppe_iterations_total", static_cast<std::int64_t>(c.ppe_iterations_total));
    f.set_attribute("ppe_iterations_max", static_cast<std::int64_t>(c.ppe_iterations_max));
    f.set_attribute("statistics_steps", static_cast<std::int64_t>(c.statistics_steps));
    f.set_attribute("max_divergence_error", c.max_divergence_error);
    f.set_attribute("wall_seconds", c.wall_seconds);
    f.set_attribute("fluid_particle_steps", c.fluid_particle_steps);
    f.set_attribute("particle_steps", c.particle_steps);
    f.set_attribute("initial_fluid_volume", c.initial_fluid_volume);
    f.set_attribute("fluid_entered", c.fluid_entered);
    f.set_attribute("fluid_left", c.fluid_left);
    f.set_attribute("next_id", static_cast<std::int64_t>(c.next_id));
    f.set_attribute("resorted_at_step", static_cast<std::int64_t>(c.resorted_at_step));
    f.set_attribute("steady_time", c.steady_time);
    StageSeconds::visit(c.stages, [&](const char *name, double t) { f.set_attribute(std::string("stage_seconds_") + name, t); });
    f.set_attribute("amg_rebuilds", static_cast<std::int64_t>(c.stages.amg_rebuilds));

    write_particle_fields(f, c.particles, false, 2);

    const CsrMatrix &m = c.linear_solver.setup_matrix;
    f.set_attribute("solver_rows", static_cast<std::int64_t>(m.rows));
    f.set_attribute("solver_iterations_after_rebuild", static_cast<std::int64_t>(c.linear_solver.iterations_after_rebuild));
    f.set_attribute("solver_rebuild_pending", static_cast<std::int64_t>(c.linear_solver.rebuild_pending));
    f.write("solver_row_offsets", std::vector<std::int32_t>(m.row_offsets.begin(), m.row_offsets.end()));
    f.write("solver_columns", std::vector<std::int32_t>(m.columns.begin(), m.columns.end()));
    f.write("solver_values", m.values);
    f.write("solver_row_ids", c.linear_solver.setup_row_ids);

    std::string names;
    std::vector<double> times;
    std::vector<std::uint64_t> counts;
    for (const SnapshotRecord &s : c.snapshots) {
      names += s.file + "\n";
      times.push_back(s.time);
      counts.push_back(s.particles);
    }
    f.set_attribute("snapshot_files", names);
    f.write("snapshot_times", times);
    f.write("snapshot_counts", counts);
    std::vector<double> rows;
    const std::size_t columns = c.probe_rows.empty() ? 1 : c.probe_rows.front().size();
    for (const auto &row : c.probe_rows) rows.insert(rows.end(), row.begin(), row.end());
    f.set_attribute("probe_columns", static_cast<std::int64_t>(columns));
    f.write("probe_rows", rows);
  });
}

RunCheckpoint read_checkpoint(const std::filesystem::path &file) {
  Hdf5File f(file, Hdf5File::Mode::read, true);
  if (!f.has("id") || f.attribute_string("format") != format)
    throw std::runtime_error(file.string() + ": not an isph checkpoint of format " + format);
  RunCheckpoint c;
  c.case_name = f.attribute_string("case");
  std::istringstream identity(f.attribute_string("case_identity"));
  for (std::string line; std::getline(identity, line);) c.case_identity.push_back(line);
  c.time = f.attribute_double("time");
  c.step = f.attribute_int("step");
  c.next_output = f.attribute_double("next_output");
  c.next_probe = f.attribute_double("next_probe");
  c.next_checkpoint = f.attribute_double("next_checkpoint");
  c.ppe_iterations_total = f.attribute_int("ppe_iterations_total");
  c.ppe_iterations_max = f.attribute_int("ppe_iterations_max");
  c.statistics_steps = f.attribute_int("statistics_steps");
  c.max_divergence_error = f.attribute_double("max_divergence_error");
  c.wall_seconds = f.attribute_double("wall_seconds");
  c.fluid_particle_steps = f.attribute_double("fluid_particle_steps");
  c.particle_steps = f.attribute_double("particle_steps");
  c.initial_fluid_volume = f.attribute_double("initial_fluid_volume");
  c.fluid_entered = f.attribute_int("fluid_entered");
  c.fluid_left = f.attribute_int("fluid_left");
  c.next_id = static_cast<std::uint64_t>(f.attribute_int("next_id"));
  c.resorted_at_step = f.attribute_int("resorted_at_step");
  c.steady_time = f.attribute_double("steady_time");
  StageSeconds::visit(c.stages, [&](const char *name, double &t) { t = f.attribute_double(std::string("stage_seconds_") + name); });
  c.stages.amg_rebuilds = f.attribute_int("amg_rebuilds");

  read_particle_fields(f, c.particles, true);
  std::size_t cols = 0;
  std::vector<double> buffer;

  CsrMatrix &m = c.linear_solver.setup_matrix;
  m.rows = static_cast<int>(f.attribute_int("solver_rows"));
  c.linear_solver.iterations_after_rebuild = static_cast<int>(f.attribute_int("solver_iterations_after_rebuild"));
  c.linear_solver.rebuild_pending = f.attribute_int("solver_rebuild_pending") != 0;
  std::vector<std::int32_t> ints;
  f.read("solver_row_offsets", ints, cols);
  m.row_offsets.assign(ints.begin(), ints.end());
  f.read("solver_columns", ints, cols);
  m.columns.assign(ints.begin(), ints.end());
  f.read("solver_values", m.values, cols);
  f.read("solver_row_ids", c.linear_solver.setup_row_ids, cols);

  std::istringstream names(f.attribute_string("snapshot_files"));
  std::vector<double> times;
  std::vector<std::uint64_t> counts;
  f.read("snapshot_times", times, cols);
  f.read("snapshot_counts", counts, cols);
  if (counts.size() != times.size()) fail(file, "snapshot_counts", "the snapshot records do not match their times");
  std::string name;
  for (std::size_t k = 0; std::getline(names, name); ++k) {
    if (k >= times.size()) fail(file, "snapshot_files", "more snapshot names than snapshot times");
    c.snapshots.push_back({name, times[k], counts[k]});
  }
  if (c.snapshots.size() != times.size()) fail(file, "snapshot_files", "fewer snapshot names than snapshot times");
  const std::size_t columns = static_cast<std::size_t>(f.attribute_int("probe_columns"));
  f.read("probe_rows", buffer, cols);
  if (columns == 0 || buffer.size() % columns != 0) fail(file, "probe_rows", std::to_string(buffer.size()) + " values are not rows of " + std::to_string(columns));
  for (std::size_t k = 0; k + columns <= buffer.size(); k += columns)
    c.probe_rows.emplace_back(buffer.begin() + k, buffer.begin() + k + columns);
  check_contents(file, c);
  return c;
}

void require_consistent_with_case(const std::filesystem::path &file, const RunCheckpoint &c, int material_count,
                                  const Box<2> &domain) {
  for (std::size_t i = 0; i < c.particles.size(); ++i) {
    if (c.particles.material[i] >= material_count)
      fail(file, "material", "particle " + std::to_string(i) + " has material " + std::to_string(c.particles.material[i]) +
                                 ", the case has " + std::to_string(material_count));
    const Vec<2> &x = c.particles.position[i];
    if ((x.array() < domain.min.array()).any() || (x.array() > domain.max.array()).any()) {
      std::ostringstream s;
      s << "particle " << i << " at (" << x.x() << ", " << x.y() << ") lies outside the case's domain";
      fail(file, "position", s.str());
    }
  }
}

}  // namespace isph
