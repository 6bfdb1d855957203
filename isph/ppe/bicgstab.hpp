#pragma once
// Right-preconditioned BiCGSTAB (van der Vorst 1992) on the OpenMP threads, as hypre's
// (krylov/bicgstab.c) is organised: the residual it tests is b − A x itself, relative to ‖b‖, and
// a converged recursive residual is confirmed against the true one before it is accepted (else
// the method restarts from the true residual). The products A M⁻¹ v come with M⁻¹ v from the
// V-cycle's last sweep (krylov.hpp); the vector updates run by row blocks, with the inner products
// they need formed in the same pass and added in block order (row_blocks.hpp): deterministic for a
// given thread count.
#include <vector>

#include "isph/ppe/krylov.hpp"

namespace isph {

class Bicgstab final : public KrylovMethod {
 public:
  KrylovResult solve(const CsrMatrix &A, const double *b, double *x, const Preconditioner &M, double tolerance,
                     int max_iterations) override;

 private:
  std::vector<double> r_, r0_, p_, v_, q_, s_;
};

}  // namespace isph
