// Floating pressure levels. A group of interior particles that never sees a known pressure — the
// whole fluid of a closed or periodic box, or a pocket the surface detection missed — has a
// pure-Neumann block: singular. Each such group gets its pressure level fixed at its first particle
// (p = 0 there, identity row), and loses the source terms only a free surface lets it satisfy
// (PpeSource::open_only: a closed body cannot change its volume).
#include "isph/ppe/pattern_reach.hpp"
#include "isph/ppe/pressure_equation.hpp"

namespace isph {

template <int dim>
void PressureEquation<dim>::pin_floating_components(const StepView<dim> &v) {
  const int rows = matrix_.rows;
  // The pattern is structurally symmetric (a wall links i to f and f back to i), so following
  // columns from the anchored rows finds everything they determine.
  reached_.assign(anchored_.begin(), anchored_.end());
  close_reached(matrix_, reached_, reach_stack_);
  // Remove the open-only part of the source as it was added: −V_i (ρ_0/Δt) (1 + Δt c_i) S_i.
  const double rho0 = context_.rho0, dt = v.state.dt;
  for (int r = 0; r < rows; ++r)
    if (!reached_[r]) {
      const std::uint32_t i = particle_of_row_[r];
      rhs_[r] += v.particles.volume[i] * (rho0 / dt) * v.state.source.open_only[i] * v.state.prediction.drag_factor[i];
    }
  for (int r = 0; r < rows; ++r) {
    if (reached_[r]) continue;
    for (int k = matrix_.row_offsets[r]; k < matrix_.row_offsets[r + 1]; ++k)
      matrix_.values[k] = matrix_.columns[k] == r ? identity_scale_ : 0.0;
    rhs_[r] = 0.0;
    solution_[r] = 0.0;
    reached_[r] = 1;
    reach_stack_.assign(1, r);
    follow_from(matrix_, reached_, reach_stack_);
  }
}

template void PressureEquation<2>::pin_floating_components(const StepView<2> &);

}  // namespace isph
