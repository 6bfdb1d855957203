// The skeleton table (isph/porous/skeleton_table.hpp) against the direct skeleton sums it replaces
// (issue 13 item 1; the bounds are justified in docs/performance.md "Fixed-skeleton fields"):
//  - φ within 1e-5 everywhere (the ripple issue 4 found to matter), at the fluid particles, at the
//    skeleton points (where W's |r|³ term is) and at random points, in a two-material dam and in a
//    fully periodic box; exactly 1 where no skeleton point is within the support;
//  - ∇S (Dφ/Dt) within 1e-3 of h⁻¹Γ_s, the closure weights within 1e-3, the grain size within
//    1e-3 relative, wherever the solid share is above 1e-3 of Γ_s;
//  - the error falls at order 2.5 or better in Δ (asymptotically 3: W is C² with a |r|³ term at
//    r = 0; observed 2.7 and 2.9 between h/4, h/8 and h/16);
//  - the build's own check sees a table that misses the bound;
//  - a run reads the table: the same steps as with direct sums to 1e-4 of ρ g H in pressure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "isph/porous/skeleton_field.hpp"
#include "isph/porous/skeleton_table.hpp"
#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

using testing_support::read_text;

const std::string two_layer = std::string(ISPH_SOURCE_DIR) + "/cases/hydrostatic_two_layer/case.yaml";
const std::string drain_dam = std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam_drain/case.yaml";
const std::string periodic_column = std::string(ISPH_SOURCE_DIR) + "/tests/regression/cases/forchheimer_column.yaml";

struct Errors {
  double phi = 0.0, gradient = 0.0, weight = 0.0, grain = 0.0;
  int points = 0, clear_water = 0, porous = 0;
};

/// The table against the direct sums at `points`.
Errors compare(const StepContext<2> &context, const SkeletonField<2> &field, const SkeletonTable<2> &table,
               const std::vector<Vec2> &points) {
  Errors e;
  const PorousMedium &medium = context.medium;
  const double gamma = medium.skeleton_shepard, h = context.kernel.h();
  for (const Vec2 &x : points) {
    Vec2 g_direct, g_table;
    const SkeletonSum direct = field.sum(x, &g_direct);
    SkeletonSum tab;
    table.sample(x, tab, g_table);
    const double phi_d = porous_sample(medium, direct, context.nu, 9.81).phi;
    const double phi_t = porous_sample(medium, tab, context.nu, 9.81).phi;
    e.phi = std::max(e.phi, std::abs(phi_t - phi_d));
    e.gradient = std::max(e.gradient, (g_table - g_direct).norm() * h / gamma);
    ++e.points;
    if (direct.solid == 0.0) {
      // No skeleton point within the support: clear water, exactly.
      EXPECT_EQ(tab.solid, 0.0) << x.transpose();
      EXPECT_EQ(phi_t, 1.0) << x.transpose();
      ++e.clear_water;
      continue;
    }
    if (direct.solid < 1e-3 * gamma) continue;
    ++e.porous;
    for (std::size_t m = 0; m < medium.materials.size(); ++m)
      e.weight = std::max(e.weight, std::abs(tab.share[m] / tab.solid - direct.share[m] / direct.solid));
    e.grain = std::max(e.grain, std::abs((tab.grain / tab.solid) / (direct.grain / direct.solid) - 1.0));
  }
  return e;
}

/// The fluid particles, the skeleton points and `random` uniform points of the domain.
std::vector<Vec2> sample_points(const Case &c, const ParticleSet<2> &p, int random) {
  std::vector<Vec2> x;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid || p.kind[i] == ParticleKind::skeleton) x.push_back(p.position[i]);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> ux(c.domain.min.x(), c.domain.max.x()), uy(c.domain.min.y(), c.domain.max.y());
  for (int k = 0; k < random; ++k) x.emplace_back(ux(rng), uy(rng));
  return x;
}

void expect_within_bounds(const Errors &e, const std::string &label) {
  std::printf("%s: %d points (%d porous, %d clear water): |Δφ| %.2e, |Δ∇S| h/Γ %.2e, weights %.2e, grain %.2e\n",
              label.c_str(), e.points, e.porous, e.clear_water, e.phi, e.gradient, e.weight, e.grain);
  EXPECT_LE(e.phi, SkeletonTable<2>::phi_tolerance) << label;
  EXPECT_LE(e.gradient, 1e-3) << label;
  EXPECT_LE(e.weight, 1e-3) << label;
  EXPECT_LE(e.grain, 1e-3) << label;
  EXPECT_GT(e.porous, 1000) << label;
  EXPECT_GT(e.clear_water, 100) << label;
}

TEST(SkeletonTable, MatchesTheDirectSumsInAZonedDam) {
  const Case c = load_case_from_text(read_text(drain_dam), drain_dam, {"isph.particle_spacing=0.04"});
  const ParticleSet<2> p = make_initial_particles(c, make_particle_layout(c));
  const StepContext<2> context(c);
  const SkeletonField<2> field(context, p);
  const SkeletonTable<2> table(context, p);
  EXPECT_EQ(table.accuracy().spacing, context.kernel.h() / 16) << "no refinement needed";
  EXPECT_LE(table.accuracy().max_phi_error, SkeletonTable<2>::phi_tolerance);
  ASSERT_EQ(c.materials.size(), 2u);
  expect_within_bounds(compare(context, field, table, sample_points(c, p, 20000)), "drain dam, d0 = 0.04");
}

TEST(SkeletonTable, MatchesTheDirectSumsAcrossTwoLayers) {
  const Case c = load_case_from_text(read_text(two_layer), two_layer, {});
  const ParticleSet<2> p = make_initial_particles(c, make_particle_layout(c));
  const StepContext<2> context(c);
  const SkeletonField<2> field(context, p);
  const SkeletonTable<2> table(context, p);
  expect_within_bounds(compare(context, field, table, sample_points(c, p, 20000)), "two layers");
}

// Periodic in x and y: the table holds one period and wraps; points on either side of the seam and
// one period apart read the same sums.
TEST(SkeletonTable, WrapsPeriodicDirections) {
  const Case c = load_case_from_text(read_text(periodic_column), periodic_column, {});
  const ParticleSet<2> p = make_initial_particles(c, make_particle_layout(c));
  const StepContext<2> context(c);
  ASSERT_TRUE(context.grid.periodic(0) && context.grid.periodic(1));
  const SkeletonField<2> field(context, p);
  const SkeletonTable<2> table(context, p);
  std::vector<Vec2> points = sample_points(c, p, 5000);
  const Vec2 period = c.domain.max - c.domain.min;
  Errors e = compare(context, field, table, points);
  std::printf("periodic box: %d points: |Δφ| %.2e, |Δ∇S| h/Γ %.2e\n", e.points, e.phi, e.gradient);
  EXPECT_LE(e.phi, SkeletonTable<2>::phi_tolerance);
  EXPECT_LE(e.gradient, 1e-3);
  for (std::size_t k = 0; k < 200; ++k) {
    const Vec2 &x = points[points.size() - 1 - k];
    SkeletonSum a, b;
    Vec2 ga, gb;
    table.sample(x, a, ga);
    table.sample(x + Vec2(period.x(), -period.y()), b, gb);
    EXPECT_NEAR(a.solid, b.solid, 1e-12);
    EXPECT_NEAR((ga - gb).norm(), 0.0, 1e-9);
  }
}

// The observed order of the φ error in Δ = h/4, h/8, h/16 (no refinement); single-precision storage
// puts a floor at about 1e-7, below which finer tables stop converging.
TEST(SkeletonTable, ConvergesAtNearlyThirdOrder) {
  const Case c = load_case_from_text(read_text(drain_dam), drain_dam, {"isph.particle_spacing=0.04"});
  const ParticleSet<2> p = make_initial_particles(c, make_particle_layout(c));
  const StepContext<2> context(c);
  const SkeletonField<2> field(context, p);
  const std::vector<Vec2> points = sample_points(c, p, 5000);
  std::vector<double> error;
  for (const int nodes_per_h : {4, 8, 16}) {
    const SkeletonTable<2> table(context, p, nodes_per_h, 0);
    error.push_back(compare(context, field, table, points).phi);
    // The build's own check samples fewer points: it sees at most the error found here and at least
    // a fifth of it.
    EXPECT_LE(table.accuracy().max_phi_error, error.back() * (1 + 1e-9));
    EXPECT_GE(table.accuracy().max_phi_error, 0.2 * error.back());
  }
  const double order_coarse = std::log2(error[0] / error[1]), order_fine = std::log2(error[1] / error[2]);
  std::printf("|Δφ| at h/4, h/8, h/16: %.2e %.2e %.2e; observed orders %.2f %.2f\n", error[0], error[1], error[2],
              order_coarse, order_fine);
  EXPECT_GT(error[0], SkeletonTable<2>::phi_tolerance) << "h/4 misses the bound: the check can fail";
  EXPECT_GE(order_coarse, 2.5);
  EXPECT_GE(order_fine, 2.5);
  // ... and the build refines such a table by itself.
  const SkeletonTable<2> refined(context, p, 4, 2);
  EXPECT_LT(refined.accuracy().spacing, context.kernel.h() / 4);
  EXPECT_LE(refined.accuracy().max_phi_error, SkeletonTable<2>::phi_tolerance);
}

// A run through the table against the same run with direct sums: 100 steps of the two-layer column
// at rest, same pressures to 1e-4 of ρ g H and same positions to 1e-6 d0 (measured after 200 steps: 3e-10, 9e-9).
TEST(SkeletonTable, ARunReadsTheTableAsItWouldTheSums) {
  testing_support::SolverRun table(read_text(two_layer), {"isph.skeleton_sums=table"});
  testing_support::SolverRun direct(read_text(two_layer), {"isph.skeleton_sums=direct"});
  EXPECT_GT(table.solver->skeleton_table_accuracy().nodes, 0u);
  EXPECT_EQ(direct.solver->skeleton_table_accuracy().nodes, 0u);
  for (int k = 0; k < 100; ++k) {
    table.solver->advance();
    direct.solver->advance();
  }
  const ParticleSet<2> &a = table.particles(), &b = direct.particles();
  ASSERT_EQ(a.size(), b.size());
  double H = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.kind[i] == ParticleKind::fluid) H = std::max(H, a.position[i].y());
  const double rho_g_H = table.c.fluid.density * table.c.gravity.norm() * H;
  double dp = 0.0, dx = 0.0, dphi = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.kind[i] != ParticleKind::fluid) continue;
    ASSERT_EQ(a.id[i], b.id[i]);
    dp = std::max(dp, std::abs(a.pressure[i] - b.pressure[i]) / rho_g_H);
    dx = std::max(dx, (a.position[i] - b.position[i]).norm() / table.c.isph.particle_spacing);
    dphi = std::max(dphi, std::abs(a.volume_fraction[i] - b.volume_fraction[i]));
  }
  std::printf("after 100 steps: |Δp|/ρgH %.2e, |Δx|/d0 %.2e, |Δφ| %.2e\n", dp, dx, dphi);
  EXPECT_LE(dp, 1e-4);
  EXPECT_LE(dx, 1e-6);
  EXPECT_LE(dphi, 2e-5);
}

}  // namespace
}  // namespace isph
