#pragma once
// What a finished `isph run` left in its output directory, read back for the comparisons:
// summary.json, the probe records of probes.csv and the particle snapshots.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isph/particles/particle_set.hpp"

namespace isph {

struct RunRecords {
  nlohmann::json summary;
  std::vector<std::string> columns;       ///< of probes.csv
  std::vector<std::vector<double>> rows;  ///< one per probe record
};

/// Throws std::runtime_error if summary.json or probes.csv is missing or malformed.
RunRecords read_run(const std::filesystem::path &dir);
/// The index of a probes.csv column; throws std::runtime_error if there is none.
std::size_t column_of(const RunRecords &r, const std::string &name);

struct SnapshotFile {
  double time;
  std::filesystem::path file;
};
/// The run's snapshot files with their times (read without the particles), by time.
std::vector<SnapshotFile> snapshot_files(const std::filesystem::path &dir);
/// The snapshots of the run with time in [from, to], read whole.
std::vector<ParticleSet<2>> snapshots_in(const std::filesystem::path &dir, double from, double to);

}  // namespace isph
