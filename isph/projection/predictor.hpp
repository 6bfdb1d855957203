#pragma once
// Predictor (formulation §11 step 4): u* = (u^k + Δt (visc + g)) / (1 + Δt c), r* = r^k + Δt u*,
// with the point-implicit drag of porous/drag.hpp. The viscous term is formulation §10.2's
// (ν/φ_i) Σ_j V_j (φ_i + φ_j)(F/r) u_ij, or with `viscous_form: plain` ν Σ_j V_j (2F/r) u_ij (Morris),
// calibrated on the clear-water lattice like C_HL: at h/d = 1.2 the raw form gives 1.928 for
// ∇²x² = 2 (formulation §6.4), a 3.6 % low viscosity that the Poiseuille start-up shows [derived].
// Walls show their ghost velocity (boundaries/wall_extrapolation.hpp). The viscous sum itself is
// formed by the kernel-sum pass of state k (operators/viscous_term.hpp).
#include <vector>

#include "isph/porous/porous_state.hpp"

namespace isph {

template <int dim>
struct Prediction {
  std::vector<Vec<dim>> x_old;       ///< r^k
  std::vector<Vec<dim>> u_old;       ///< u^k
  std::vector<Vec<dim>> u_star;      ///< u*
  std::vector<double> drag_factor;   ///< 1 + Δt c of each particle (1 where there is no drag)
  std::vector<Vec<dim>> drag_acceleration;  ///< a_drag = −c u^k (0 where there is no drag) [m/s²]
};

/// Writes `prediction` (and its drag acceleration to ParticleSet::resistance, for output) and moves
/// fluid and buffer particles to r*; `viscous` is the viscous sum of u^k (KernelSums::viscous).
template <int dim>
void predict(const StepContext<dim> &context, const std::vector<Vec<dim>> &viscous, const PorousRates &rates,
             double dt, ParticleSet<dim> &particles, Prediction<dim> &prediction);

}  // namespace isph
