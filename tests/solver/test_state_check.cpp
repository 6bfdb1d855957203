// The state check after every step (isph/diagnostics/state_check.hpp): a particle that leaves the
// domain stops the run with a diagnosis naming it. Buffer particles are checked like fluid ones;
// before issue 9 they were silently clamped into the edge cells of the neighbour grid.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

// An inflow buffer (formulation §14.2) moving at U_in = q/L = 1 m/s towards the end of a short
// domain: the open boundaries are not implemented yet, so its particles move on as a wall would and
// reach x = 0.1 m after about 0.1 s (no fluid: Δt = Δt_max = 2e-3 s, the Jacobi solver takes the
// empty PPE).
const std::string buffer_case =
    "name: buffer\n"
    "domain: {min: [-0.2, -0.2], max: [0.1, 0.4]}\n"
    "walls: {floor: {polyline: [[-0.2, 0], [0.1, 0]]}}\n"
    "boundaries: {inflow: {segment: [[0, 0.1], [0, 0]], unit_discharge: 0.1}}\n"
    "isph: {particle_spacing: 0.02, end_time: 1, ppe: {preconditioner: jacobi}}\n";

TEST(StateCheck, ABufferParticleLeavingTheDomainStopsTheRun) {
  testing_support::SolverRun run(buffer_case);
  ASSERT_GT(run.particles().count(ParticleKind::buffer), 0u);
  try {
    run.run_to(0.5);
    FAIL() << "the buffer left the domain unnoticed";
  } catch (const StepFailure &f) {
    EXPECT_THAT(f.what(), testing::StartsWith("buffer particle left the domain at (0.1"));
    EXPECT_NE(f.particle, StepFailure::no_particle);
    EXPECT_NEAR(f.time, 0.11, 0.02);  // the first column starts at x = −d_0/2
  }
}

}  // namespace
}  // namespace isph
