#pragma once
// The kernel sums of a position state (formulation §9.4, §12): for every fluid particle the
// Shepard sum Γ_i = Σ_j V_j W_ij (self included, skeleton excluded), the GC matrix
// B_i = Σ_j V_j F_ij r_ij e_ij ⊗ e_ij (≈ I inside the fluid) with its smallest eigenvalue, the
// gradient correction L_i the GC scheme makes of it, the outward surface normal −Σ V F e/|·| (walls
// as mirrors, boundaries/wall_mirror.hpp) and the number of neighbours within the support.
// λ_min(B_i) is also the free-surface indicator (formulation §12.3). The geometry (B_i, L_i, the
// normal, the count) is read at state * only, so state k's pass leaves it out.
// The same pass forms the velocity divergence of the state's velocity (operators/
// velocity_divergence.hpp: the HS source at state *, the ECS input at state k) and, at state k, the
// predictor's viscous sum (operators/viscous_term.hpp), which read the same pairs and the same F_ij:
// one traversal of the lists instead of three, the same sums bit for bit.
#include <vector>

#include "isph/boundaries/wall_extrapolation.hpp"
#include "isph/kernel/lattice_table.hpp"
#include "isph/neighbours/neighbour_list.hpp"
#include "isph/operators/gradient_correction.hpp"
#include "isph/operators/tensor.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

/// λ_min(B_i) from which particle i's kernel support counts as complete: a full lattice stencil has
/// λ_min(B) = B_xx = 0.96–1.0 (formulation §6.4), one cut by the free surface falls towards 0.5.
/// Only complete supports measure compression (density relaxation, the volume by density).
constexpr double full_support_eigenvalue = 0.9;

template <int dim>
struct KernelSums {
  std::vector<double> shepard;             ///< Γ_i
  std::vector<Tensor<dim>> correction;     ///< L_i (I where GC does not apply)
  std::vector<double> lambda_min;          ///< λ_min(B_i)
  std::vector<int> neighbour_count;        ///< non-skeleton neighbours within the support
  std::vector<Vec<dim>> normal;            ///< outward unit normal (0 where undefined)
  std::vector<double> divergence;          ///< ∇·u of the given velocity (empty unless asked)
  std::vector<Vec<dim>> viscous;           ///< the predictor's viscous sum of it (empty unless asked)
};

/// The velocity the pass also differentiates: the fluid's, the walls' as the HS source and the
/// viscous term see them (WallState::u_source, u_ghost), and what it forms of it.
template <int dim>
struct StateVelocity {
  const std::vector<Vec<dim>> &u;
  const WallState<dim> &walls;
  bool with_divergence = false;  ///< ∇·u (when an active scheme reads it at this state)
  bool with_viscous = false;     ///< the predictor's viscous sum (state k: the walls have ghosts)
  bool phi_weighted = false;     ///< its φ-weighted form (isph.phi_weighted_viscosity)
};

/// With a velocity, also its divergence (equal to velocity_divergence's to the bit) and, if asked,
/// its viscous sum (equal to the predictor's own loop's). Without the geometry (state k, where only
/// Γ, the divergence and the viscous sum are read) B_i is not formed and correction, lambda_min,
/// normal and neighbour_count are left as they were.
template <int dim>
void compute_kernel_sums(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                         const ParticleSet<dim> &particles, const GradientCorrection<dim> &correction,
                         KernelSums<dim> &sums, const StateVelocity<dim> *velocity = nullptr,
                         bool with_geometry = true);

/// The relative density deviation ε_i = Γ_i/Γ_lat(φ_i) − 1 of every fluid particle (0 elsewhere;
/// formulation §8.4).
template <int dim>
void density_deviation(const KernelSums<dim> &sums, const ParticleSet<dim> &particles, const LatticeTable &lattice,
                       std::vector<double> &deviation);

}  // namespace isph
