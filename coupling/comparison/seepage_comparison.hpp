#pragma once
// The cross-check of a particle run against the continuum reference on the same case
// (benchmarks.md §7): the ISPH steady heads, time-averaged over the run's steady window, against
// the FE solution at the transducers, along the dam base and at the phreatic line; what happens
// across each material interface; the L2 difference of the head over the saturated porous body.
// Used by `isph compare`; the plots and the report are written from what this computes.
#include <filesystem>
#include <string>
#include <vector>

#include "coupling/case/case.hpp"
#include "reference/seepage.hpp"

namespace isph {

struct ProbeComparison {
  std::string name;
  Vec2 position;
  double isph, isph_std;  ///< time-averaged pressure head over the steady window and its std [m]
  double fe;              ///< FE pressure head [m]
  double difference;      ///< isph − fe [m]
  double relative;        ///< difference / H1 (FE upstream level)
  double fe_kernel = NAN; ///< FE pressure head with the particles' porosity field, if run [m]
};

struct ProfilePoint {
  double x;
  double isph, isph_std;  ///< over the snapshots of the window [m]
  double fe;
};

/// One sample across a material interface: points δ = 2h either side along the face normal.
struct InterfaceSample {
  std::string interface;  ///< "zone/edge k": fluid–porous or porous–porous
  std::string kind;
  Vec2 point;             ///< on the face
  double isph_gradient;   ///< (ψ_out − ψ_in) / 2δ from the ISPH heads [-]
  double fe_gradient;     ///< the same from the FE (NaN where one side is outside the body)
  double volume_ratio;    ///< mean particle volume inside / outside (ISPH)
  double expected_ratio;  ///< n_out / n_in: V = V_0/φ
};

struct SeepageComparison {
  std::string case_name;
  std::filesystem::path run_directory;  ///< the particle run compared
  double fe_upstream_level = 0.0;
  /// The FE with the particles' kernel-smoothed porosity (reference.porosity: particle_kernel):
  /// the part of ISPH − FE that the smoothing of the zone faces explains (benchmarks.md §7).
  double fe_kernel_upstream_level = NAN;
  double isph_upstream_level = NAN;  ///< the time-averaged gauge station named "reservoir", if any
  bool steady = false;
  double steady_time = NAN;
  double window_from = 0.0, window_to = 0.0;  ///< the ISPH averaging window [s]
  int snapshots_averaged = 0;
  double isph_discharge_in = NAN, isph_discharge_out = NAN, q = NAN;
  std::vector<ProbeComparison> probes;
  std::vector<ProfilePoint> base_profile;
  std::vector<Vec2> isph_phreatic, fe_phreatic;
  std::vector<InterfaceSample> interfaces;
  double l2_head = NAN;  ///< ‖ψ_isph − ψ_fe‖₂ over the saturated porous body, relative to H1
  double tolerance = 0.05;
  std::string verdict;
};

/// Compares the run in `run_directory` (its summary.json, probes.csv and snapshots) with the solved
/// reference; `fe_kernel` (may be null) is the reference solved with the particles' porosity field.
/// Throws std::runtime_error if the run's outputs are missing.
SeepageComparison compare_with_reference(const Case &c, const std::filesystem::path &run_directory,
                                         const reference::Seepage &fe, const reference::Seepage *fe_kernel,
                                         double tolerance);

/// OUT/compare.csv, base_profile.csv, phreatic_lines.csv, interfaces.csv and comparison.json.
void write_comparison(const SeepageComparison &comparison, const std::filesystem::path &directory);

}  // namespace isph
