#pragma once
// The porous drag in the time step — its one home. Formulation §3.2 gives the Darcy–Forchheimer
// drag a_drag = −(c1 + c2 |u|) u; formulation §3.5 integrates it point-implicitly. In a
// drag-consistent projection [derived] the step is
//
//     u^{k+1} = (u^k + Δt (a_other − ∇p/ρ_0)) / (1 + Δt c),     c = c1 + c2 |u^k| frozen over the step,
//
// split as u* = (u^k + Δt a_other)/(1 + Δt c) (predictor) and u^{k+1} = u* − (Δt/ρ_0) L∇p/(1 + Δt c)
// (corrector), and the PPE source carries the same factor, ∇·((1/(1 + Δt c)) ∇p) ≈ ∇²p/(1 + Δt c_i)
// with c locally uniform. Applying the factor to u* alone made the discrete gradient of a medium at
// rest ρ_0 g/(1 + Δt c) — not what walls and surfaces impose — and a side-wall mode in a still layer
// grew past 1e-3 √(gH) within 6 s; with it max |u| stays at 6e-6 m/s to 10 s (docs/validation.md §4).
#include "coupling/geometry/vec.hpp"

namespace isph {

/// The drag of one particle over one step.
struct PointImplicitDrag {
  double rate;  ///< c = c1 + c2 |u^k| [1/s]

  template <int dim>
  static PointImplicitDrag at(double c1, double c2, const Vec<dim> &u) {
    return {c1 + c2 * u.norm()};
  }
  /// 1 + Δt c: divides the predicted velocity and the pressure acceleration, multiplies the PPE source.
  double factor(double dt) const { return 1.0 + dt * rate; }
  /// a_drag = −c u^k [m/s²] (ParticleSet::resistance).
  template <int dim>
  Vec<dim> acceleration(const Vec<dim> &u) const {
    return -rate * u;
  }
};

/// The pressure gradient the momentum equation (formulation §2.3) implies for a particle with
/// drag acceleration a_drag and acceleration a: ∇p = ρ_0 (g + a_drag − a). With a = 0 it is the
/// steady gradient — hydrostatic pressure, or the pressure of uniform seepage.
template <int dim>
Vec<dim> momentum_pressure_gradient(double rho0, const Vec<dim> &g, const Vec<dim> &a_drag,
                                    const Vec<dim> &a = Vec<dim>::Zero()) {
  return rho0 * (g + a_drag - a);
}

}  // namespace isph
