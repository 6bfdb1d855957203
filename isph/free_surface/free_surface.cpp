#include "isph/free_surface/free_surface.hpp"

#include <algorithm>

#include "isph/boundaries/wall_extrapolation.hpp"
#include "isph/neighbours/pair_loop.hpp"
#include "isph/porous/drag.hpp"

namespace isph {

namespace {

// Marrone et al. (2010) scan region, for candidates: with τ the particle's own spacing and n its
// outward normal, the particle is on the surface only if no neighbour lies both within √2 τ of it
// and within τ of T = x_i + τ n. The kernel-sum criteria alone also flag the second and third rows
// when the support spans several spacings (h/d = 1.874 in clear water over a 0.41 medium).
template <int dim>
bool scan_region_is_empty(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                          const ParticleSet<dim> &p, const Vec<dim> &normal, std::size_t i) {
  const double tau = spacing_of_volume<dim>(p.volume[i]);
  const Vec<dim> &x = p.position[i];
  const Vec<dim> target = x + tau * normal;
  for (const std::uint32_t *q = neighbours.begin(i); q != neighbours.end(i); ++q) {
    const std::uint32_t j = *q;
    if (p.kind[j] != ParticleKind::fluid && !is_boundary(p.kind[j])) continue;
    const Vec<dim> r = context.grid.displacement(x, p.position[j]);
    if (r.squaredNorm() < 2.0 * tau * tau && context.grid.displacement(target, p.position[j]).squaredNorm() < tau * tau)
      return false;
  }
  return true;
}

template <int dim>
void classify(const StepContext<dim> &context, const NeighbourList<dim> &neighbours, const KernelSums<dim> &sums,
              const std::vector<Vec<dim>> &drag, ParticleSet<dim> &p, FreeSurface &surface) {
  const std::size_t n = p.size();
  const auto &fs = context.settings.free_surface;
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    const double phi = p.volume_fraction[i], lambda = sums.lambda_min[i];
    const double ratio = sums.shepard[i] / context.lattice.shepard(phi);
    if (lambda <= fs.isolated_threshold) {
      surface.state[i] = SurfaceState::isolated;
    } else if (((lambda < fs.eigenvalue_threshold && ratio < fs.shepard_threshold) ||
                sums.neighbour_count[i] < sparse_neighbourhood_fraction * context.lattice.neighbours(phi)) &&
               scan_region_is_empty(context, neighbours, p, sums.normal[i], i)) {
      surface.state[i] = SurfaceState::surface;
      if (fs.offset_dirichlet) {
        const double half_spacing = 0.5 * spacing_of_volume<dim>(p.volume[i]);
        const Vec<dim> gradient =
            momentum_pressure_gradient<dim>(context.rho0, context.gravity, drag[i], p.acceleration[i]);
        surface.pressure[i] = std::max(0.0, -gradient.dot(sums.normal[i]) * half_spacing);
      }
    }
    p.free_surface[i] = static_cast<std::uint8_t>(surface.state[i]);
  }
}

template <int dim>
void add_surface_band(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                      const KernelSums<dim> &sums, const std::vector<Vec<dim>> &drag, ParticleSet<dim> &p,
                      FreeSurface &surface) {
  const double band = context.settings.free_surface.band_eigenvalue;
  if (band <= 0.0) return;
  const std::size_t n = p.size();
  std::vector<double> band_pressure(n, -1.0);
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid || surface.state[i] != SurfaceState::interior || sums.lambda_min[i] >= band)
      continue;
    const Vec<dim> gradient =
        momentum_pressure_gradient<dim>(context.rho0, context.gravity, drag[i], p.acceleration[i]);
    double weight = 0.0, sum = 0.0;
    for_each_pair(i, neighbours, context.grid, p.position, context.kernel.support(),
                  [&](std::uint32_t s, const Vec<dim> &r, double d) {
                    if (p.kind[s] != ParticleKind::fluid || surface.state[s] != SurfaceState::surface) return;
                    const double w = context.kernel.W(d);
                    weight += w;
                    sum += w * (surface.pressure[s] - gradient.dot(r));  // r = x_s − x_i
                  });
    if (weight > 0.0) band_pressure[i] = std::max(0.0, sum / weight);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (band_pressure[i] >= 0.0) {
      surface.state[i] = SurfaceState::band;
      surface.pressure[i] = band_pressure[i];
      p.free_surface[i] = static_cast<std::uint8_t>(SurfaceState::band);
    }
}

}  // namespace

template <int dim>
void detect_free_surface(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                         const KernelSums<dim> &sums, const Prediction<dim> &prediction, ParticleSet<dim> &particles,
                         FreeSurface &surface) {
  surface.state.assign(particles.size(), SurfaceState::interior);
  surface.pressure.assign(particles.size(), 0.0);
  classify(context, neighbours, sums, prediction.drag_acceleration, particles, surface);
  add_surface_band(context, neighbours, sums, prediction.drag_acceleration, particles, surface);
}

template void detect_free_surface(const StepContext<2> &, const NeighbourList<2> &, const KernelSums<2> &,
                                  const Prediction<2> &, ParticleSet<2> &, FreeSurface &);

}  // namespace isph
