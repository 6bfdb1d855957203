#pragma once
// Point probes and gauge stations, read from the particles at their current positions through a
// cell index built for them, so that each probe visits only the particles near it.
#include "isph/neighbours/cell_index.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

template <int dim>
class ProbeSampler {
 public:
  ProbeSampler(const StepContext<dim> &context, const ParticleSet<dim> &particles);

  /// Pressure head p/(ρ g) at a point by linear moving least squares over fluid and boundary
  /// particles with Shepard weights (Shepard where the fit is degenerate; 0 where no fluid is near).
  double pressure_head(const Vec<dim> &point) const;
  /// Free-surface elevation at abscissa x: the highest fluid particle within d_0 of x plus half its
  /// spacing (benchmarks.md §3.6), NaN where there is no fluid.
  double surface_elevation(double x) const;

 private:
  const StepContext<dim> &context_;
  const ParticleSet<dim> &particles_;
  CellIndex<dim> cells_;
};

}  // namespace isph
