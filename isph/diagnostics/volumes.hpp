#pragma once
// Fluid-volume diagnostics (formulation §5.4).
#include "isph/kernel/lattice_table.hpp"
#include "isph/operators/kernel_sums.hpp"

namespace isph {

/// Σ φ_i V_i over fluid particles: the conserved fluid volume, N V_0 for any particle distribution.
template <int dim>
double fluid_volume(const ParticleSet<dim> &particles);

/// The fluid volume as the particles' summation density measures it: Σ φ_i V_i Γ_lat/Γ_i over fluid
/// particles with a complete kernel support (λ_min(B) ≥ full_support_eigenvalue) plus φ_i V_i over
/// the others, from the kernel sums of a position state. Equal to Σ φ V when the fluid is not
/// compressed.
template <int dim>
double fluid_volume_by_density(const ParticleSet<dim> &particles, const KernelSums<dim> &sums, const LatticeTable &lattice);

}  // namespace isph
