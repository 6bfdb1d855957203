#pragma once
// A transient run against measured free-surface profiles (benchmarks.md §3.6): at every data time
// the run's free-surface elevation η(x) — ProbeSampler::surface_elevation, the one definition the
// gauge stations, these scores and the plots share (inside a porous body the phreatic surface) —
// at the data points of the snapshot written at that time, and the RMS difference, the points
// within `exclusion` of a dam face left out.
#include <filesystem>
#include <vector>

#include "coupling/case/case.hpp"
#include "coupling/comparison/measured_profiles.hpp"

namespace isph {

struct ProfileProtocol {
  std::vector<double> faces;  ///< x of the vertical faces of the porous bodies [m]
  double exclusion = 0.0;     ///< points with |x − face| < exclusion are not scored (2h) [m]
  double score_from = 0.0, score_to = 0.0;  ///< the data times of the overall RMS [s]
};

/// benchmarks.md §3.6: the left and right faces of every porous region (its bounding box), 2h,
/// and the data times from `from` to `to`.
ProfileProtocol benchmark_protocol(const Case &c, double from, double to);

struct ProfileSample {
  double x, measured, computed;  ///< [m]; computed is NaN where the run has no water
  bool scored;
};

struct ProfileScore {
  double time;           ///< of the data [s]
  double snapshot_time;  ///< of the run's snapshot [s] (NaN: after the end of the run, not scored)
  std::filesystem::path snapshot;
  std::vector<ProfileSample> samples;
  int scored = 0;
  double rms = 0.0;      ///< over the scored samples [m] (NaN if none)
};

struct ProfileComparison {
  std::vector<ProfileScore> scores;  ///< one per data time, in data order
  ProfileProtocol protocol;
  int points = 0;                    ///< scored points at the data times of the window
  double rms = 0.0;                  ///< pooled over them [m]
  int unreached = 0;                 ///< data times after the end of the run (not scored)
};

/// The protocol of a case's `measured` section: benchmark_protocol over its scoring window.
ProfileProtocol measured_protocol(const Case &c);
/// The profiles a case's `measured` section names, read. Throws DataError.
std::vector<MeasuredProfile> read_measured_profiles(const MeasuredData &measured);
/// Refuses (Case::fail at isph.output_interval) a snapshot schedule that misses a data time up to
/// the end of the run, before anything is run.
void require_snapshots_at_data_times(const Case &c);

/// Scores the run in `run_directory` against the profiles. Data times after the run's last
/// snapshot are listed unscored; throws std::runtime_error if the run has no snapshot within dt_max
/// of an earlier data time (write snapshots at the data times).
ProfileComparison compare_with_profiles(const Case &c, const std::filesystem::path &run_directory,
                                        const std::vector<MeasuredProfile> &profiles, const ProfileProtocol &protocol);

}  // namespace isph
