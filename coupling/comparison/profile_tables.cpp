#include "coupling/comparison/profile_tables.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "coupling/comparison/run_records.hpp"
#include "coupling/comparison/table_format.hpp"
#include "isph/diagnostics/probes.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

namespace fs = std::filesystem;

std::string profile_verdict(const Case &c, const ProfileComparison &p) {
  const double target = c.measured ? c.measured->rms_target : NAN;
  std::ostringstream v;
  v.precision(3);
  if (p.points == 0) {
    v << "NOT SCORED: no data point in t = " << p.protocol.score_from << "–" << p.protocol.score_to
      << " s was reached by the run";
    return v.str();
  }
  v << (p.rms <= target ? "AGREES" : "DIFFERS") << ": free-surface RMS " << 1e3 * p.rms << " mm over t = "
    << p.protocol.score_from << "–" << p.protocol.score_to << " s (" << p.points << " points, target " << 1e3 * target
    << " mm)";
  if (p.unreached) v << "; " << p.unreached << " data time(s) after the end of the run not scored";
  return v.str();
}

void write_profile_tables(const Case &c, const ScoredRun &run, const fs::path &dir) {
  std::ostringstream points, surface, cloud;
  points << "time,x,measured,computed,scored\n";
  surface << "time,x,eta\n";
  cloud << "time,x,y,phi,p\n";
  const StepContext<2> context(c);
  const double dx = 0.5 * c.isph.particle_spacing;
  // η(x) over the span of the data, where the measurement says something.
  double from = c.domain.max.x(), to = c.domain.min.x();
  for (const ProfileScore &s : run.comparison.scores)
    for (const ProfileSample &p : s.samples) from = std::min(from, p.x), to = std::max(to, p.x);
  for (const ProfileScore &s : run.comparison.scores) {
    if (!std::isfinite(s.snapshot_time)) continue;
    for (const ProfileSample &p : s.samples)
      points << csv_number(s.time) << "," << csv_number(p.x) << "," << csv_number(p.measured) << ","
             << csv_number(p.computed) << "," << (p.scored ? 1 : 0) << "\n";
    const ParticleSet<2> particles = read_particle_snapshot(s.snapshot);
    const ProbeSampler<2> sampler(context, particles);
    for (double x = from; x <= to + 1e-12; x += dx)
      surface << csv_number(s.time) << "," << csv_number(x) << "," << csv_number(sampler.surface_elevation(x)) << "\n";
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (particles.kind[i] == ParticleKind::fluid)
        cloud << csv_number(s.time) << "," << csv_number(particles.position[i].x()) << ","
              << csv_number(particles.position[i].y()) << "," << csv_number(particles.volume_fraction[i]) << ","
              << csv_number(particles.pressure[i]) << "\n";
  }
  write_text_atomically(dir / "profile_points.csv", points.str());
  write_text_atomically(dir / "surface.csv", surface.str());
  write_text_atomically(dir / "particles.csv", cloud.str());

  const ProfileProtocol &protocol = run.comparison.protocol;
  nlohmann::json j;
  j["case"] = c.name;
  j["label"] = run.label;
  j["run_directory"] = run.run_directory.string();
  j["volume_variation"] = c.isph.volume_variation;
  j["particle_spacing"] = c.isph.particle_spacing;
  j["faces"] = protocol.faces;
  j["exclusion"] = protocol.exclusion;
  j["score_window"] = {protocol.score_from, protocol.score_to};
  j["points"] = run.comparison.points;
  j["rms"] = json_number(run.comparison.rms);
  j["rms_target"] = c.measured ? json_number(c.measured->rms_target) : nlohmann::json(nullptr);
  j["unreached_data_times"] = run.comparison.unreached;
  j["verdict"] = run.verdict;
  nlohmann::json polygons = nlohmann::json::array();
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::porous) {
      nlohmann::json polygon = nlohmann::json::array();
      for (const Vec2 &v : r.polygon.vertices()) polygon.push_back({v.x(), v.y()});
      polygons.push_back(polygon);
    }
  j["porous_polygons"] = polygons;
  nlohmann::json times = nlohmann::json::array();
  for (const ProfileScore &s : run.comparison.scores)
    times.push_back({{"time", s.time}, {"snapshot_time", json_number(s.snapshot_time)}, {"points", s.scored},
                     {"rms", json_number(s.rms)}});
  j["times"] = times;
  write_text_atomically(dir / "comparison.json", j.dump(2) + "\n");
}

void write_profile_summary(const Case &c, const std::vector<ScoredRun> &runs, const std::vector<MeasuredProfile> &profiles,
                           const fs::path &dir) {
  std::ostringstream scores;
  scores << "variant,from,to,points,rms\n";
  for (const ScoredRun &r : runs) {
    for (const ProfileScore &s : r.comparison.scores)
      scores << r.label << "," << csv_number(s.time) << "," << csv_number(s.time) << "," << s.scored << ","
             << csv_number(s.rms) << "\n";
    scores << r.label << "," << csv_number(r.comparison.protocol.score_from) << ","
           << csv_number(r.comparison.protocol.score_to) << "," << r.comparison.points << "," << csv_number(r.comparison.rms)
           << "\n";
  }
  write_text_atomically(dir / "scores.csv", scores.str());

  if (!c.measured || c.measured->gauge.empty()) return;
  const std::string &station = c.measured->gauge;
  double x = NAN;
  for (const GaugeStation &s : c.gauge_stations)
    if (s.name == station) x = s.x;
  std::ostringstream gauge;
  gauge << "source,time,eta\n";
  for (const ScoredRun &r : runs) {
    const RunRecords records = read_run(r.run_directory);
    const std::size_t t = column_of(records, "time"), eta = column_of(records, station);
    for (const std::vector<double> &row : records.rows)
      gauge << (r.label.empty() ? "ISPH" : r.label) << "," << csv_number(row[t]) << "," << csv_number(row[eta]) << "\n";
  }
  for (const MeasuredProfile &p : profiles)
    gauge << "measured," << csv_number(p.time) << "," << csv_number(interpolate_profile(p, x)) << "\n";
  write_text_atomically(dir / "gauge.csv", gauge.str());
}

}  // namespace isph
