#pragma once
// The state check after every step: a fluid particle with a non-finite velocity or pressure, or a
// fluid or buffer particle outside the domain, stops the run with a diagnosis naming the particle
// (StepFailure, exit code 3) instead of continuing with a state that means nothing — the cell grid
// would silently clamp an escaped particle into an edge cell.
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

template <int dim>
void check_particles(const StepContext<dim> &context, const ParticleSet<dim> &particles, long step, double time);

}  // namespace isph
