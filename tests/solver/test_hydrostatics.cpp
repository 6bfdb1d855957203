// Hydrostatic tank (issue 3; benchmarks.md §5.1 without the porous layer): after settling the
// pressure head at five depths is within 1 % of H − y, max |u| < 1e-3 √(gH), no particle drift by
// t = 10 s; the first-step bed pressure is within 3 % of ρgH (formulation §13.2). Tolerances are
// justified in docs/validation.md §2.
#include <cmath>

#include <gtest/gtest.h>

#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

using testing_support::SolverRun;
using testing_support::tank_case;

constexpr double H = 0.5, L = 1.0, d0 = 0.02, g = 9.81;

double max_speed(const ParticleSet<2> &p) {
  double u = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) u = std::max(u, p.velocity[i].norm());
  return u;
}

TEST(HydrostaticTank, FirstStepBedPressureIsRhoGH) {
  SolverRun run(tank_case(L, H, d0));
  run.solver->advance();
  // Floor transducer at the centre: within 3 % of ρgH (a doubled Neumann condition or the naive HL
  // factor would be far off).
  EXPECT_NEAR(run.solver->pressure_head_at(Vec2(0.5 * L, 0.0)), H, 0.03 * H);
}

TEST(HydrostaticTank, SettlesToHydrostaticPressureWithoutDrift) {
  SolverRun run(tank_case(L, H, d0));
  std::vector<Vec2> start;
  for (std::size_t i = 0; i < run.particles().size(); ++i) start.push_back(run.particles().position[i]);
  std::vector<std::uint64_t> start_id = run.particles().id;
  run.run_to(10.0);
  const ParticleSet<2> &p = run.particles();
  for (double y : {0.02, 0.10, 0.20, 0.30, 0.45})
    EXPECT_NEAR(run.solver->pressure_head_at(Vec2(0.5 * L, y)), H - y, 0.01 * (H - y)) << "y = " << y;
  EXPECT_LT(max_speed(p), 1e-3 * std::sqrt(g * H));
  // Drift: every particle within 0.1 d0 of where it started (ids survive re-sorting).
  std::map<std::uint64_t, Vec2> where;
  for (std::size_t i = 0; i < start.size(); ++i) where[start_id[i]] = start[i];
  double drift = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) drift = std::max(drift, (p.position[i] - where[p.id[i]]).norm());
  EXPECT_LT(drift, 0.1 * d0);
}

TEST(HydrostaticTank, OnlyTheTopRowIsFreeSurface) {
  SolverRun run(tank_case(L, H, d0));
  run.run_to(0.1);
  const ParticleSet<2> &p = run.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    const bool top = p.position[i].y() > H - d0;
    EXPECT_EQ(p.free_surface[i] != 0, top) << "particle at (" << p.position[i].x() << ", " << p.position[i].y() << ")";
  }
}

// GC switch (formulation §9.4): without GC the pressure gradient of the hydrostatic field is
// under-estimated by B_yy, so after the first step from rest interior particles move down at
// (1 − B_yy) g Δt, with B_yy = 0.9638 at h/d = 1.2 (formulation §6.4); with GC they stay at rest.
TEST(SchemeSwitches, GradientCorrectionRemovesTheHydrostaticImbalance) {
  for (bool gc : {true, false}) {
    SolverRun run(tank_case(L, H, d0), {std::string("isph.schemes.GC=") + (gc ? "true" : "false")});
    const StepReport r = run.solver->advance();
    const double expected = gc ? 0.0 : -(1.0 - run.solver->lattice().gc_diagonal) * g * r.dt;
    const ParticleSet<2> &p = run.particles();
    int checked = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 &x = p.position[i];
      if (p.kind[i] != ParticleKind::fluid || x.x() < 0.1 || x.x() > 0.9 || x.y() < 0.1 || x.y() > 0.4) continue;
      // 5 % of the predicted imbalance: the lattice is exact in the interior, so only the
      // solver tolerance and the far-away walls remain.
      EXPECT_NEAR(p.velocity[i].y(), expected, 0.05 * (1.0 - 0.9638) * g * r.dt) << gc;
      EXPECT_NEAR(p.velocity[i].x(), 0.0, 0.05 * (1.0 - 0.9638) * g * r.dt) << gc;
      ++checked;
    }
    EXPECT_GT(checked, 100);
  }
}

// The post-projection divergence error is a diagnostic (isph.divergence_check_interval): evaluated
// on every N-th step only, and whether it is evaluated changes nothing of the state.
TEST(DivergenceCheck, EveryNthStepAndTheStateIsUnchanged) {
  SolverRun every(tank_case(0.4, 0.2, 0.02), {"isph.divergence_check_interval=1"});
  SolverRun third(tank_case(0.4, 0.2, 0.02), {"isph.divergence_check_interval=3"});
  for (int k = 0; k < 9; ++k) {
    const StepReport a = every.solver->advance(), b = third.solver->advance();
    EXPECT_GT(a.max_divergence_error, 0.0) << "step " << k;
    if (k % 3 == 0)
      EXPECT_EQ(b.max_divergence_error, a.max_divergence_error) << "step " << k;
    else
      EXPECT_EQ(b.max_divergence_error, 0.0) << "step " << k;
  }
  EXPECT_EQ(every.particles().position, third.particles().position);
  EXPECT_EQ(every.particles().velocity, third.particles().velocity);
  EXPECT_EQ(every.particles().pressure, third.particles().pressure);
}

}  // namespace
}  // namespace isph
