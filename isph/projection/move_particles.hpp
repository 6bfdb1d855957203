#pragma once
// Positions (formulation §11 step 9): r^{k+1} = r^k + Δt u^{k+1} for fluid and buffer particles,
// and the fluid's acceleration (u^{k+1} − u^k)/Δt, which the next step's surface pressure reads.
#include "isph/step/step_state.hpp"

namespace isph {

/// Returns max |u^{k+1}| over the fluid particles.
template <int dim>
double move_particles(const StepContext<dim> &context, const Prediction<dim> &prediction, double dt,
                      ParticleSet<dim> &particles);

}  // namespace isph
