// Open boundaries (formulation §14, isph/boundaries/open_boundaries.hpp) against closed forms: the
// inflow buffer delivers q exactly (counted in columns), a tank filled through a submerged inlet rises
// at q/W with a hydrostatic bed pressure (the buffer's role in the PPE: a moving wall whose pressure
// follows the reservoir), ids stay unique and the order cell-sorted; the steady-state detector on
// synthetic records.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

#include "isph/diagnostics/volumes.hpp"
#include "isph/run/steady_state.hpp"
#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

// A tank 0.4 m wide, 0.1 m of water at rest, filled through a 0.06 m inlet at the bottom of the left
// wall with q = 0.01 m²/s (U_in = q / (3 d_0) = 0.167 m/s): H(t) = 0.1 + q t / 0.4.
const std::string filling_tank =
    "name: filling_tank\n"
    "domain: {min: [-0.2, -0.2], max: [0.6, 0.6]}\n"
    "regions: {water: {kind: fluid, polygon: [[0, 0], [0.4, 0], [0.4, 0.1], [0, 0.1]]}}\n"
    "walls:\n"
    "  floor: {polyline: [[-0.2, 0], [0.4, 0]]}\n"
    "  left: {polyline: [[0, 0.5], [0, 0.06]]}\n"
    "  right: {polyline: [[0.4, 0], [0.4, 0.5]]}\n"
    "boundaries: {inflow: {segment: [[0, 0.06], [0, 0]], unit_discharge: 0.01}}\n"
    "probes: {points: {bed: [0.3, 0.0]}, stations: {level: 0.3}}\n"
    "isph: {particle_spacing: 0.02, end_time: 10}\n";

TEST(OpenBoundaries, InletDeliversTheDischargeInWholeColumns) {
  testing_support::SolverRun run(filling_tank);
  const double d0 = 0.02, q = 0.01, U = q / (3 * d0), T = 1.0;
  const std::size_t fluid0 = run.particles().count(ParticleKind::fluid);
  run.run_to(T);
  // Column k (k = 0, 1, …) starts (k + ½) d_0 upstream of the inlet and crosses at (k + ½) d_0 / U.
  const long columns = static_cast<long>(std::floor(run.solver->time() * U / d0 + 0.5));
  const std::int64_t entered = run.solver->open_boundary_counts().entered;
  EXPECT_EQ(entered, 3 * columns);
  EXPECT_EQ(run.particles().count(ParticleKind::fluid), fluid0 + static_cast<std::size_t>(entered));
  // the delivered volume is q t to within one column (3 V_0)
  EXPECT_NEAR(entered * d0 * d0, q * run.solver->time(), 3 * d0 * d0 + 1e-12);
  // the fluid volume Σ φ V is N V_0: the bookkeeping closes to round-off
  EXPECT_NEAR(fluid_volume(run.particles()), (fluid0 + entered) * d0 * d0, 1e-12);
  // the buffer keeps its columns: as many buffer particles as at the start
  EXPECT_EQ(run.particles().count(ParticleKind::buffer), 3u * static_cast<std::size_t>(run.c.layers_for_support()));
}

TEST(OpenBoundaries, SpawnedParticlesHaveFreshIdsAndTheSetStaysCellSorted) {
  testing_support::SolverRun run(filling_tank);
  const std::size_t n0 = run.particles().size();
  run.run_to(0.3);
  // step on to the next step that converts a column: the set is re-sorted at its end
  const std::int64_t before = run.solver->open_boundary_counts().entered;
  while (run.solver->open_boundary_counts().entered == before) run.solver->advance();
  const ParticleSet<2> &p = run.particles();
  const std::set<std::uint64_t> ids(p.id.begin(), p.id.end());
  EXPECT_EQ(ids.size(), p.size());                                     // unique
  EXPECT_EQ(*ids.rbegin() + 1, static_cast<std::uint64_t>(p.size()));  // nothing removed: 0 … N−1
  EXPECT_GT(p.size(), n0);
  // cell-sorted: the cell keys of the neighbour grid do not decrease along the arrays
  const StepContext<2> context(run.c);
  for (std::size_t i = 1; i < p.size(); ++i)
    ASSERT_LE(context.grid.key(p.position[i - 1]), context.grid.key(p.position[i])) << "particle " << i;
}

// The tank rises at q/W: the gauge level and the bed pressure head follow H(t) = H0 + q t / W.
// Readings over t = 3–4 s (41 samples): the instantaneous bed head has isolated spikes of up to 5 cm
// when a column enters (so its median is taken), and the gauge (highest particle + d_0/2) reads a
// disordered surface 3–6 mm high (its mean is the steadier figure). Four solver variants that differ
// only in round-off put the gauge's mean at 3.2–4.6 mm and the bed's median at 2.7–5.1 mm; the
// medians of 3.5–4 s alone spread over 3.4–9.0 mm, a draw rather than a measurement
// (docs/validation.md §6.1). Tolerance 6 mm: after 4 s the level has risen 100 mm, so a blocked
// inlet or a doubled discharge misses by more than 12 times the tolerance.
TEST(OpenBoundaries, TankFilledThroughASubmergedInletRisesAtQOverW) {
  testing_support::SolverRun run(filling_tank);
  const double q = 0.01, W = 0.4, H0 = 0.1;
  // Samples over t = 1–6 s (201): the gauge's level and the bed's pressure head, and the buffer's
  // first column, its mean extrapolated total head p/(ρ_0 g) + y and the spread of those heads.
  std::vector<double> times, level, level_above_H, bed_minus_level, buffer, spread;
  for (double t = 1.0; t <= 6.0 + 1e-9; t += 0.025) {
    run.run_to(t);
    const double H = H0 + q * run.solver->time() / W;
    const double gauge = run.solver->surface_elevation_at(0.3);
    times.push_back(run.solver->time());
    level.push_back(gauge);
    level_above_H.push_back(gauge - H);
    bed_minus_level.push_back(run.solver->pressure_head_at(Vec2(0.3, 0.0)) - gauge);
    const ParticleSet<2> &p = run.particles();
    double head = 0.0, lowest = 1e9, highest = -1e9;
    int column = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::buffer || p.position[i].x() < -0.02) continue;
      const double h = p.pressure[i] / (1000 * 9.81) + p.position[i].y();
      head += h;
      lowest = std::min(lowest, h);
      highest = std::max(highest, h);
      ++column;
    }
    ASSERT_GT(column, 0);
    buffer.push_back(head / column - gauge);
    spread.push_back(highest - lowest);
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  auto mean = [](const std::vector<double> &v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  // The rise rate: the least-squares slope of the level is q/W within 10 % (docs/validation.md
  // §6.1: over 5 s the sloshing averages out; six round-off variants of the solver gave −2.6 to
  // +3.1 %, and a blocked or doubled inlet would be off by 100 %).
  const double t_mean = mean(times), level_mean = mean(level);
  double covariance = 0.0, variance = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    covariance += (times[k] - t_mean) * (level[k] - level_mean);
    variance += (times[k] - t_mean) * (times[k] - t_mean);
  }
  EXPECT_NEAR(covariance / variance, q / W, 0.10 * q / W);
  // The level itself: H(t) within 6 mm on average (the gauge reads 2.5–4.4 mm high: docs/validation.md §6.1).
  EXPECT_NEAR(mean(level_above_H), 0.0, 6e-3);
  // The bed is hydrostatic under the level it carries: median bed head minus level within 3 mm.
  EXPECT_NEAR(median(bed_minus_level), 0.0, 3e-3);
  // The buffer's pressures follow the reservoir: the mean extrapolated total head of the buffer's
  // first column is the gauge's level within 4.5 mm (the dynamic head U²/2g is 1.4 mm), and the
  // column is hydrostatic (its particles' total heads agree within 4.5 mm); medians (the buffer
  // spikes with the bed head: at single instants it was 0.4–37 mm off).
  EXPECT_NEAR(median(buffer), 0.0, 4.5e-3);
  EXPECT_LT(median(spread), 4.5e-3);
}

// The detector on synthetic records: columns time, one probe, V_in, V_out as probe_columns lays
// them out for a case with one point probe and open boundaries.
struct SyntheticRecords {
  Case c = load_case_from_text(
      "name: s\ndomain: {min: [-1, -1], max: [10, 2]}\nwalls: {floor: {polyline: [[-1, 0], [9, 0]]}}\n"
      "boundaries: {inflow: {segment: [[0, 0.1], [0, 0]], unit_discharge: 0.01}, outflow: {x: 8}}\n"
      "probes: {points: {P: [5, 0]}}\nisph: {particle_spacing: 0.02, end_time: 100, probe_interval: 0.1, "
      "steady_state: {window: 10, tolerance: 0.001}}\n",
      "s.yaml", {});
  ProbeLayout layout{c};
  std::vector<std::vector<double>> rows;
  /// head(t) and Q_out(t) sampled every 0.1 s up to t_end.
  template <typename H, typename Q>
  void fill(double t_end, H head, Q q_out) {
    double V_out = 0.0;
    for (int k = 0; k * 0.1 <= t_end + 1e-9; ++k) {
      const double t = k * 0.1;
      if (k > 0) V_out += 0.1 * q_out(t);
      rows.push_back({t, head(t), 0.0, 0.0, 0.01 * t, V_out, 0.0});
    }
  }
};

TEST(SteadyState, SettledHeadAndBalancedOutflowAreSteady) {
  SyntheticRecords r;
  ASSERT_EQ(r.layout.names.size(), 7u);  // time, P, Q_in, Q_out, V_in, V_out, fluid_volume
  ASSERT_EQ(*r.layout.v_out, 5u);
  // a head relaxing as 0.5 (1 − e^{−t/5}) with a 2 mm ripple; the outflow already at q
  r.fill(60, [](double t) { return 0.5 * (1 - std::exp(-t / 5)) + 0.002 * std::sin(7 * t); }, [](double) { return 0.01; });
  const SteadyStateSettings &s = r.c.isph.steady_state;
  // the window means at t = 60 differ by 0.5 e^{−10}(e² − 1)... ≪ 1 mm: steady
  EXPECT_TRUE(is_steady(r.rows, r.layout, s, 0.01));
  // at t = 25 they still differ by 0.5 (e^{−1} − e^{−3}) (1 − e^{−2}) / 2 ≈ 6 mm: not steady
  std::vector<std::vector<double>> early(r.rows.begin(), r.rows.begin() + 251);
  EXPECT_FALSE(is_steady(early, r.layout, s, 0.01));
}

TEST(SteadyState, OutflowShortOfTheInflowIsNotSteady) {
  SyntheticRecords r;
  r.fill(60, [](double) { return 0.3; }, [](double) { return 0.0098; });  // 2 % short
  EXPECT_FALSE(is_steady(r.rows, r.layout, r.c.isph.steady_state, 0.01));
  SyntheticRecords r2;
  r2.fill(60, [](double) { return 0.3; }, [](double) { return 0.00995; });  // 0.5 % short
  EXPECT_TRUE(is_steady(r2.rows, r2.layout, r2.c.isph.steady_state, 0.01));
}

TEST(SteadyState, WindowStatisticsAreMeanAndStandardDeviation) {
  SyntheticRecords r;
  r.fill(20, [](double t) { return t < 10 - 1e-9 ? 0.0 : (static_cast<int>(std::lround(t * 10)) % 2 ? 1.0 : 3.0); },
         [](double) { return 0.01; });
  const ColumnStatistics st = column_statistics(r.rows, 1, 10.0, 20.0);
  EXPECT_EQ(st.samples, 101u);
  EXPECT_NEAR(st.mean, (51 * 3.0 + 50 * 1.0) / 101, 1e-12);
  EXPECT_NEAR(st.std, std::sqrt(51.0 * 50.0) * 2.0 / 101, 1e-12);
  EXPECT_NEAR(mean_discharge(r.rows, 5, 10.0, 20.0), 0.01, 1e-15);
}

}  // namespace
}  // namespace isph
