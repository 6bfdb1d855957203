#pragma once
// What the stages of one step hand to each other (formulation §11), one struct per stage output,
// passed explicitly: each stage reads the parts it needs and writes its own. Nothing here carries
// over to the next step (the particle set does), so a restart needs none of it.
#include <vector>

#include "isph/boundaries/wall_extrapolation.hpp"
#include "isph/free_surface/free_surface.hpp"
#include "isph/neighbours/neighbour_search.hpp"
#include "isph/operators/kernel_sums.hpp"
#include "isph/porous/porous_state.hpp"
#include "isph/ppe/ppe_source.hpp"
#include "isph/projection/predictor.hpp"

namespace isph {

template <int dim>
struct StepState {
  double dt = 0.0;
  PorousRates porous;             ///< porous state: Dφ/Dt and the drag coefficients
  WallState<dim> walls;           ///< wall extrapolation and the velocities walls show
  KernelSums<dim> sums;           ///< Γ, B, L, normals of the current position state
  std::vector<double> deviation_k;  ///< ε^k = Γ^k/Γ_lat − 1 at the start of the step (formulation §8.4)
  Prediction<dim> prediction;     ///< r^k, u^k, u*, the drag factor
  FreeSurface surface;            ///< surface states and Dirichlet pressures at r*
  PpeSource source;               ///< the PPE right-hand side per particle
  std::vector<double> divergence; ///< work array for divergences
};

/// Everything a stage or a scheme may read: the constants, the neighbours, the particles and the
/// step state so far.
template <int dim>
struct StepView {
  const StepContext<dim> &context;
  const NeighbourSearch<dim> &neighbours;
  const ParticleSet<dim> &particles;
  const StepState<dim> &state;
};

}  // namespace isph
