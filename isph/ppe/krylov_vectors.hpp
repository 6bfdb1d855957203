#pragma once
// The vector operations both threaded Krylov methods (bicgstab.cpp, gmres.cpp) begin from: ‖b‖²
// and the true residual, by row blocks added in block order (row_blocks.hpp).
#include <algorithm>
#include <array>

#include "isph/ppe/row_blocks.hpp"
#include "isph/ppe/sparse_rows.hpp"

namespace isph::krylov_vectors {

/// ‖v‖² over n rows.
inline double squared_norm(int n, const double *v) {
  return row_blocks::sum_blocks<1>(n, [&](int begin, int end) {
    double s = 0.0;
    for (int i = begin; i < end; ++i) s += v[i] * v[i];
    return std::array<double, 1>{s};
  })[0];
}

/// r = b − A x; returns ‖r‖².
inline double residual(const SparseRows &A, const double *b, const double *x, double *r) {
  return row_blocks::sum_blocks<1>(A.rows, [&](int begin, int end) {
    double rr = 0.0;
    for (int i = begin; i < end; ++i) {
      r[i] = b[i] - row_dot(A, x, i);
      rr += r[i] * r[i];
    }
    return std::array<double, 1>{rr};
  })[0];
}

/// x = 0: the solution of a zero right-hand side.
inline void zero(int n, double *x) {
  row_blocks::for_each_block(n, [&](int begin, int end) { std::fill(x + begin, x + end, 0.0); });
}

}  // namespace isph::krylov_vectors
