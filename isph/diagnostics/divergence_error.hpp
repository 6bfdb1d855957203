#pragma once
// What is left of the constraint ∇·u = −(1/φ) Dφ/Dt (formulation §2.4) after the projection, at
// interior fluid particles: max |∇·u^{k+1} + (1/φ) Dφ/Dt| Δt, the relative volume error per step.
#include "isph/step/step_state.hpp"

namespace isph {

/// `work` is a scratch array.
template <int dim>
double max_divergence_error(const StepView<dim> &view, std::vector<double> &work);

}  // namespace isph
