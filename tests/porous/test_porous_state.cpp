// The porous state of formulation §4–§5: the fluid fraction by summation over the skeleton
// (lattice-normalised, Eq. 7), particle volumes V_0/φ (Eq. 8), and saturated hydrostatics over a
// porous layer (benchmarks.md §5.1): heads within 1 % of H − y above, at and inside the layer and
// no pressure jump at the interface.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "isph/porous/skeleton_field.hpp"
#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

using testing_support::read_text;

const std::string layer_case = std::string(ISPH_SOURCE_DIR) + "/cases/hydrostatic_porous_layer/case.yaml";

TEST(FluidFraction, IsThePorosityInsideAndOneOutside) {
  testing_support::SolverRun run(read_text(layer_case));
  run.solver->advance();
  const ParticleSet<2> &p = run.particles();
  const double h = run.solver->smoothing_length();
  int inside = 0, outside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    const double y = p.position[i].y(), phi = p.volume_fraction[i];
    if (y < 0.2 - 2 * h) {
      // Off the skeleton lattice the normalised sum is n_w to the lattice ripple: 1e-4 at
      // h/d_s = 3.75 (d_s = d_0/2), and the skeleton continues under the floor and walls.
      EXPECT_NEAR(phi, 0.41, 1e-4) << "y = " << y;
      EXPECT_NEAR(p.volume[i], run.c.reference_volume() / phi, 1e-15);
      ++inside;
    } else if (y > 0.2 + 2 * h) {
      EXPECT_EQ(phi, 1.0) << "y = " << y;
      EXPECT_NEAR(p.volume[i], run.c.reference_volume(), 1e-18);
      ++outside;
    } else {
      EXPECT_GT(phi, 0.41 - 1e-4);
      EXPECT_LE(phi, 1.0);
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
}

// The material of a fluid particle is the one whose skeleton dominates its kernel support (the one
// whose closure sets its drag), updated as it moves: the still water above the layer has φ < 1 within
// 2h of the face and reports the gravel there, clear water beyond it reports none (−1). Before
// issue 9 every fluid particle kept the material it started in.
TEST(FluidFraction, TheMaterialOfAFluidParticleIsTheOneItsKernelSees) {
  testing_support::SolverRun run(read_text(layer_case));
  run.solver->advance();
  const ParticleSet<2> &p = run.particles();
  int band = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    EXPECT_EQ(p.material[i], p.volume_fraction[i] < 1.0 ? 0 : -1) << "y = " << p.position[i].y();
    band += p.position[i].y() > 0.2 && p.volume_fraction[i] < 1.0;
  }
  EXPECT_GT(band, 20);  // particles that started in clear water and see the gravel
}

TEST(FluidFraction, ConstantVolumeSwitchKeepsV0) {
  testing_support::SolverRun run(read_text(layer_case), {"isph.volume_variation=false"});
  run.solver->advance();
  const ParticleSet<2> &p = run.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    EXPECT_DOUBLE_EQ(p.volume[i], run.c.reference_volume());
  }
}

/// The hydrostatic checks of issue 4 at t = 2 s for still water of depth H: heads within 1 % of
/// H − y at the probe heights; no pressure jump across the face at y = face, measured as the head
/// gradient between probes at ±2h (a jump Δp would show as Δp/(4hρg); 2 % ≈ a 3 mm jump); no
/// spurious currents, max |u| < 1e-3 √(gH), at t = 2 s and again at t_end: before the
/// drag-consistent projection a side-wall mode at a layer's top row grew past the bound by 6 s
/// (docs/validation.md §4).
void check_still_water(testing_support::SolverRun &run, double H, const std::vector<double> &probes, double face,
                       double t_end) {
  run.run_to(2.0);
  const double h = run.solver->smoothing_length();
  for (double y : probes) {
    const double head = run.solver->pressure_head_at(Vec2(0.5, y));
    std::printf("  y = %.2f m: head %.5f m, H - y = %.2f m (%.2f %%)\n", y, head, H - y, 100 * (head / (H - y) - 1));
    EXPECT_NEAR(head, H - y, 0.01 * (H - y)) << "y = " << y;
  }
  const double below = run.solver->pressure_head_at(Vec2(0.5, face - 2 * h));
  const double above = run.solver->pressure_head_at(Vec2(0.5, face + 2 * h));
  const double slope = (below - above) / (4 * h);
  std::printf("  head gradient across the band of y = %.2f m: %.4f (exact 1)\n", face, slope);
  EXPECT_NEAR(slope, 1.0, 0.02);
  double max_speed = 0.0;
  for (std::size_t i = 0; i < run.particles().size(); ++i)
    if (run.particles().kind[i] == ParticleKind::fluid) max_speed = std::max(max_speed, run.particles().velocity[i].norm());
  std::printf("  max |u| at t = 2 s: %.2e m/s (1e-3 sqrt(gH) = %.2e m/s)\n", max_speed, 1e-3 * std::sqrt(9.81 * H));
  EXPECT_LT(max_speed, 1e-3 * std::sqrt(9.81 * H));
  run.run_to(t_end);
  max_speed = 0.0;
  for (std::size_t i = 0; i < run.particles().size(); ++i)
    if (run.particles().kind[i] == ParticleKind::fluid) max_speed = std::max(max_speed, run.particles().velocity[i].norm());
  std::printf("  max |u| at t = %.0f s: %.2e m/s\n", t_end, max_speed);
  EXPECT_LT(max_speed, 1e-3 * std::sqrt(9.81 * H));
}

TEST(PorousLayerHydrostatics, HeadsWithinOnePercentAndContinuousAcrossTheInterface) {
  testing_support::SolverRun run(read_text(layer_case));
  check_still_water(run, 0.5, {0.45, 0.30, 0.20, 0.10, 0.02}, 0.2, 10.0);
}

// Two layers, n = 0.41 over n = 0.8 (cases/hydrostatic_two_layer, H = 0.6 m): the same checks at
// the porous–porous face y = 0.2 m, where φ goes from 0.41 to 0.8 across the 2h band.
TEST(PorousTwoLayerHydrostatics, HeadsVolumesAndNoJumpAtThePorousPorousFace) {
  testing_support::SolverRun run(read_text(std::string(ISPH_SOURCE_DIR) + "/cases/hydrostatic_two_layer/case.yaml"));
  run.solver->advance();
  const double h = run.solver->smoothing_length(), V0 = run.c.reference_volume();
  // Particle volumes V_0/φ with φ = n of each layer away from its faces.
  int gravel = 0, coarse = 0;
  for (std::size_t i = 0; i < run.particles().size(); ++i) {
    if (run.particles().kind[i] != ParticleKind::fluid) continue;
    const double y = run.particles().position[i].y(), phi = run.particles().volume_fraction[i];
    if (y > 0.2 + 2 * h && y < 0.4 - 2 * h) {
      EXPECT_NEAR(phi, 0.41, 1e-4) << "y = " << y;
      ++gravel;
    }
    if (y < 0.2 - 2 * h) {
      EXPECT_NEAR(phi, 0.8, 1e-4) << "y = " << y;
      ++coarse;
    }
    EXPECT_NEAR(run.particles().volume[i], V0 / phi, 1e-15);
  }
  EXPECT_GT(gravel, 20);
  EXPECT_GT(coarse, 20);
  check_still_water(run, 0.6, {0.50, 0.40, 0.30, 0.20, 0.10, 0.02}, 0.2, 6.0);
}

}  // namespace
}  // namespace isph

namespace isph {
namespace {

// The porous state as a field of position (isph/porous/skeleton_field.hpp, what the FE runs with
// for reference.porosity: particle_kernel) is the particles' own: at every fluid particle of a
// two-material layer as the solver evaluated it at the start, the same φ (summation order aside:
// 1e-14) and material, and deep in each layer the closure of that layer's porosity (to the lattice
// ripple of φ, 1e-4 relative: 1e-3 on a and b).
TEST(SkeletonField, IsThePorousStateOfTheParticlesAtTheirPositions) {
  // With direct sums the particles' state is the field's own sum (the table: test_skeleton_table.cpp).
  testing_support::SolverRun run(read_text(std::string(ISPH_SOURCE_DIR) + "/cases/hydrostatic_two_layer/case.yaml"),
                                 {"isph.skeleton_sums=direct"});
  const ParticleSet<2> &p = run.particles();
  const StepContext<2> context(run.c);
  const SkeletonField<2> field(context, p);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    const PorousSample s = field.at(p.position[i]);
    EXPECT_NEAR(s.phi, p.volume_fraction[i], 1e-14);
    EXPECT_EQ(s.material, p.material[i]);
    ++checked;
  }
  EXPECT_GT(checked, 200);
  const double g = run.c.gravity.norm(), nu = run.c.fluid.kinematic_viscosity;
  for (std::size_t m = 0; m < run.c.materials.size(); ++m) {
    const Material &mat = run.c.materials[m];
    // A point deep inside the region of this material: the centroid of its porous region.
    for (const Region &r : run.c.regions) {
      if (r.kind != RegionKind::porous || r.material != static_cast<int>(m)) continue;
      Vec2 centre = Vec2::Zero();
      for (const Vec2 &v : r.polygon.vertices()) centre += v / static_cast<double>(r.polygon.vertices().size());
      const PorousSample s = field.at(centre);
      const Resistance expected = evaluate_resistance(*mat.closure, mat.parameters, mat.porosity, mat.d50, nu, g);
      EXPECT_NEAR(s.phi, mat.porosity, 1e-4);
      EXPECT_NEAR(s.resistance.head.a / expected.head.a, 1.0, 1e-3) << mat.name;
      EXPECT_NEAR(s.resistance.head.b / expected.head.b, 1.0, 1e-3) << mat.name;
    }
  }
}

}  // namespace
}  // namespace isph
