#include "isph/projection/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "isph/step/step_failure.hpp"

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

template <int dim>
void require_time_step_above_floor(const StepContext<dim> &context, const ParticleSet<dim> &p, double dt, long step,
                                   double time) {
  const double floor = context.settings.time_step_floor();
  if (dt >= floor) return;
  double umax = 0.0;
  std::uint64_t fastest = StepFailure::no_particle;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid && p.velocity[i].norm() > umax) umax = p.velocity[i].norm(), fastest = p.id[i];
  std::ostringstream m;
  m << "the time step Δt = " << dt << " s fell below the floor 1e-9 isph.end_time = " << floor
    << " s: the fastest fluid particle moves at " << umax
    << " m/s, and Δt = isph.cfl d_0/|u| (a flow that has blown up, or a Courant number too small)";
  throw StepFailure(step, time, fastest, m.str());
}

template double stable_time_step(const StepContext<2> &, const ParticleSet<2> &);
template void require_time_step_above_floor(const StepContext<2> &, const ParticleSet<2> &, double, long, double);

}  // namespace isph
