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

}  // namespace isph
