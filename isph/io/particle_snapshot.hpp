#pragma once
// Particle snapshots: one HDF5 file per snapshot (all fields as whole datasets) plus an XDMF index
// that ParaView opens as a time series. Positions and vectors are stored with three components
// (z = 0 in 2-D), the form every XDMF reader accepts.
#include <filesystem>
#include <string>
#include <vector>

#include "isph/particles/particle_set.hpp"

namespace isph {

struct SnapshotRecord {
  std::string file;  ///< HDF5 file name, relative to the XDMF file
  double time;
  std::size_t particles;
};

struct SnapshotMetadata {
  double time = 0.0;
  long step = 0;
  std::string case_name;
};

/// The name of a run's k-th snapshot, relative to its output folder: snapshots/particles_00000k.h5.
std::string snapshot_file_name(std::size_t k);

/// Writes the snapshot atomically.
void write_particle_snapshot(const std::filesystem::path &h5, const ParticleSet<2> &particles,
                             const SnapshotMetadata &meta);
/// Reads a snapshot back (tests, post-processing).
ParticleSet<2> read_particle_snapshot(const std::filesystem::path &h5, SnapshotMetadata *meta = nullptr);

/// Writes (atomically) the XDMF index of a series of snapshots, in the order given.
void write_xdmf_index(const std::filesystem::path &xdmf, const std::vector<SnapshotRecord> &snapshots);

}  // namespace isph
