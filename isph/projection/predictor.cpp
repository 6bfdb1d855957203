#include "isph/projection/predictor.hpp"

#include "isph/neighbours/pair_loop.hpp"
#include "isph/porous/drag.hpp"

namespace isph {

template <int dim>
void predict(const StepContext<dim> &context, const NeighbourList<dim> &neighbours, const PorousRates &rates,
             const WallState<dim> &walls, double dt, ParticleSet<dim> &p, Prediction<dim> &prediction) {
  const std::size_t n = p.size();
  auto &x = p.position;
  const auto &u = p.velocity;
  const auto &V = p.volume;
  const auto &phi = p.volume_fraction;
  const auto &kernel = context.kernel;
  const bool weighted = context.settings.phi_weighted_viscosity;
  const double viscous_factor = 2.0 / context.clear_water.morris_x2;
  auto &u_star = prediction.u_star;
  u_star = u;
  prediction.drag_factor.assign(n, 1.0);
  prediction.drag_acceleration.assign(n, Vec<dim>::Zero());
#pragma omp parallel for schedule(static, particle_chunk) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    Vec<dim> laplacian = Vec<dim>::Zero();
    for_each_pair(i, neighbours, context.grid, x, kernel.support(), [&](std::uint32_t j, const Vec<dim> &, double d) {
      const bool fluid = p.kind[j] == ParticleKind::fluid;
      if (!fluid && !is_boundary(p.kind[j])) return;
      const double mean_phi = weighted && fluid ? 0.5 * (phi[i] + phi[j]) / phi[i] : 1.0;
      laplacian += (V[j] * 2.0 * mean_phi * kernel.F_over_r(d)) * ((fluid ? u[j] : walls.u_ghost[j]) - u[i]);
    });
    const Vec<dim> other = viscous_factor * context.nu * laplacian + context.gravity;
    const PointImplicitDrag drag = PointImplicitDrag::at<dim>(rates.drag_c1[i], rates.drag_c2[i], u[i]);
    u_star[i] = (u[i] + dt * other) / drag.factor(dt);
    prediction.drag_factor[i] = drag.factor(dt);
    prediction.drag_acceleration[i] = drag.acceleration<dim>(u[i]);
    p.resistance[i] = prediction.drag_acceleration[i];
  }
  prediction.x_old = x;
  prediction.u_old = u;
#pragma omp parallel for schedule(static, particle_chunk) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i)
    if (p.kind[i] == ParticleKind::fluid || p.kind[i] == ParticleKind::buffer)
      x[i] = context.grid.wrap(prediction.x_old[i] + dt * u_star[i]);
}

template void predict(const StepContext<2> &, const NeighbourList<2> &, const PorousRates &, const WallState<2> &,
                      double, ParticleSet<2> &, Prediction<2> &);

}  // namespace isph
