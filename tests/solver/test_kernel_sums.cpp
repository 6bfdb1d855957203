// The kernel-sum pass forms the velocity divergence in the same traversal as the sums
// (operators/kernel_sums.hpp): it must equal velocity_divergence, which the post-projection
// diagnostic still uses, to the bit, and asking for it must leave the sums themselves unchanged.
#include <random>

#include <gtest/gtest.h>

#include "isph/boundaries/wall_extrapolation.hpp"
#include "isph/neighbours/neighbour_search.hpp"
#include "isph/operators/kernel_sums.hpp"
#include "isph/operators/velocity_divergence.hpp"
#include "solver_fixture.hpp"

namespace isph {
namespace {

TEST(KernelSums, TheFusedDivergenceIsVelocityDivergenceBitForBit) {
  const Case c = load_case_from_text(testing_support::tank_case(0.5, 0.3, 0.01), "test.yaml", {});
  ParticleSet<2> p = make_initial_particles(c, make_particle_layout(c));
  const StepContext<2> context(c);
  NeighbourSearch<2> search;
  search.update(context, p, false);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> speed(-0.5, 0.5);
  std::vector<Vec2> u(p.size(), Vec2::Zero());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) u[i] = Vec2(speed(rng), speed(rng));
  WallState<2> walls;
  extrapolate_to_walls(context, search.all(), p, u, u, true, walls);

  std::vector<double> reference;
  velocity_divergence(context, search.all(), p, walls, u, reference);
  KernelSums<2> plain, with_divergence, with_viscous;
  compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, plain);
  const StateVelocity<2> state_star{u, walls, false, false}, state_k{u, walls, true, true};
  compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, with_divergence, &state_star);
  compute_kernel_sums(context, search.all(), p, GradientCorrection<2>{}, with_viscous, &state_k);

  std::size_t fluid = 0, nonzero = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    ++fluid;
    nonzero += reference[i] != 0.0;
    ASSERT_EQ(with_divergence.divergence[i], reference[i]) << "particle " << i;
    ASSERT_EQ(with_viscous.divergence[i], reference[i]) << "particle " << i;
    ASSERT_EQ(with_divergence.shepard[i], plain.shepard[i]);
    ASSERT_EQ(with_viscous.shepard[i], plain.shepard[i]);
    ASSERT_EQ(with_viscous.lambda_min[i], plain.lambda_min[i]);
    ASSERT_EQ(with_viscous.normal[i], plain.normal[i]);
    ASSERT_EQ(with_viscous.neighbour_count[i], plain.neighbour_count[i]);
  }
  EXPECT_GT(fluid, 1000u);
  EXPECT_EQ(nonzero, fluid);  // a random field: no divergence vanishes by accident
  EXPECT_TRUE(plain.divergence.empty());
  EXPECT_TRUE(with_divergence.viscous.empty());
  EXPECT_EQ(with_viscous.viscous.size(), p.size());
}

}  // namespace
}  // namespace isph
