#pragma once
// Time-step control (formulation §15):
//
//     Δt = min( C_r d_0 / max_i |u_i| ,  Δt_max ,  0.125 h²/ν ,  0.25 √(h/|g|) ),
//
// the maximum over fluid particles (pore velocities; the buffer moves at U_in, below it).
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

template <int dim>
double stable_time_step(const StepContext<dim> &context, const ParticleSet<dim> &particles);

/// Throws StepFailure (the run stops, exit 3, its last checkpoint kept) if Δt is below
/// IsphSettings::time_step_floor(): a flow so fast that simulated time would all but stop.
template <int dim>
void require_time_step_above_floor(const StepContext<dim> &context, const ParticleSet<dim> &particles, double dt,
                                   long step, double time);

}  // namespace isph
