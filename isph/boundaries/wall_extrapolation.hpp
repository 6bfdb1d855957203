#pragma once
// The wall treatment of formulation §13.2, option B (Adami et al. 2012, V-weighted, substituted
// implicitly into the PPE). For each wall, dummy or buffer particle b with fluid neighbours f:
// Shepard weights ω_bf = W_bf V_f / Σ W V, and the hydrostatic offset of its extrapolated pressure
//
//     p_b = Σ_f ω_bf p_f + β_b,      β_b = ρ_0 (g − a_b)·Σ_f ω_bf (x_b − x_f),
//
// so the Neumann condition ∂p/∂n = ρ_0 (g − a_w)·n enters once, through the extrapolation. The
// velocities b shows the fluid: in the HS source the extrapolated velocity with the normal part of
// the extrapolated *velocity* (not acceleration) replaced by the wall's — the kinematic part,
// (ρ/Δt)(u − u_w)·n, of the same condition, so fluid at rest sees no velocity jump while fluid moving
// into a wall is repelled; in the viscous term the no-slip ghost 2 u_b − ũ (free-slip: the mirrored
// normal part only; formulation §13.4). See docs/formulation-notes.md, "Wall boundary condition".
#include <cstdint>
#include <vector>

#include "isph/neighbours/neighbour_list.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

template <int dim>
struct WallState {
  // the extrapolation p_b = Σ weight · p[fluid] + hydrostatic, CSR over boundary particles
  // (empty rows for the others)
  std::vector<std::uint64_t> offsets;
  std::vector<std::uint32_t> fluid;
  std::vector<double> weight;
  std::vector<double> hydrostatic;      ///< β_b
  std::vector<Vec<dim>> u_source;       ///< velocity in the HS source
  std::vector<Vec<dim>> u_ghost;        ///< velocity in the viscous term (computed at state k only)

  bool has_fluid(std::size_t b) const { return offsets[b] != offsets[b + 1]; }
};

/// Extrapolates from the fluid at the current positions: `u_source` is the fluid velocity the HS
/// source sees (u^k at state k, u* at the predicted state), `u_kinematic` the velocity the
/// particles move with (u^k). The ghost velocities are recomputed only `with_ghosts`.
template <int dim>
void extrapolate_to_walls(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                          const ParticleSet<dim> &particles, const std::vector<Vec<dim>> &u_source,
                          const std::vector<Vec<dim>> &u_kinematic, bool with_ghosts, WallState<dim> &walls);

/// Boundary pressures from the solved fluid pressures (0 where no fluid is near).
template <int dim>
void set_wall_pressures(const WallState<dim> &walls, ParticleSet<dim> &particles);

}  // namespace isph
