#pragma once
// The tables `isph compare` writes for a run scored against measured profiles
// (coupling/comparison/profile_comparison.hpp); scripts/plot_profiles.py draws the figures from them.
#include <filesystem>
#include <string>
#include <vector>

#include "coupling/comparison/profile_comparison.hpp"

namespace isph {

/// One scored run of a comparison: its label ("" alone, else the study value) and its scores.
struct ScoredRun {
  std::string label;
  std::filesystem::path run_directory;
  ProfileComparison comparison;
  std::string verdict;
};

/// "AGREES|DIFFERS: RMS … mm over t = … s (N points, target … mm)", against measured.rms_target.
std::string profile_verdict(const Case &c, const ProfileComparison &comparison);

/// Into `directory` (the run's variant folder), for every scored data time:
///   profile_points.csv  time,x,measured,computed,scored
///   surface.csv         time,x,eta: the run's η(x) every d_0/2 over the data's x range (NaN: no water)
///   particles.csv       time,x,y,phi,p: the fluid particles of the snapshot (the plots' dimmed cloud)
///   comparison.json     the protocol, the porous polygons, the pooled RMS and the verdict
void write_profile_tables(const Case &c, const ScoredRun &run, const std::filesystem::path &directory);

/// Into `directory`, every run together:
///   scores.csv  variant,from,to,points,rms: one row per data time (from = to), then the pooled window
///   gauge.csv   source,time,eta: the gauge station's record of each run, and the profiles' η at its
///               x (source "measured", benchmarks.md §3.5); not written without measured.gauge
void write_profile_summary(const Case &c, const std::vector<ScoredRun> &runs,
                           const std::vector<MeasuredProfile> &profiles, const std::filesystem::path &directory);

}  // namespace isph
