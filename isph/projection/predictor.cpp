#include "isph/projection/predictor.hpp"

#include <stdexcept>

#include "isph/porous/drag.hpp"

namespace isph {

template <int dim>
void predict(const StepContext<dim> &context, const std::vector<Vec<dim>> &viscous, const PorousRates &rates,
             double dt, ParticleSet<dim> &p, Prediction<dim> &prediction) {
  const std::size_t n = p.size();
  if (viscous.size() != n) throw std::logic_error("predict: the viscous sum of state k is missing");
  auto &x = p.position;
  const auto &u = p.velocity;
  const double viscous_factor = 2.0 / context.clear_water.morris_x2;
  auto &u_star = prediction.u_star;
  u_star = u;
  prediction.drag_factor.assign(n, 1.0);
  prediction.drag_acceleration.assign(n, Vec<dim>::Zero());
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    const Vec<dim> other = viscous_factor * context.nu * viscous[i] + context.gravity;
    const PointImplicitDrag drag = PointImplicitDrag::at<dim>(rates.drag_c1[i], rates.drag_c2[i], u[i]);
    u_star[i] = (u[i] + dt * other) / drag.factor(dt);
    prediction.drag_factor[i] = drag.factor(dt);
    prediction.drag_acceleration[i] = drag.acceleration<dim>(u[i]);
    p.resistance[i] = prediction.drag_acceleration[i];
  }
  prediction.x_old = x;
  prediction.u_old = u;
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i)
    if (p.kind[i] == ParticleKind::fluid || p.kind[i] == ParticleKind::buffer)
      x[i] = context.grid.wrap(prediction.x_old[i] + dt * u_star[i]);
}

template void predict(const StepContext<2> &, const std::vector<Vec<2>> &, const PorousRates &, double,
                      ParticleSet<2> &, Prediction<2> &);

}  // namespace isph
