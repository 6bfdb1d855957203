// Closed-form flows through a uniform porous medium (benchmarks.md §5.3, §5.4):
//  - the body-force driven 1-D Darcy–Forchheimer column, du/dt = G − c1 u − c2 u², free-slip walls,
//    periodic in x: the transient u(t) and the steady u∞ of the *pore* velocity u (formulation §1.2),
//    with the quadratic term on and off — this settles the velocity convention;
//  - the Brinkman channel between no-slip walls (linear drag only), steady profile.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

constexpr double G = 0.981, n = 0.41, D = 0.03504, nu = 1e-6;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

using testing_support::read_text;

// A fully periodic box (no walls, benchmarks.md §5.3) of 0.5 m × 0.26 m of gravel, whole rows and
// columns of the d0/√n lattice; the same file drives the regression check of the step.
const std::string column_file = std::string(ISPH_SOURCE_DIR) + "/tests/regression/cases/forchheimer_column.yaml";

std::vector<std::string> column_overrides(double d50, double beta) {
  return {"materials.gravel.d50=" + num(d50), "materials.gravel.resistance.beta=" + num(beta)};
}

/// Mean and spread of the x-velocity of the fluid particles.
std::pair<double, double> mean_velocity(const ParticleSet<2> &p) {
  double s = 0.0, lo = 1e9, hi = -1e9;
  int count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) {
      s += p.velocity[i].x();
      lo = std::min(lo, p.velocity[i].x());
      hi = std::max(hi, p.velocity[i].x());
      ++count;
    }
  return {s / count, hi - lo};
}

void check_column(double d50, double beta) {
  const double c1 = 150 * nu * (1 - n) * (1 - n) / (n * n * d50 * d50);
  const double c2 = beta * (1 - n) / (n * d50);
  // u(t) of benchmarks.md §5.3 (Darcy only: (G/c1)(1 − e^{−c1 t})).
  auto exact = [&](double t) {
    if (c2 == 0.0) return G / c1 * (1 - std::exp(-c1 * t));
    const double lambda = std::sqrt(c1 * c1 + 4 * c2 * G);
    const double u1 = (-c1 + lambda) / (2 * c2), u2 = (-c1 - lambda) / (2 * c2);
    const double e = std::exp(-lambda * t);
    return u1 * u2 * (1 - e) / (u2 - u1 * e);
  };
  testing_support::SolverRun run(read_text(column_file), column_overrides(d50, beta));
  const std::vector<double> times = c2 > 0 ? std::vector<double>{0.02, 0.05, 0.1, 1.0} : std::vector<double>{0.02, 0.05, 0.1, 0.5};
  for (double t : times) {
    run.run_to(t);
    const auto [u, spread] = mean_velocity(run.particles());
    const double reference = exact(run.solver->time());
    std::printf("  d50 %.4f, beta %.2f, t = %.3f s: u = %.6f m/s, closed form %.6f (%.3f %%), spread %.1e\n", d50, beta,
                run.solver->time(), u, reference, 100 * (u / reference - 1), spread);
    // 1 % for the transient (benchmarks.md §5.3); the point-implicit drag at λΔt = 0.008 costs ~0.4 %.
    EXPECT_NEAR(u, reference, 0.01 * reference) << "t = " << t;
    EXPECT_LT(spread, 0.01 * reference);
  }
  if (c2 > 0) {
    const double u_inf = (-c1 + std::sqrt(c1 * c1 + 4 * c2 * G)) / (2 * c2);
    EXPECT_NEAR(u_inf, 0.11508, 1e-5);  // benchmarks.md §5.3 test value (0.115086 printed as 0.11508)
    // Steady: the drag balances G exactly at the fixed point of the point-implicit update: 0.5 %.
    EXPECT_NEAR(mean_velocity(run.particles()).first, u_inf, 0.005 * u_inf);
    // The Darcy flux φ u∞ is the continuum V1 value (seepage-reference.md §9): 0.047185 m/s.
    EXPECT_NEAR(n * u_inf, 0.047185, 5e-6 + 0.005 * 0.047185);
  }
}

TEST(ForchheimerColumn, TransientAndSteadyPoreVelocity) { check_column(D, 1.75); }

// Linear drag only, with a finer grain (c1 = 12.4 1/s, u∞ = 0.079 m/s) so the velocities stay like
// the Forchheimer case's.
TEST(ForchheimerColumn, DarcyOnlyTransient) { check_column(0.005, 0.0); }

// The density relaxation (Asai et al. 2012) is dropped where no known pressure reaches — here the
// whole periodic column, a closed body of water — so with and without it the column moves alike.
// It is removed with the drag factor 1 + Δt c it was added with (ppe/floating_components.cpp);
// removed without it (before issue 9), 20 steps left |Δu| = 4e-4 m/s (4 % of u) and |Δp| = 11 Pa.
// Round-off: (a + r)k − rk ≠ ak in the last bits, so 1e-12 m/s and 1e-9 Pa.
TEST(DensityRelaxation, IsDroppedInAClosedBodyOfPorousWater) {
  testing_support::SolverRun plain(read_text(column_file)), relaxed(read_text(column_file), {"isph.schemes.density_relaxation=0.01"});
  for (int k = 0; k < 20; ++k) {
    plain.solver->advance();
    relaxed.solver->advance();
  }
  const ParticleSet<2> &a = plain.particles(), &b = relaxed.particles();
  ASSERT_EQ(a.id, b.id);
  double du = 0.0, dp = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    du = std::max(du, (a.velocity[i] - b.velocity[i]).norm());
    dp = std::max(dp, std::abs(a.pressure[i] - b.pressure[i]));
  }
  std::printf("  closed porous column, relaxation on/off after 20 steps: max |du| = %.2e m/s, max |dp| = %.2e Pa\n", du, dp);
  EXPECT_LT(du, 1e-12);
  EXPECT_LT(dp, 1e-9);
}

// Brinkman channel (benchmarks.md §5.4): u_t = ν u_yy − c1 u + F between no-slip walls, with
// λ_B = √(ν/c1) = L/5 in a synthetic medium (φ = 0.5, D chosen for c1 = 25 ν/L², no quadratic term).
TEST(BrinkmanChannel, SteadyProfileWithin3Percent) {
  const double L = 1e-3, F = 1e-4, c1 = 25 * nu / (L * L), phi = 0.5;
  const double d50 = std::sqrt(150 * nu * (1 - phi) * (1 - phi) / (phi * phi * c1));
  const double d0 = L / 28, period = 14 * d0;  // fluid lattice at d0/√φ: 20 rows, 10 columns
  const std::string p = num(period), l = num(L);
  char material[256];
  std::snprintf(material, sizeof material, "{porosity: 0.5, d50: %.12g, resistance: {closure: ergun, beta: 0}}", d50);
  const std::string yaml =
      "name: brinkman\nfluid: {density: 1000, kinematic_viscosity: 1.0e-6}\ngravity: [" + num(F) + ", 0]\n"
      "domain: {min: [0, -0.0005], max: [" + p + ", 0.0015], periodic_x: true}\n"
      "materials: {synthetic: " + std::string(material) + "}\n"
      "regions:\n"
      "  water: {kind: fluid, polygon: [[0, 0], [" + p + ", 0], [" + p + ", " + l + "], [0, " + l + "]]}\n"
      "  medium: {kind: porous, material: synthetic, polygon: [[0, -0.0004], [" + p + ", -0.0004], [" + p + ", 0.0014], [0, 0.0014]]}\n"
      "walls:\n  bottom: {polyline: [[0, 0], [" + p + ", 0]]}\n  top: {polyline: [[" + p + ", " + l + "], [0, " + l + "]]}\n"
      "isph: {particle_spacing: " + num(d0) + ", end_time: 1, dt_max: 1.0e-3, ppe: {tolerance: 1.0e-10}}\n";
  testing_support::SolverRun run(yaml);
  run.run_to(0.4);  // 10 e-folds of 1/(c1 + νπ²/L²)
  const double lambda = std::sqrt(nu / c1);
  auto steady = [&](double y) { return F / c1 * (1 - std::cosh((y - L / 2) / lambda) / std::cosh(L / (2 * lambda))); };
  double error = 0.0, peak = 0.0;
  const ParticleSet<2> &q = run.particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.kind[i] != ParticleKind::fluid) continue;
    peak = std::max(peak, steady(q.position[i].y()));
    error = std::max(error, std::abs(q.velocity[i].x() - steady(q.position[i].y())));
  }
  std::printf("  Brinkman: max |u - u_steady| / peak = %.4f (centreline F/c1 x 0.8369 = %.3e m/s)\n", error / peak,
              0.8369 * F / c1);
  EXPECT_NEAR(peak, 0.8369 * F / c1, 0.01 * peak);  // the lattice row nearest the centreline
  EXPECT_LT(error, 0.03 * peak);
}

}  // namespace
}  // namespace isph
