// The kernel-sum pass forms the velocity divergence and the predictor's viscous sum in the same
// traversal as the sums (operators/kernel_sums.hpp). The divergence must equal velocity_divergence
// (which the post-projection diagnostic still uses) and the viscous sum the predictor's own loop of
// before the fusion (kept here as the reference), to the bit; asking for either must leave the sums
// unchanged, and leaving out the geometry (state k) must change nothing else. On the two-layer
// column (φ = 0.41 under 0.8, walls all round) with random velocities, so that the φ weighting, the
// skeleton's exclusion and the walls' two velocities all matter.
#include <random>

#include <gtest/gtest.h>

#include "isph/boundaries/wall_extrapolation.hpp"
#include "isph/neighbours/neighbour_search.hpp"
#include "isph/neighbours/pair_loop.hpp"
#include "isph/operators/kernel_sums.hpp"
#include "isph/operators/velocity_divergence.hpp"
#include "solver_fixture.hpp"

namespace isph {
namespace {

const std::string two_layer_case = std::string(ISPH_SOURCE_DIR) + "/cases/hydrostatic_two_layer/case.yaml";

/// The predictor's viscous loop as it was before the fusion (4082345, projection/predictor.cpp).
Vec2 viscous_reference(const StepContext<2> &context, const NeighbourList<2> &neighbours, const ParticleSet<2> &p,
                       const WallState<2> &walls, const std::vector<Vec2> &u, bool weighted, std::size_t i) {
  const auto &V = p.volume;
  const auto &phi = p.volume_fraction;
  Vec2 laplacian = Vec2::Zero();
  for_each_pair(i, neighbours, context.grid, p.position, context.kernel.support(),
                [&](std::uint32_t j, const Vec2 &, double d) {
                  const bool fluid = p.kind[j] == ParticleKind::fluid;
                  if (!fluid && !is_boundary(p.kind[j])) return;
                  const double mean_phi = weighted && fluid ? 0.5 * (phi[i] + phi[j]) / phi[i] : 1.0;
                  laplacian += (V[j] * 2.0 * mean_phi * context.kernel.F_over_r(d)) *
                               ((fluid ? u[j] : walls.u_ghost[j]) - u[i]);
                });
  return laplacian;
}

TEST(KernelSums, TheFusedSumsAreTheSeparateLoopsBitForBit) {
  testing_support::SolverRun run(testing_support::read_text(two_layer_case));  // φ and V as a run has them
  ParticleSet<2> p = run.particles();
  const StepContext<2> context(run.c);
  NeighbourSearch<2> search;
  search.update(context, p, false);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> speed(-0.5, 0.5);
  std::vector<Vec2> u(p.size(), Vec2::Zero()), u_kinematic(p.size(), Vec2::Zero());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) u[i] = Vec2(speed(rng), speed(rng)), u_kinematic[i] = Vec2(speed(rng), 0.0);
  WallState<2> walls;  // u_source and u_ghost differ: the kinematic velocity is another field
  extrapolate_to_walls(context, search.all(), p, u, u_kinematic, true, walls);

  std::vector<double> divergence;
  velocity_divergence(context, search.all(), p, walls, u, divergence);
  KernelSums<2> plain;
  compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, plain);
  std::size_t fluid = 0, porous = 0;
  for (const bool weighted : {false, true}) {
    const StateVelocity<2> star{u, walls, true, false, weighted}, k{u, walls, true, true, weighted},
        viscous_only{u, walls, false, true, weighted};
    KernelSums<2> at_star, at_k, without_divergence;
    compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, at_star, &star);
    compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, at_k, &k);
    compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, without_divergence, &viscous_only);
    EXPECT_TRUE(at_star.viscous.empty());
    EXPECT_TRUE(without_divergence.divergence.empty());
    fluid = porous = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::fluid) continue;
      ++fluid;
      porous += p.volume_fraction[i] < 0.99;
      ASSERT_EQ(at_star.divergence[i], divergence[i]) << "particle " << i;
      ASSERT_EQ(at_k.divergence[i], divergence[i]) << "particle " << i;
      const Vec2 reference = viscous_reference(context, search.all(), p, walls, u, weighted, i);
      ASSERT_EQ(at_k.viscous[i], reference) << "particle " << i << (weighted ? ", φ-weighted" : "");
      ASSERT_EQ(without_divergence.viscous[i], reference) << "particle " << i;
      for (const KernelSums<2> *s : {&at_star, &at_k, &without_divergence}) {
        ASSERT_EQ(s->shepard[i], plain.shepard[i]);
        ASSERT_EQ(s->lambda_min[i], plain.lambda_min[i]);
        ASSERT_EQ(s->correction[i], plain.correction[i]);
        ASSERT_EQ(s->normal[i], plain.normal[i]);
        ASSERT_EQ(s->neighbour_count[i], plain.neighbour_count[i]);
      }
    }
  }
  EXPECT_TRUE(plain.divergence.empty() && plain.viscous.empty());

  // Without the geometry (state k) the same Γ, divergence and viscous sum; the geometry's arrays
  // are left as they were (here marked, so that a write to any of them shows).
  const StateVelocity<2> k{u, walls, true, true, false};
  KernelSums<2> with_geometry, without_geometry;
  compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, with_geometry, &k);
  without_geometry.correction.assign(p.size(), 3.0 * Tensor<2>::Identity());
  without_geometry.lambda_min.assign(p.size(), -7.0);
  without_geometry.normal.assign(p.size(), Vec2(5.0, 6.0));
  without_geometry.neighbour_count.assign(p.size(), -1);
  compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, without_geometry, &k, false);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(without_geometry.shepard[i], with_geometry.shepard[i]) << "particle " << i;
    ASSERT_EQ(without_geometry.divergence[i], with_geometry.divergence[i]) << "particle " << i;
    ASSERT_EQ(without_geometry.viscous[i], with_geometry.viscous[i]) << "particle " << i;
    ASSERT_EQ(without_geometry.correction[i], 3.0 * Tensor<2>::Identity());
    ASSERT_EQ(without_geometry.lambda_min[i], -7.0);
    ASSERT_EQ(without_geometry.normal[i], Vec2(5.0, 6.0));
    ASSERT_EQ(without_geometry.neighbour_count[i], -1);
  }
  EXPECT_GT(fluid, 500u);
  EXPECT_GT(porous, fluid / 4);  // the layer is part of the test
}

}  // namespace
}  // namespace isph
