#pragma once
// The velocity divergence of the fluid particles in the HS form (Khayyer & Gotoh 2009,
// formulation §9.1), the time derivative of the summation density written with pair velocities:
//
//     ∇·u_i ≈ −(1/ρ_0) ⟨Dρ/Dt⟩_i = Σ_j V_j F_ij e_ij · (u_j − u_i),
//
// boundary particles contributing with the velocity they show the HS source (WallState::u_source).
// The post-projection error uses it; the PPE source (with HS on) and the ECS input (∇·u)^k get the
// same sum from the kernel-sum pass (operators/kernel_sums.hpp), which forms it with the sums.
#include <vector>

#include "isph/boundaries/wall_extrapolation.hpp"

namespace isph {

/// One pair's contribution to Σ_j V_j F_ij e_ij · (u_j − u_i) = Σ_j V_j (F/r)_ij r · (u_j − u_i), r = x_j − x_i
/// (F/r is finite at r = 0, where the term vanishes with r).
template <int dim>
inline double divergence_term(double Vj, double F_over_r, const Vec<dim> &r, const Vec<dim> &uij) {
  return Vj * F_over_r * r.dot(uij);
}

/// Writes ∇·u at every fluid particle (0 elsewhere).
template <int dim>
void velocity_divergence(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                         const ParticleSet<dim> &particles, const WallState<dim> &walls,
                         const std::vector<Vec<dim>> &u, std::vector<double> &divergence);

}  // namespace isph
