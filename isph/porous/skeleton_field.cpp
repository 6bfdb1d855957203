#include "isph/porous/skeleton_field.hpp"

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
PorousSample SkeletonField<dim>::at(const Vec<dim> &x) const {
  SkeletonSum sum;
  if (!medium_.empty()) {
    const double support = kernel_.support();
    cells_.for_each_near(grid_, x, [&](std::uint32_t j) {
      const double d = grid_.displacement(x, position_[j]).norm();
      if (d < support) sum.add(medium_, material_[j], volume_[j], kernel_.W(d));
    });
  }
  return porous_sample(medium_, sum, nu_, g_);
}

template class SkeletonField<2>;

}  // namespace isph
