#include "isph/projection/corrector.hpp"

#include "isph/neighbours/pair_loop.hpp"

namespace isph {

template <int dim>
void correct_velocities(const StepView<dim> &v, std::vector<Vec<dim>> &u) {
  const ParticleSet<dim> &particles = v.particles;
  const std::size_t n = particles.size();
  const double *V = particles.volume.data();
  const double *p = particles.pressure.data();
  const ParticleKind *kind = particles.kind.data();
  const auto &kernel = v.context.kernel;
  const StepState<dim> &s = v.state;
  const double dt = s.dt, rho0 = v.context.rho0;
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != ParticleKind::fluid) continue;
    Vec<dim> sum = Vec<dim>::Zero();
    const double p_i = p[i];
    for_each_pair(i, v.neighbours.all(), v.context.grid, particles.position, kernel.support(),
                  [&](std::uint32_t j, const Vec<dim> &r, double d) {
                    if (kind[j] != ParticleKind::fluid && !is_boundary(kind[j])) return;
                    sum += (V[j] * (p[j] - p_i) * kernel.F_over_r(d)) * r;
                  });
    u[i] = s.prediction.u_star[i] - (dt / rho0) * (s.sums.correction[i] * sum) / s.prediction.drag_factor[i];
  }
}

template void correct_velocities(const StepView<2> &, std::vector<Vec<2>> &);

}  // namespace isph
