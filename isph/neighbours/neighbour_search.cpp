#include "isph/neighbours/neighbour_search.hpp"

namespace isph {

template <int dim>
typename NeighbourSearch<dim>::Update NeighbourSearch<dim>::update(const StepContext<dim> &context, ParticleSet<dim> &p,
                                                                   bool resort_due) {
  const double skin = context.search_radius - context.kernel.support();
  if (!resort_due && !force_rebuild_ && all_.max_displacement(context.grid, p.position) < 0.5 * skin) return {};
  build(context, p);
  if (resort_due) {
    p.permute(all_.cell_order());
    build(context, p);
  }
  force_rebuild_ = false;
  return {true, resort_due};
}

template <int dim>
void NeighbourSearch<dim>::build(const StepContext<dim> &context, const ParticleSet<dim> &p) {
  const std::size_t n = p.size();
  std::vector<std::uint8_t> wanted(n), fluid(n), skeleton(n);
  for (std::size_t i = 0; i < n; ++i) {
    wanted[i] = p.kind[i] == ParticleKind::fluid || is_boundary(p.kind[i]);
    fluid[i] = p.kind[i] == ParticleKind::fluid;
    skeleton[i] = p.kind[i] == ParticleKind::skeleton;
  }
  all_.build(context.grid, p.position, wanted, context.search_radius, &wanted);
  if (!context.medium.empty() && context.settings.skeleton_sums == SkeletonSums::direct)
    skeleton_.build(context.grid, p.position, fluid, context.search_radius, &skeleton);
}

template class NeighbourSearch<2>;

}  // namespace isph
