#include "isph/boundaries/open_boundaries.hpp"

namespace isph {

template <int dim>
OpenBoundaries<dim>::OpenBoundaries(const Case &c) : floor_y_(c.domain.min.y()) {
  static_assert(dim == 2, "the case format describes 2-D inlets");
  if (const auto &in = c.boundaries.inflow) inlet_ = Inlet{in->start, in->normal(), c.inlet_columns() * c.isph.particle_spacing};
  if (c.boundaries.outflow) outlet_x_ = c.boundaries.outflow->x;
}

template <int dim>
bool OpenBoundaries<dim>::exchange(const StepContext<dim> &context, ParticleSet<dim> &p, OpenBoundaryCounts &counts,
                                   std::uint64_t &next_id) const {
  bool changed = false;
  if (inlet_) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (p.kind[i] != ParticleKind::buffer || (p.position[i] - inlet_->point).dot(inlet_->normal) < 0.0) continue;
      const std::size_t spawned = p.append_copy(i);  // the buffer particle that replaces it, upstream
      p.id[spawned] = next_id++;
      p.position[spawned] = p.position[i] - inlet_->depth * inlet_->normal;
      p.kind[i] = ParticleKind::fluid;  // keeps its position, velocity U_in and pressure
      p.volume[i] = context.V0;
      p.mass[i] = context.rho0 * context.V0;
      p.volume_fraction[i] = 1.0;
      p.material[i] = -1;
      p.wall_normal[i] = Vec<dim>::Zero();
      ++counts.entered;
      changed = true;
    }
  }
  if (outlet_x_) {
    auto gone = [&](std::size_t i) {
      return p.kind[i] == ParticleKind::fluid && (p.position[i].x() > *outlet_x_ || p.position[i].y() < floor_y_);
    };
    std::size_t first = 0;  // most steps remove nothing: find the first before allocating
    while (first < p.size() && !gone(first)) ++first;
    if (first < p.size()) {
      std::vector<std::uint32_t> keep(first);
      for (std::size_t i = 0; i < first; ++i) keep[i] = static_cast<std::uint32_t>(i);
      for (std::size_t i = first; i < p.size(); ++i)
        if (!gone(i)) keep.push_back(static_cast<std::uint32_t>(i));
      counts.left += static_cast<std::int64_t>(p.size() - keep.size());
      p.permute(keep);
      changed = true;
    }
  }
  return changed;
}

template class OpenBoundaries<2>;

}  // namespace isph
