#include "isph/neighbours/neighbour_search.hpp"

#include <algorithm>

namespace isph {

template <int dim>
typename NeighbourSearch<dim>::Update NeighbourSearch<dim>::update(const StepContext<dim> &context, ParticleSet<dim> &p,
                                                                   bool resort_due) {
  if (!resort_due && !force_rebuild_ && moved_.size() == p.size()) {
    const double skin = context.search_radius - context.kernel.support();
    const std::size_t moved = all_.mark_moved(context.grid, p.position, 0.5 * skin, moved_);
    if (moved == 0) return {};
    // A fast flow marks many at once: then no search for what a refresh would renew.
    if (moved <= refresh_limit() && refresh(context, p, skin)) return {true, true, false};
  }
  if (resort_due) {
    // The order the fluid–wall list's cell index would have (its candidates first, by cell key):
    // only the order, the lists are built once, after the permutation.
    classify(p);
    order_.build(context.grid, p.position, &wanted_);
    p.permute(order_.order());
  }
  build(context, p);
  force_rebuild_ = false;
  return {true, false, resort_due};
}

template <int dim>
void NeighbourSearch<dim>::classify(const ParticleSet<dim> &p) {
  const std::size_t n = p.size();
  wanted_.resize(n);
  fluid_.resize(n);
  skeleton_points_.resize(n);
  wanted_count_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    fluid_[i] = p.kind[i] == ParticleKind::fluid;
    skeleton_points_[i] = p.kind[i] == ParticleKind::skeleton;
    wanted_[i] = fluid_[i] || is_boundary(p.kind[i]);
    wanted_count_ += wanted_[i];
  }
}

template <int dim>
bool NeighbourSearch<dim>::direct_skeleton(const StepContext<dim> &context) const {
  return !context.medium.empty() && context.settings.skeleton_sums == SkeletonSums::direct;
}

template <int dim>
void NeighbourSearch<dim>::build(const StepContext<dim> &context, const ParticleSet<dim> &p) {
  classify(p);
  moved_.assign(p.size(), 0);
  all_.build(context.grid, p.position, wanted_, context.search_radius, &wanted_);
  if (direct_skeleton(context)) skeleton_.build(context.grid, p.position, fluid_, context.search_radius, &skeleton_points_);
}

/// Which lists the moved particles invalidate (docs/performance.md, "Partial refreshes of the
/// lists"): their own, and those of the particles within the support of one of them now (a moved
/// particle is rechecked at every update, whatever it did since). Every other list stays valid: its
/// particle and each unmoved neighbour are within half the skin of their positions at the build, as
/// at every update since, so they have closed in by less than a skin since the build and by less
/// than two since any later renewal — which is therefore built with twice the skin.
template <int dim>
bool NeighbourSearch<dim>::refresh(const StepContext<dim> &context, const ParticleSet<dim> &p, double skin) {
  const double support = context.kernel.support(), radius = support + 2.0 * skin;
  if (!all_.refresh(context.grid, p.position, wanted_, radius, &wanted_, moved_, support, refresh_limit()))
    return false;
  // The skeleton points never move: a fluid particle's list goes stale only with its own motion.
  if (direct_skeleton(context))
    skeleton_.refresh(context.grid, p.position, fluid_, radius, &skeleton_points_, moved_, 0.0, p.size());
  return true;
}

template class NeighbourSearch<2>;

}  // namespace isph
