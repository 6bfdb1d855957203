#include "isph/projection/move_particles.hpp"

#include <algorithm>

namespace isph {

template <int dim>
double move_particles(const StepContext<dim> &context, const Prediction<dim> &prediction, double dt,
                      ParticleSet<dim> &p) {
  const std::size_t n = p.size();
  auto &x = p.position;
  const auto &u = p.velocity;
  double umax = 0.0;
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) reduction(max : umax) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] == ParticleKind::fluid) {
      x[i] = context.grid.wrap(prediction.x_old[i] + dt * u[i]);
      p.acceleration[i] = (u[i] - prediction.u_old[i]) / dt;
      umax = std::max(umax, u[i].norm());
    } else if (p.kind[i] == ParticleKind::buffer) {
      x[i] = context.grid.wrap(prediction.x_old[i] + dt * u[i]);
    }
  }
  return umax;
}

template double move_particles(const StepContext<2> &, const Prediction<2> &, double, ParticleSet<2> &);

}  // namespace isph
