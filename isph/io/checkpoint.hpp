#pragma once
// Checkpoints: the complete state of a run in one HDF5 file (written atomically), so that
// `isph run --restart OUT/checkpoint.h5` continues exactly where the run stopped — bit for bit
// the same particle state as an uninterrupted run at the same thread count.
#include <filesystem>
#include <string>
#include <vector>

#include "isph/io/particle_snapshot.hpp"
#include "isph/ppe/linear_solver.hpp"
#include "isph/step/step_report.hpp"

namespace isph {

struct RunCheckpoint {
  std::string case_name;
  std::vector<std::string> case_identity;  ///< Case::restart_identity of the run that wrote it
  ParticleSet<2> particles;  ///< every field of the table
  // solver
  double time = 0.0;
  long step = 0;
  LinearSolverState linear_solver;
  std::int64_t fluid_entered = 0, fluid_left = 0;  ///< through the open boundaries since the start
  std::uint64_t next_id = 0;                       ///< the id the next spawned particle takes
  long resorted_at_step = 0;                       ///< the step whose starting state was last re-sorted
  // run driver
  double next_output = 0.0, next_probe = 0.0, next_checkpoint = 0.0;
  std::vector<SnapshotRecord> snapshots;
  std::vector<std::vector<double>> probe_rows;  ///< time + one value per probe column
  long ppe_iterations_total = 0, ppe_iterations_max = 0, statistics_steps = 0;
  double max_divergence_error = 0.0, wall_seconds = 0.0, fluid_particle_steps = 0.0, particle_steps = 0.0;
  double initial_fluid_volume = 0.0;
  double steady_time = -1.0;  ///< when the steady-state detector fired (−1: not yet)
  StageSeconds stages;        ///< the stage split since the start
};

void write_checkpoint(const std::filesystem::path &file, const RunCheckpoint &c);
/// Reads a checkpoint and checks every dataset before anything uses it: sizes, particle kinds,
/// finite values, positive volumes and masses, the CSR structure of the stored PPE matrix, the
/// snapshot and probe records. Throws std::runtime_error "FILE: DATASET: what is wrong".
RunCheckpoint read_checkpoint(const std::filesystem::path &file);
/// Refuses (as read_checkpoint does) what only the case can judge: a particle whose material is
/// not one of the case's `material_count`, or that lies outside the case's domain.
void require_consistent_with_case(const std::filesystem::path &file, const RunCheckpoint &c, int material_count,
                                  const Box<2> &domain);

}  // namespace isph
