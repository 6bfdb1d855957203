#pragma once
// The gradient correction L_i of the kernel sums (formulation §9.4): L_i = B_i⁻¹, or I where it does
// not apply. A value the kernel-sum loop inlines; the GC scheme (schemes/khayyer_gotoh_2011_gc.cpp)
// switches it on and sets its threshold — without it L = I.
#include "isph/operators/tensor.hpp"

namespace isph {

template <int dim>
struct GradientCorrection {
  /// B_i with a smaller determinant is treated as singular (formulation §9.4).
  static constexpr double min_determinant = 1e-3;

  bool enabled = false;
  double min_eigenvalue = 0.0;  ///< λ_min(B_i) below which L_i = I (free surface, splashes)

  Tensor<dim> operator()(const Tensor<dim> &B, double lambda_min) const {
    if (!enabled || lambda_min < min_eigenvalue || B.determinant() < min_determinant) return Tensor<dim>::Identity();
    return B.inverse();
  }
};

}  // namespace isph
