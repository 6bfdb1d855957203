#pragma once
// The fixed skeleton's sums as functions of position, tabulated once (issue 13; docs/performance.md
// "Fixed-skeleton fields"). The skeleton never moves, so the per-material sums
//
//   S_m(x) = Σ_{j ∈ m} φ_p,j V_s,j W(|x − x_j|)
//
// behind φ, Dφ/Dt and the closure blend of porous_state.hpp are fixed fields. They are stored on
// a background grid of spacing Δ = h / nodes_per_h with their exact derivatives ∂x S_m, ∂y S_m,
// ∂xy S_m (the kernel's W' and W'' at each node) and read back by bicubic Hermite interpolation,
// whose error is O(Δ⁴) where the sum is smooth and O(Δ³) next to a skeleton point (Wendland's W has
// a |r|³ term at r = 0). Everything else follows from the shares without loss: the solid sum is
// Σ_m S_m, the grain sum Σ_m d50_m S_m, and ∇S the gradient of the interpolant.
//
// Outside the skeleton's support the table holds exact zeros and shares below 1e-6 Γ_s read as zero,
// so clear water reads φ = 1 exactly.
// The build checks itself against the direct sums at points scattered around the skeleton points
// (where the |r|³ error lives) and halves Δ until the largest |Δφ| is below `phi_tolerance`.
#include <array>
#include <cstdint>
#include <vector>

#include "isph/particles/particle_set.hpp"
#include "isph/porous/porous_state.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

template <int dim>
class SkeletonField;

template <int dim>
class SkeletonTable {
  static_assert(dim == 2, "the skeleton table is bicubic (2-D); 3-D needs the tricubic form");

 public:
  /// The bound the build guarantees on |φ_table − φ_direct| (issue 4: a 1e-5 ripple of φ shows).
  static constexpr double phi_tolerance = 1e-5;
  static constexpr int default_nodes_per_h = 16;

  struct Accuracy {
    double spacing = 0.0;         ///< Δ [m]
    std::size_t nodes = 0;        ///< grid nodes held
    std::size_t bytes = 0;        ///< their storage
    std::size_t samples = 0;      ///< points the build checked against the direct sums
    double max_phi_error = 0.0;   ///< largest |φ_table − φ_direct| at them
    double max_rate_error = 0.0;  ///< largest |∇S_table − ∇S_direct| h / Γ_s at them
  };

  SkeletonTable() = default;
  /// Tabulates the skeleton points of `particles` (their kind, material, volume and position) at
  /// Δ = h / nodes_per_h, halving Δ up to `max_refinements` times until the check passes.
  SkeletonTable(const StepContext<dim> &context, const ParticleSet<dim> &particles,
                int nodes_per_h = default_nodes_per_h, int max_refinements = 2);

  bool empty() const { return fields_ == 0; }
  const Accuracy &accuracy() const { return accuracy_; }

  /// The sums at x (the solid, grain and per-material sums of porous_state.hpp) and ∇ of the solid sum.
  void sample(const Vec<dim> &x, SkeletonSum &sum, Vec<dim> &grad_solid) const;

 private:
  void tabulate(const StepContext<dim> &context, const SkeletonField<dim> &field, double spacing);
  Accuracy check(const StepContext<dim> &context, const SkeletonField<dim> &field) const;

  // The grid: nodes origin_ + (i, j) Δ, i < n_[0], j < n_[1]; a periodic direction holds exactly one
  // period (index modulo n, the step adjusted to divide it), the others the skeleton's box grown by
  // the support and one cell.
  Vec<dim> origin_ = Vec<dim>::Zero();
  double spacing_ = 0.0;
  std::array<double, dim> step_{};
  std::array<long, dim> n_{};
  std::array<bool, dim> periodic_{};
  // Per node and material: S, Δ ∂x S, Δ ∂y S, Δ² ∂xy S (single precision: 6e-8 of Γ_s, far below
  // the tolerance, and half the memory traffic).
  std::vector<float> data_;
  int fields_ = 0;  ///< materials
  double zero_below_ = 0.0;
  std::vector<double> d50_;
  Accuracy accuracy_;
};

}  // namespace isph
