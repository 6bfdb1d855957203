// The state check after every step (isph/diagnostics/state_check.hpp): a particle that leaves the
// domain stops the run with a diagnosis naming it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

// An inflow buffer (formulation §14.2) at U_in = q/(5 d_0) = 0.4 m/s into a short domain with no
// outflow: the water that enters runs along the floor and leaves the domain at x = 0.1 m, and the
// state check stops the run naming the particle (buffer particles never leave: they turn into fluid
// at the inlet; before issue 9 they were clamped into the edge cells of the neighbour grid, and until
// issue 10 the buffer moved on as a wall and left the domain itself).
const std::string inflow_case =
    "name: inflow\n"
    "domain: {min: [-0.2, -0.2], max: [0.1, 0.4]}\n"
    "walls: {floor: {polyline: [[-0.2, 0], [0.1, 0]]}}\n"
    "boundaries: {inflow: {segment: [[0, 0.1], [0, 0]], unit_discharge: 0.04}}\n"
    "isph: {particle_spacing: 0.02, end_time: 1}\n";

TEST(StateCheck, FluidLeavingADomainWithoutOutflowStopsTheRun) {
  testing_support::SolverRun run(inflow_case);
  ASSERT_GT(run.particles().count(ParticleKind::buffer), 0u);
  try {
    run.run_to(1.0);
    FAIL() << "the fluid left the domain unnoticed";
  } catch (const StepFailure &f) {
    EXPECT_THAT(f.what(), testing::StartsWith("left the domain at ("));
    EXPECT_NE(f.particle, StepFailure::no_particle);
    // after the first column crossed the inlet ((d_0/2)/U_in = 0.025 s); the water slumps under
    // gravity as it enters, so it reaches x = 0.1 m sooner than at U_in alone (0.275 s): measured 0.15 s
    EXPECT_GT(f.time, 0.025);
    EXPECT_LT(f.time, 0.275);
  }
}

}  // namespace
}  // namespace isph
