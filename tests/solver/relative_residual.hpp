#pragma once
// ‖b − A x‖ / ‖b‖ and A x, computed plainly: what the linear-solver tests hold a solver's report to.
#include <cmath>
#include <vector>

#include "isph/ppe/csr_matrix.hpp"

namespace isph::testing_support {

/// y = A x, computed plainly.
inline void multiply(const CsrMatrix &A, const double *x, double *y) {
  for (int i = 0; i < A.rows; ++i) {
    double s = 0;
    for (int k = A.row_offsets[i]; k < A.row_offsets[i + 1]; ++k) s += A.values[k] * x[A.columns[k]];
    y[i] = s;
  }
}

inline double relative_residual(const CsrMatrix &A, const std::vector<double> &b, const std::vector<double> &x) {
  std::vector<double> Ax(A.rows);
  multiply(A, x.data(), Ax.data());
  double r2 = 0, b2 = 0;
  for (int i = 0; i < A.rows; ++i) {
    r2 += (b[i] - Ax[i]) * (b[i] - Ax[i]);
    b2 += b[i] * b[i];
  }
  return std::sqrt(r2 / b2);
}

}  // namespace isph::testing_support
