#pragma once
// The wall acts on the free-surface normal as a mirror [derived]: next to a wall, the normal of
// fluid particle i is the pull of the fluid plus that of its mirror image across the nearest wall
// surface (x_s = x_b + ½ V_b^(1/D) n_b). Wall particles themselves do not pull: above a contact line
// they are dry, and counting them (even along the wall normal only) tilted the normal of the corner
// particle by 25° away from the wall, lowered its offset Dirichlet pressure by 10 % and lifted it
// along the wall, launching the standing waves that made max |u| ≈ 4e-3 m/s in still water at
// h/d_0 = 1.874.
#include <cstdint>

#include "isph/neighbours/neighbour_list.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

/// Adds to `inward` (Σ V_j (F/r) r_ij over fluid j) the images of i and its fluid neighbours across
/// the surface of the wall particle `wall`.
template <int dim>
void add_mirror_images(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                       const ParticleSet<dim> &p, std::size_t i, std::uint32_t wall, Vec<dim> &inward) {
  const auto &x = p.position;
  const Vec<dim> &n_w = p.wall_normal[wall];
  const double half = 0.5 * spacing_of_volume<dim>(p.volume[wall]);
  const Vec<dim> surface = x[wall] + half * n_w;
  const double support = context.kernel.support();
  auto add_image = [&](std::uint32_t j) {
    const Vec<dim> xj = x[i] + context.grid.displacement(x[i], x[j]);  // j's minimum image next to i
    const Vec<dim> r = xj + 2.0 * (surface - xj).dot(n_w) * n_w - x[i];  // to j's mirror image
    const double d = r.norm();
    if (d < support) inward += p.volume[j] * context.kernel.F_over_r(d) * r;
  };
  add_image(static_cast<std::uint32_t>(i));
  // Only the neighbours within the support: at a convex corner the image of one beyond it can come
  // nearer, and which of those a list holds depends on when it was built.
  for (const std::uint32_t *q = neighbours.begin(i); q != neighbours.end(i); ++q)
    if (p.kind[*q] == ParticleKind::fluid && context.grid.displacement(x[i], x[*q]).squaredNorm() < support * support)
      add_image(*q);
}

}  // namespace isph
