#include "isph/porous/skeleton_field.hpp"

#include <algorithm>

namespace isph {

template <int dim>
SkeletonField<dim>::SkeletonField(const StepContext<dim> &context, const ParticleSet<dim> &p)
    : kernel_(context.kernel), grid_(context.grid), medium_(context.medium), nu_(context.nu),
      g_(context.gravity.norm()) {
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.kind[j] != ParticleKind::skeleton) continue;
    position_.push_back(p.position[j]);
    volume_.push_back(p.volume[j]);
    material_.push_back(p.material[j]);
  }
  cells_.build(grid_, position_);
}

template <int dim>
SkeletonSum SkeletonField<dim>::sum(const Vec<dim> &x, Vec<dim> *grad_solid) const {
  SkeletonSum s;
  if (grad_solid) grad_solid->setZero();
  for_each_near(x, [&](int material, double volume, const Vec<dim> &r, double d) {
    s.add(medium_, material, volume, kernel_.W(d));
    if (grad_solid) *grad_solid += (medium_.materials[material].solid_fraction * volume * kernel_.F_over_r(d)) * r;
  });
  return s;
}

template <int dim>
Box<dim> SkeletonField<dim>::bounds() const {
  Box<dim> b{Vec<dim>::Zero(), Vec<dim>::Zero()};
  if (position_.empty()) return b;
  b.min = b.max = position_.front();
  for (const Vec<dim> &x : position_)
    for (int d = 0; d < dim; ++d) {
      b.min[d] = std::min(b.min[d], x[d]);
      b.max[d] = std::max(b.max[d], x[d]);
    }
  return b;
}

template class SkeletonField<2>;

}  // namespace isph
