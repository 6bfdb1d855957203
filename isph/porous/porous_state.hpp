#pragma once
// The porous state of every fluid particle at the current positions (formulation §4, §5, §3.2,
// §3.6, §10.1), by summation over the fixed skeleton points j (solid fraction φ_p,j, volume V_s,j):
//
//   φ_i     = 1 − (1/Γ_s) Σ_j φ_p,j V_s,j W_ij                     (Eq. 7, lattice-normalised)
//   Dφ/Dt_i = (1/Γ_s) Σ_j φ_p,j V_s,j W'(r_ij) (r_ij·u_i)/r_ij      (Eq. 17; the skeleton is at rest)
//   V_i = V_0/φ_i,  m_i = ρ_0 V_i = m_0/φ_i                        (Eq. 8; V_0 without volume variation)
//
// and the drag coefficients c1, c2 of formulation §3.2 at the local φ_i, with the grain size and
// the closure of each material weighted by its skeleton share in the kernel (formulation §3.6).
#include <algorithm>
#include <array>
#include <vector>

#include "isph/neighbours/neighbour_list.hpp"
#include "isph/porous/porous_medium.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

/// The skeleton sums at one point: Σ φ_p,j V_s,j W_ij in all, weighted by the grain size, and per
/// material (its share of the closure blend, formulation §3.6).
struct SkeletonSum {
  double solid = 0.0, grain = 0.0;
  std::array<double, Case::max_materials> share{};

  /// Adds skeleton point j of `material` with kernel value `W`.
  void add(const PorousMedium &medium, int material, double volume, double W) {
    const PorousMedium::MaterialData &m = medium.materials[material];
    const double w = m.solid_fraction * volume * W;
    solid += w;
    grain += w * m.d50;
    share[material] += w;
  }
};

/// The porous state the skeleton sums give at a point.
struct PorousSample {
  double phi = 1.0;   ///< fluid fraction (formulation §4.2, clipped to [φ_floor, 1])
  int material = -1;  ///< the material with the largest skeleton share (−1 in clear water)
  Resistance resistance{{0.0, 0.0}, 0.0, 0.0, 0.0, 0.0};  ///< the closures blended by share (c1, c2, a, b)
};

/// φ of a solid sum: 1 − S/Γ_s clipped to [φ_floor, 1] (formulation §4.2).
inline double fluid_fraction(const PorousMedium &medium, double solid) {
  return std::clamp(1.0 - solid / medium.skeleton_shepard, medium.phi_floor, 1.0);
}

/// φ and the blended closure of one skeleton sum (formulation §4.2, §3.2, §3.6): one definition for
/// the particles and for the FE run with the particles' porosity field.
PorousSample porous_sample(const PorousMedium &medium, const SkeletonSum &sum, double nu, double g);

/// Per particle (zero except for fluid particles near the skeleton).
struct PorousRates {
  std::vector<double> phi_rate;  ///< Dφ/Dt [1/s]
  std::vector<double> drag_c1;   ///< linear drag coefficient c1 [1/s]
  std::vector<double> drag_c2;   ///< quadratic drag coefficient c2 [1/m]
};

template <int dim>
class SkeletonTable;

/// Writes φ, V, m and the material of the fluid particles and `rates`; `u` is the velocity the
/// particles move with (it enters Dφ/Dt only). The sums come from the skeleton table
/// (porous/skeleton_table.hpp: Dφ/Dt = −(1/Γ_s) ∇S·u with S the solid sum, the same Eq. 17) ...
template <int dim>
void evaluate_porous_state(const StepContext<dim> &context, const SkeletonTable<dim> &table,
                           const std::vector<Vec<dim>> &u, ParticleSet<dim> &particles, PorousRates &rates);
/// ... or directly from each fluid particle's skeleton points, listed in `skeleton`.
template <int dim>
void evaluate_porous_state(const StepContext<dim> &context, const NeighbourList<dim> &skeleton,
                           const std::vector<Vec<dim>> &u, ParticleSet<dim> &particles, PorousRates &rates);

}  // namespace isph
