#pragma once
// The porous state the particle solver sees, as a field of position: φ(x) and the blended closure
// of the skeleton sums (formulation §4, §3.6) at any point, not only at fluid particles. It is what
// the continuum reference needs to run with the particles' porosity instead of sharp zone faces
// (seepage-reference §9 V7, §12.7): the FE then sees the same 2h-wide transition bands, so that the
// difference between the two FE runs is the part of an ISPH–FE gap that comes from the smoothing.
// The sums are direct (every skeleton point within the support); the skeleton table is built and
// checked with them.
#include <vector>

#include "isph/neighbours/cell_index.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/porous/porous_state.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

template <int dim>
class SkeletonField {
 public:
  /// The skeleton points of `particles` with the kernel, medium and constants of `context`.
  SkeletonField(const StepContext<dim> &context, const ParticleSet<dim> &particles);

  /// φ, the dominant material and the blended c1, c2, a, b at x (by the sums of porous_state.hpp).
  PorousSample at(const Vec<dim> &x) const { return porous_sample(medium_, sum(x), nu_, g_); }

  /// The skeleton sums at x; with `grad_solid`, also ∇ of the solid sum.
  SkeletonSum sum(const Vec<dim> &x, Vec<dim> *grad_solid = nullptr) const;

  /// Calls f(material, V_s,j, r = x_j − x, |r|) for every skeleton point j within the support of x.
  template <typename F>
  void for_each_near(const Vec<dim> &x, F &&f) const {
    if (medium_.empty()) return;
    const double support = kernel_.support();
    cells_.for_each_near(grid_, x, [&](std::uint32_t j) {
      const Vec<dim> r = grid_.displacement(x, position_[j]);
      const double d = r.norm();
      if (d < support) f(material_[j], volume_[j], r, d);
    });
  }

  /// The skeleton points' bounding box (empty medium: a zero box).
  Box<dim> bounds() const;
  const std::vector<Vec<dim>> &positions() const { return position_; }
  int material(std::size_t j) const { return material_[j]; }
  double volume(std::size_t j) const { return volume_[j]; }

 private:
  WendlandQuintic<dim> kernel_;
  CellGrid<dim> grid_;
  PorousMedium medium_;
  double nu_, g_;
  std::vector<Vec<dim>> position_;
  std::vector<double> volume_;
  std::vector<int> material_;
  CellIndex<dim> cells_;
};

}  // namespace isph
