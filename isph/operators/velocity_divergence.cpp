#include "isph/operators/velocity_divergence.hpp"

#include "isph/neighbours/pair_loop.hpp"

namespace isph {

template <int dim>
void velocity_divergence(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                         const ParticleSet<dim> &p, const WallState<dim> &walls, const std::vector<Vec<dim>> &u,
                         std::vector<double> &divergence) {
  const std::size_t n = p.size();
  const auto &V = p.volume;
  const auto &kernel = context.kernel;
  divergence.assign(n, 0.0);
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    double div = 0.0;
    for_each_pair(i, neighbours, context.grid, p.position, kernel.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
      if (p.kind[j] == ParticleKind::fluid)
        div += divergence_term<dim>(V[j], kernel.F_over_r(d), r, u[j] - u[i]);
      else if (is_boundary(p.kind[j]))
        div += divergence_term<dim>(V[j], kernel.F_over_r(d), r, walls.u_source[j] - u[i]);
    });
    divergence[i] = div;
  }
}

template void velocity_divergence(const StepContext<2> &, const NeighbourList<2> &, const ParticleSet<2> &,
                                  const WallState<2> &, const std::vector<Vec<2>> &, std::vector<double> &);

}  // namespace isph
