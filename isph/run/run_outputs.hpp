#pragma once
// The files a run writes, each rewritten whole and atomically: snapshots and their XDMF index,
// probes.csv, the checkpoint and summary.json. Their contents accumulate in the run driver's part of
// the checkpoint (RunCheckpoint), so a restarted run continues them.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "coupling/case/case.hpp"
#include "isph/io/checkpoint.hpp"
#include "isph/projection/isph_solver.hpp"

namespace isph {

class RunOutputs {
 public:
  RunOutputs(const Case &c, const std::filesystem::path &directory, RunCheckpoint &state)
      : case_(c), directory_(directory), state_(state) {}

  /// One row of probes.csv: the time, the pressure head at every point probe, the free-surface
  /// elevation at every gauge station.
  void record_probes(const IsphSolver<2> &solver);
  void write_snapshot(const IsphSolver<2> &solver);
  /// The files that grow during a run: the XDMF index and probes.csv.
  void write_growing_files();
  void write_checkpoint(const IsphSolver<2> &solver, double wall_seconds);
  void write_summary(const IsphSolver<2> &solver, const std::string &status, const std::string &diagnosis,
                     double wall_seconds);

 private:
  void write_open_boundary_summary(const IsphSolver<2> &solver, nlohmann::json &summary) const;

  const Case &case_;
  std::filesystem::path directory_;
  RunCheckpoint &state_;
};

/// The columns of probes.csv: time, the point probes (pressure head [m]), the gauge stations
/// (free-surface elevation [m]) and, with open boundaries, Q_in, Q_out [m²/s] (means over the probe
/// interval), V_in, V_out [m²] (since the start) and fluid_volume Σ φ_i V_i [m²].
std::vector<std::string> probe_columns(const Case &c);

/// OpenMP threads of the run.
int thread_count();
/// h:mm:ss, or "?".
std::string format_duration(double seconds);

}  // namespace isph
