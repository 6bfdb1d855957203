#pragma once
// What one step did and what it cost; the run driver accumulates it, the benchmark reports it.
#include "isph/ppe/linear_solver.hpp"

namespace isph {

struct StepReport {
  double dt = 0.0;
  double max_speed = 0.0;                ///< max |u| over fluid particles after the step [m/s]
  double max_divergence_error = 0.0;     ///< max |∇·u^{k+1} + (1/φ) Dφ/Dt| Δt over interior fluid particles
                                         ///< (0 on steps between isph.divergence_check_interval)
  int surface_particles = 0;
  LinearSolveReport ppe;
  bool neighbours_rebuilt = false;
  // wall time per stage [s]; t_porous (the skeleton sums, formulation §4) is part of t_pairs
  double t_neighbours = 0.0, t_porous = 0.0, t_pairs = 0.0, t_assembly = 0.0, t_ppe_transfer = 0.0, t_ppe_setup = 0.0,
         t_ppe_solve = 0.0;
};

}  // namespace isph
