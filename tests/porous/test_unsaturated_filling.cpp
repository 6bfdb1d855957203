// Unsaturated filling (benchmarks.md §5.2): a slab of water resting on a dry porous layer
// (n = 0.41, t_p = 0.2 m, tank L = 1 m) drains into it and settles at the level where the pore
// space holds it, H = A_w/(n L) for A_w ≤ n L t_p. The conserved quantity is Σ φ_i V_i = N V_0
// (formulation §5.4), exact at every step. With `volume_variation: false` the particles keep V_0
// and pack the pores as if they were clear water: the level falls to A_w/L — the switch changes
// the volumes and the level as predicted.
//
// Resolution: d_0 = 0.01 m. The 0.06 m slab is then 6 rows; at d_0 = 0.02 m it is 3 rows, thinner
// than the support 2h = 3.75 d_0 (h/d_0 = 1.874 in clear water over a 0.41 medium), every particle
// of it has a truncated stencil and the run blows up at first contact (docs/validation.md §4).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

constexpr double d0 = 0.01, n = 0.41, L = 1.0, t_p = 0.2;

const std::string filling_case =
    "name: unsaturated_filling\n"
    "fluid: {density: 1000.0, kinematic_viscosity: 1.0e-6}\n"
    "gravity: [0.0, -9.81]\n"
    "domain: {min: [-0.2, -0.2], max: [1.2, 1.0]}\n"
    "materials: {gravel: {porosity: 0.41, d50: 0.035}}\n"
    "regions:\n"
    "  water: {kind: fluid, polygon: [[0.0, 0.2], [1.0, 0.2], [1.0, 0.26], [0.0, 0.26]]}\n"
    "  layer: {kind: porous, material: gravel, polygon: [[0.0, 0.0], [1.0, 0.0], [1.0, 0.2], [0.0, 0.2]]}\n"
    "walls: {tank: {polyline: [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]}}\n"
    "isph: {particle_spacing: 0.01, end_time: 2.0, schemes: {density_relaxation: 0.01}}\n";

/// Σ φ_i V_i and the particle count of the fluid.
std::pair<double, std::size_t> fluid_volume(const ParticleSet<2> &p) {
  double v = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) {
      v += p.volume_fraction[i] * p.volume[i];
      ++count;
    }
  return {v, count};
}

/// The free-surface level: the mean of the gauge elevations at x = 0.1, 0.2, …, 0.9 m.
double mean_level(const IsphSolver<2> &solver) {
  double sum = 0.0;
  for (int k = 1; k <= 9; ++k) sum += solver.surface_elevation_at(0.1 * k);
  return sum / 9;
}

/// Runs the filling to t = 2 s; returns (level − H)/d_0 and checks Σ φV = N V_0 at every step.
double filling_level_error(const std::vector<std::string> &overrides) {
  testing_support::SolverRun run(filling_case, overrides);
  const std::size_t N = fluid_volume(run.particles()).second;
  const double V0 = run.c.reference_volume(), A_w = N * V0, H = A_w / (n * L);
  EXPECT_LT(A_w, n * L * t_p);  // the water fits into the pores: H = A_w/(nL) (benchmarks.md §5.2)
  double worst = 0.0;
  while (run.solver->time() < 2.0 - 1e-12) {
    run.solver->advance();
    // Σ φ V = N V_0 to round-off at every step (the sum of N terms of size V_0: 1e-13 relative).
    worst = std::max(worst, std::abs(fluid_volume(run.particles()).first / A_w - 1.0));
  }
  const double level = mean_level(*run.solver);
  std::printf("  N = %zu, A_w = %.4f m^2: level %.4f m, exact %.4f m (%+.2f d0); max |Σ φV/(N V0) − 1| = %.1e\n", N, A_w,
              level, H, (level - H) / d0, worst);
  EXPECT_LT(worst, 1e-13);
  return (level - H) / d0;
}

TEST(UnsaturatedFilling, SettlesAtThePoreLevelAndConservesTheFluidVolume) {
  // benchmarks.md §5.2: within d_0/2, with the density relaxation γ = 0.01 the case sets.
  EXPECT_NEAR(filling_level_error({}), 0.0, 0.5);
}

TEST(UnsaturatedFilling, WithoutDensityRelaxationTheLayerStaysCompressed) {
  // Without it ECS, being dynamic, leaves the volume error of the entry in place once the water
  // stops: Γ/Γ_lat ≈ 1.07 in the layer and the level about 0.6 d_0 low — within the one
  // spacing, outside benchmarks.md's d_0/2, and below the relaxed level (the switch does something).
  const double error = filling_level_error({"isph.schemes.density_relaxation=0"});
  EXPECT_LT(error, -0.2);
  EXPECT_GT(error, -1.0);
}

// The PPE's relative tolerance (formulation §8.5: 1e-8 [derived]; docs/validation.md, "The PPE
// tolerance"). Of the physics tests this filling is the first to fail as the tolerance is loosened:
// from 7e-6 on a particle is thrown out of the top of the domain, while up to 5e-6 the level stays
// +0.20 to +0.33 d_0 from the pore level, as at 1e-10. The default must keep a hundredfold margin.
TEST(UnsaturatedFilling, SettlesAtAHundredTimesTheDefaultPpeTolerance) {
  const double tolerance = 100.0 * load_case_from_text(filling_case, "test.yaml").isph.ppe.tolerance;
  char override_text[64];
  std::snprintf(override_text, sizeof override_text, "isph.ppe.tolerance=%.3g", tolerance);
  EXPECT_NEAR(filling_level_error({override_text}), 0.0, 0.5);
}

TEST(UnsaturatedFilling, ConstantVolumeSwitchFillsThePoresAsClearWater) {
  testing_support::SolverRun run(filling_case, {"isph.volume_variation=false"});  // γ = 0.01 as above
  const std::size_t N = fluid_volume(run.particles()).second;
  const double V0 = run.c.reference_volume(), A_w = N * V0;
  run.run_to(2.0);
  for (std::size_t i = 0; i < run.particles().size(); ++i) {
    if (run.particles().kind[i] == ParticleKind::fluid) {
      EXPECT_EQ(run.particles().volume[i], V0);
    }
  }
  // Particles of volume V_0 inside the layer: N V_0 of mixture space, so the level is A_w/L,
  // a factor n below the pore level A_w/(nL) of the mixture formulation.
  const double level = mean_level(*run.solver);
  std::printf("  constant volume: level %.4f m, predicted A_w/L = %.4f m (pore level %.4f m)\n", level, A_w / L, A_w / (n * L));
  EXPECT_NEAR(level, A_w / L, 0.5 * d0);
}

}  // namespace
}  // namespace isph
