#pragma once
// The rows of a sparse matrix in CSR arrays that someone else owns (hypre's hierarchy, or a
// CsrMatrix): what the threaded V-cycle and BiCGSTAB read.
#include "isph/ppe/csr_matrix.hpp"

namespace isph {

struct SparseRows {
  int rows = 0;
  const int *offsets = nullptr;  ///< rows + 1
  const int *columns = nullptr;
  const double *values = nullptr;

  static SparseRows of(const CsrMatrix &A) { return {A.rows, A.row_offsets.data(), A.columns.data(), A.values.data()}; }
};

/// Row i of M times x.
inline double row_dot(const SparseRows &M, const double *x, int i) {
  double s = 0.0;
  for (int e = M.offsets[i]; e < M.offsets[i + 1]; ++e) s += M.values[e] * x[M.columns[e]];
  return s;
}

}  // namespace isph
