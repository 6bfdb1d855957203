#include "coupling/comparison/run_records.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "isph/io/hdf5_file.hpp"
#include "isph/io/particle_snapshot.hpp"

namespace isph {

namespace fs = std::filesystem;

RunRecords read_run(const fs::path &dir) {
  RunRecords r;
  std::ifstream s(dir / "summary.json");
  if (!s) throw std::runtime_error("no ISPH run in " + dir.string() + " (summary.json missing)");
  r.summary = nlohmann::json::parse(s);
  std::ifstream csv(dir / "probes.csv");
  if (!csv) throw std::runtime_error("no probes.csv in " + dir.string());
  std::string line, cell;
  std::getline(csv, line);
  for (std::istringstream header(line); std::getline(header, cell, ',');) r.columns.push_back(cell);
  while (std::getline(csv, line)) {
    std::vector<double> row;
    for (std::istringstream in(line); std::getline(in, cell, ',');) {
      char *end = nullptr;
      const double v = cell == "nan" ? NAN : std::strtod(cell.c_str(), &end);
      if (cell != "nan" && (end == cell.c_str() || *end != '\0'))
        throw std::runtime_error((dir / "probes.csv").string() + ": not a number: '" + cell + "'");
      row.push_back(v);
    }
    if (row.size() == r.columns.size()) r.rows.push_back(std::move(row));
  }
  return r;
}

std::size_t column_of(const RunRecords &r, const std::string &name) {
  const auto it = std::find(r.columns.begin(), r.columns.end(), name);
  if (it == r.columns.end()) throw std::runtime_error("probes.csv has no column '" + name + "'");
  return static_cast<std::size_t>(it - r.columns.begin());
}

std::vector<SnapshotFile> snapshot_files(const fs::path &dir) {
  std::vector<fs::path> files;
  if (fs::exists(dir / "snapshots"))
    for (const auto &e : fs::directory_iterator(dir / "snapshots"))
      if (e.path().extension() == ".h5") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<SnapshotFile> out;
  for (const fs::path &f : files)
    out.push_back({Hdf5File(f, Hdf5File::Mode::read).attribute_double("time"), f});  // no particles read
  return out;
}

std::vector<ParticleSet<2>> snapshots_in(const fs::path &dir, double from, double to) {
  std::vector<ParticleSet<2>> sets;
  for (const SnapshotFile &s : snapshot_files(dir))
    if (s.time >= from - 1e-9 && s.time <= to + 1e-9) sets.push_back(read_particle_snapshot(s.file));
  return sets;
}

}  // namespace isph
