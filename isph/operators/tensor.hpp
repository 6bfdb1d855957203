#pragma once
// Small symmetric tensors of the kernel sums (the GC matrix B_i, formulation §9.4).
#include <cmath>

#include <Eigen/Dense>

namespace isph {

template <int dim>
using Tensor = Eigen::Matrix<double, dim, dim>;

template <int dim>
inline double smallest_eigenvalue(const Tensor<dim> &B) {
  if constexpr (dim == 2) {
    const double mean = 0.5 * (B(0, 0) + B(1, 1));
    const double half_gap = std::sqrt(0.25 * (B(0, 0) - B(1, 1)) * (B(0, 0) - B(1, 1)) + B(0, 1) * B(0, 1));
    return mean - half_gap;
  } else {
    return Eigen::SelfAdjointEigenSolver<Tensor<dim>>(B, Eigen::EigenvaluesOnly).eigenvalues()(0);
  }
}

}  // namespace isph
