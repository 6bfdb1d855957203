#include "isph/projection/time_step.hpp"

#include <algorithm>
#include <cmath>

namespace isph {

template <int dim>
double stable_time_step(const StepContext<dim> &context, const ParticleSet<dim> &p) {
  double umax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) umax = std::max(umax, p.velocity[i].norm());
  const double h = context.kernel.h(), g = context.gravity.norm();
  double dt = context.settings.dt_max;
  if (umax > 0.0) dt = std::min(dt, context.settings.cfl * context.d0 / umax);
  if (context.nu > 0.0) dt = std::min(dt, 0.125 * h * h / context.nu);
  if (g > 0.0) dt = std::min(dt, 0.25 * std::sqrt(h / g));
  return dt;
}

template double stable_time_step(const StepContext<2> &, const ParticleSet<2> &);

}  // namespace isph
