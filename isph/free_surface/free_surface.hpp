#pragma once
// Free-surface detection (formulation §12.4). A fluid particle is a surface candidate if
// λ_min(B_i) < eigenvalue_threshold and Γ_i/Γ_lat(φ_i) < shepard_threshold (both volume-weighted, so
// porous-zone particles at V_0/φ are not flagged, formulation §12.2), or if it has fewer than half
// the lattice neighbours; a candidate is a surface particle if the scan region above it is empty
// (Marrone et al. 2010); isolated if λ_min ≤ isolated_threshold. Surface particles get a Dirichlet
// pressure: 0, or (default) the pressure half a spacing below the surface,
// p = ρ_0 (a_i − g − a_drag)·n_i d_i/2 ≥ 0, which puts p = 0 on the surface itself rather than on the
// outermost particle centres [derived; verified by the hydrostatic test].
//
// The surface band [derived]: interior particles whose stencil the surface still truncates
// (λ_min(B) below band_eigenvalue) take the pressure extrapolated from the surface particles next to
// them, p = Σ_s w_s [p_s + ∇p·(x_i − x_s)] / Σ w_s with ∇p = ρ_0 (g + a_drag − a_i), instead of an
// equation: with a support of several spacings (h/d = 1.874) their one-sided PPE rows admit a
// growing odd-even mode (measured in a still tank: 1e-14 → 1e-1 m/s within 3 s).
#include <cstdint>
#include <vector>

#include "isph/operators/kernel_sums.hpp"
#include "isph/projection/predictor.hpp"

namespace isph {

/// Free-surface state of a fluid particle (ParticleSet::free_surface).
enum class SurfaceState : std::uint8_t { interior = 0, surface = 1, isolated = 2, band = 3 };

struct FreeSurface {
  std::vector<SurfaceState> state;
  std::vector<double> pressure;  ///< the Dirichlet pressure of surface, isolated and band particles
  bool has_equation(std::size_t i) const { return state[i] == SurfaceState::interior; }
};

/// A fluid particle with fewer neighbours than this fraction of the lattice count at its φ is a
/// surface candidate whatever its kernel sums say (formulation §12.4: N_min).
constexpr double sparse_neighbourhood_fraction = 0.5;

/// Classifies the fluid particles at the current (predicted) positions from their kernel sums; the
/// Dirichlet pressures take the drag of the prediction and the particles' acceleration of the last
/// step. Writes `surface` and, for output, ParticleSet::free_surface.
template <int dim>
void detect_free_surface(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                         const KernelSums<dim> &sums, const Prediction<dim> &prediction, ParticleSet<dim> &particles,
                         FreeSurface &surface);

}  // namespace isph
