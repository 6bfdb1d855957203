#include "isph/neighbours/neighbour_search.hpp"

namespace isph {

template <int dim>
typename NeighbourSearch<dim>::Update NeighbourSearch<dim>::update(const StepContext<dim> &context, ParticleSet<dim> &p,
                                                                   bool resort_due) {
  const double skin = context.search_radius - context.kernel.support();
  if (!resort_due && !force_rebuild_ && all_.max_displacement(context.grid, p.position) < 0.5 * skin) return {};
  if (resort_due) {
    // The order the fluid–wall list's cell index would have (its candidates first, by cell key):
    // only the order, the lists are built once, after the permutation.
    order_.build(context.grid, p.position, &wanted(p));
    p.permute(order_.order());
  }
  build(context, p);
  force_rebuild_ = false;
  return {true, resort_due};
}

template <int dim>
const std::vector<std::uint8_t> &NeighbourSearch<dim>::wanted(const ParticleSet<dim> &p) {
  wanted_.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) wanted_[i] = p.kind[i] == ParticleKind::fluid || is_boundary(p.kind[i]);
  return wanted_;
}

template <int dim>
void NeighbourSearch<dim>::build(const StepContext<dim> &context, const ParticleSet<dim> &p) {
  const std::size_t n = p.size();
  const std::vector<std::uint8_t> &candidates = wanted(p);
  all_.build(context.grid, p.position, candidates, context.search_radius, &candidates);
  if (context.medium.empty() || context.settings.skeleton_sums != SkeletonSums::direct) return;
  std::vector<std::uint8_t> fluid(n), skeleton(n);
  for (std::size_t i = 0; i < n; ++i) {
    fluid[i] = p.kind[i] == ParticleKind::fluid;
    skeleton[i] = p.kind[i] == ParticleKind::skeleton;
  }
  skeleton_.build(context.grid, p.position, fluid, context.search_radius, &skeleton);
}

template class NeighbourSearch<2>;

}  // namespace isph
