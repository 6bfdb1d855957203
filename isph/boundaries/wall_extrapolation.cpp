#include "isph/boundaries/wall_extrapolation.hpp"

namespace isph {

template <int dim>
void extrapolate_to_walls(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                          const ParticleSet<dim> &p, const std::vector<Vec<dim>> &u_source,
                          const std::vector<Vec<dim>> &u_kinematic, bool with_ghosts, WallState<dim> &walls) {
  const std::size_t n = p.size();
  const auto &x = p.position;
  const double support = context.kernel.support();
  // Only the fluid within the support: a neighbour list also holds pairs up to its skin, and which
  // ones depends on when it was built; kept with weight 0 they became explicit zeros in the PPE's
  // wall rows, and the AMG set-up (and so the solution's round-off) depended on the list's history.
  auto is_fluid_within = [&](std::size_t b, std::uint32_t f) {
    return p.kind[f] == ParticleKind::fluid && context.grid.displacement(x[b], x[f]).squaredNorm() < support * support;
  };
  walls.offsets.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t b = 0; b < n; ++b)
    if (is_boundary(p.kind[b]))
      for (const std::uint32_t *q = neighbours.begin(b); q != neighbours.end(b); ++q)
        walls.offsets[b + 1] += is_fluid_within(b, *q);
  for (std::size_t b = 0; b < n; ++b) walls.offsets[b + 1] += walls.offsets[b];
  walls.fluid.assign(walls.offsets[n], 0);
  walls.weight.assign(walls.offsets[n], 0.0);
  walls.hydrostatic.assign(n, 0.0);
  walls.u_source.assign(n, Vec<dim>::Zero());
  if (with_ghosts) walls.u_ghost.assign(n, Vec<dim>::Zero());

#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t b = 0; b < n; ++b) {
    if (!is_boundary(p.kind[b])) continue;
    std::uint64_t k = walls.offsets[b];
    double total = 0.0;
    Vec<dim> offset = Vec<dim>::Zero(), u_extrapolated = Vec<dim>::Zero(), u_kin = Vec<dim>::Zero();
    for (const std::uint32_t *q = neighbours.begin(b); q != neighbours.end(b); ++q) {
      const std::uint32_t f = *q;
      if (p.kind[f] != ParticleKind::fluid) continue;
      const Vec<dim> r = context.grid.displacement(x[b], x[f]);
      if (r.squaredNorm() >= support * support) continue;  // as is_fluid_within
      const double w = context.kernel.W(r.norm()) * p.volume[f];
      walls.fluid[k] = f;
      walls.weight[k] = w;
      ++k;
      total += w;
      offset -= w * r;  // Σ w (x_b − x_f)
      u_extrapolated += w * u_source[f];
      u_kin += w * u_kinematic[f];
    }
    const Vec<dim> u_wall = p.kind[b] == ParticleKind::buffer ? p.velocity[b] : Vec<dim>::Zero();
    if (total <= 0.0) {
      walls.u_source[b] = u_wall;
      if (with_ghosts) walls.u_ghost[b] = u_wall;
      continue;
    }
    for (std::uint64_t m = walls.offsets[b]; m < walls.offsets[b + 1]; ++m) walls.weight[m] /= total;
    offset /= total;
    u_extrapolated /= total;
    u_kin /= total;
    // Static walls (a_b = 0): ρ_0 g, also next to porous fluid — the drag-consistent projection
    // (porous/drag.hpp) makes ρ_0 g the discrete pressure gradient of a porous medium at rest. Not
    // the steady seepage gradient ρ_0 (g − c u): it assumes the drag is balanced by pressure, which
    // is false in a transient (water falling onto the floor of a dry layer got a wall suction and
    // blew up at t = 0.15 s).
    walls.hydrostatic[b] = context.rho0 * context.gravity.dot(offset);
    const Vec<dim> &n_b = p.wall_normal[b];
    walls.u_source[b] = u_extrapolated - (u_kin - u_wall).dot(n_b) * n_b;
    if (with_ghosts) {
      if (p.free_slip[b])
        walls.u_ghost[b] = u_kin - 2.0 * (u_kin - u_wall).dot(n_b) * n_b;
      else
        walls.u_ghost[b] = 2.0 * u_wall - u_kin;
    }
  }
}

template <int dim>
void set_wall_pressures(const WallState<dim> &walls, ParticleSet<dim> &particles) {
  const std::size_t n = particles.size();
  auto &p = particles.pressure;
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t b = 0; b < n; ++b) {
    if (!is_boundary(particles.kind[b])) continue;
    double value = walls.hydrostatic[b];
    for (std::uint64_t m = walls.offsets[b]; m < walls.offsets[b + 1]; ++m) value += walls.weight[m] * p[walls.fluid[m]];
    p[b] = walls.has_fluid(b) ? value : 0.0;
  }
}

template void extrapolate_to_walls(const StepContext<2> &, const NeighbourList<2> &, const ParticleSet<2> &,
                                   const std::vector<Vec<2>> &, const std::vector<Vec<2>> &, bool, WallState<2> &);
template void set_wall_pressures(const WallState<2> &, ParticleSet<2> &);

}  // namespace isph
