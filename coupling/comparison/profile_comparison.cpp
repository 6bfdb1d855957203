#include "coupling/comparison/profile_comparison.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "coupling/comparison/run_records.hpp"
#include "isph/diagnostics/probes.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

ProfileProtocol benchmark_protocol(const Case &c, double from, double to) {
  ProfileProtocol p;
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::porous) {
      const Box<2> b = r.polygon.bounding_box();
      p.faces.push_back(b.min.x());
      p.faces.push_back(b.max.x());
    }
  p.exclusion = 2.0 * c.smoothing_length();
  p.score_from = from;
  p.score_to = to;
  return p;
}

ProfileProtocol measured_protocol(const Case &c) {
  if (!c.measured) throw std::logic_error("measured_protocol: the case has no measured data");
  return benchmark_protocol(c, c.measured->score_from, c.measured->score_to);
}

std::vector<MeasuredProfile> read_measured_profiles(const MeasuredData &measured) {
  std::vector<MeasuredProfile> profiles;
  for (const MeasuredProfileFile &f : measured.profiles) profiles.push_back(read_measured_profile(f.file, f.time));
  return profiles;
}

void require_snapshots_at_data_times(const Case &c) {
  if (!c.measured) return;
  const double interval = c.isph.output_interval;
  for (const MeasuredProfileFile &f : c.measured->profiles) {
    if (f.time > c.isph.end_time + 1e-12) continue;  // after the run: listed unscored
    // Snapshots fall on the first step at or past each multiple of the interval: within dt_max.
    const double off = f.time - interval * std::round(f.time / interval);
    if (std::abs(off) > 1e-9 * std::max(1.0, f.time)) {
      std::ostringstream m;
      m << "the snapshots every " << interval << " s miss the measured profile '" << f.name << "' at t = " << f.time
        << " s; use an interval that divides the data times (e.g. 0.1)";
      c.fail("isph.output_interval", m.str());
    }
  }
}

ProfileComparison compare_with_profiles(const Case &c, const std::filesystem::path &run_dir,
                                        const std::vector<MeasuredProfile> &profiles, const ProfileProtocol &protocol) {
  const std::vector<SnapshotFile> snapshots = snapshot_files(run_dir);
  const StepContext<2> context(c);
  ProfileComparison out;
  out.protocol = protocol;
  const double run_end = snapshots.empty() ? 0.0 : snapshots.back().time;
  double pooled = 0.0;
  for (const MeasuredProfile &data : profiles) {
    if (!snapshots.empty() && data.time > run_end + c.isph.dt_max + 1e-12) {
      out.scores.push_back({data.time, std::numeric_limits<double>::quiet_NaN(), {}, {}, 0,
                            std::numeric_limits<double>::quiet_NaN()});
      ++out.unreached;
      continue;
    }
    const SnapshotFile *nearest = nullptr;
    for (const SnapshotFile &s : snapshots)
      if (!nearest || std::abs(s.time - data.time) < std::abs(nearest->time - data.time)) nearest = &s;
    if (!nearest || std::abs(nearest->time - data.time) > c.isph.dt_max + 1e-12) {
      std::ostringstream m;
      m << run_dir.string() << ": no snapshot at t = " << data.time << " s, the time of " << data.file.string()
        << (nearest ? " (nearest " + std::to_string(nearest->time) + " s)" : std::string(" (no snapshots)"))
        << ": write snapshots at the data times (isph.output_interval)";
      throw std::runtime_error(m.str());
    }
    const ParticleSet<2> particles = read_particle_snapshot(nearest->file);
    const ProbeSampler<2> sampler(context, particles);
    ProfileScore score{data.time, nearest->time, nearest->file, {}, 0, 0.0};
    double sum = 0.0;
    for (const Vec2 &point : data.points) {
      bool scored = true;
      for (const double face : protocol.faces) scored &= std::abs(point.x() - face) >= protocol.exclusion;
      const double computed = sampler.surface_elevation(point.x());
      // No water over a data point counts as the bed: a dry stretch where the data show water is an error.
      const double difference = (std::isfinite(computed) ? computed : 0.0) - point.y();
      score.samples.push_back({point.x(), point.y(), computed, scored});
      if (!scored) continue;
      sum += difference * difference;
      ++score.scored;
    }
    score.rms = score.scored ? std::sqrt(sum / score.scored) : std::numeric_limits<double>::quiet_NaN();
    if (data.time >= protocol.score_from - 1e-9 && data.time <= protocol.score_to + 1e-9) {
      pooled += sum;
      out.points += score.scored;
    }
    out.scores.push_back(std::move(score));
  }
  out.rms = out.points ? std::sqrt(pooled / out.points) : std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace isph
