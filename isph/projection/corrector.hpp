#pragma once
// Corrector (formulation §10.3, §11 step 8): the Taylor-consistent pressure gradient with the
// gradient correction L_i of the kernel sums, and the drag factor of the drag-consistent
// projection (porous/drag.hpp):
//
//     u^{k+1}_i = u*_i − (Δt/ρ_0) L_i Σ_j V_j (p_j − p_i) F_ij e_ij / (1 + Δt c_i).
#include "isph/step/step_state.hpp"

namespace isph {

template <int dim>
void correct_velocities(const StepView<dim> &view, std::vector<Vec<dim>> &velocity);

}  // namespace isph
