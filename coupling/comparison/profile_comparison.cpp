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

ProfileComparison compare_with_profiles(const Case &c, const std::filesystem::path &run_dir,
                                        const std::vector<MeasuredProfile> &profiles, const ProfileProtocol &protocol) {
  const std::vector<SnapshotFile> snapshots = snapshot_files(run_dir);
  const StepContext<2> context(c);
  ProfileComparison out;
  double pooled = 0.0;
  for (const MeasuredProfile &data : profiles) {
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
    ProfileScore score{data.time, nearest->time, {}, 0, 0.0};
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
