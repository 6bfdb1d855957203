#include "isph/projection/corrector.hpp"

#include "isph/neighbours/pair_loop.hpp"

namespace isph {

template <int dim>
void correct_velocities(const StepView<dim> &v, std::vector<Vec<dim>> &u) {
  const ParticleSet<dim> &particles = v.particles;
  const std::size_t n = particles.size();
  const auto &V = particles.volume;
  const auto &p = particles.pressure;
  const auto &kernel = v.context.kernel;
  const StepState<dim> &s = v.state;
  const double dt = s.dt, rho0 = v.context.rho0;
#pragma omp parallel for schedule(static, particle_chunk) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (particles.kind[i] != ParticleKind::fluid) continue;
    Vec<dim> sum = Vec<dim>::Zero();
    for_each_pair(i, v.neighbours.all(), v.context.grid, particles.position, kernel.support(),
                  [&](std::uint32_t j, const Vec<dim> &r, double d) {
                    if (particles.kind[j] != ParticleKind::fluid && !is_boundary(particles.kind[j])) return;
                    sum += (V[j] * (p[j] - p[i]) * kernel.F_over_r(d)) * r;
                  });
    u[i] = s.prediction.u_star[i] - (dt / rho0) * (s.sums.correction[i] * sum) / s.prediction.drag_factor[i];
  }
}

template void correct_velocities(const StepView<2> &, std::vector<Vec<2>> &);

}  // namespace isph
