#pragma once
// Restarted GMRES (Saad & Schultz 1986), right-preconditioned, on the OpenMP threads. It needs one
// V-cycle per iteration where BiCGSTAB takes two, and minimises the true residual over the space
// it has built, so it reaches the tolerance in fewer V-cycles (docs/performance.md, "Stop 31").
// The preconditioned directions z_j = M⁻¹ u_j are kept, so the update x += Z y needs no extra
// V-cycle. The Arnoldi vector A z_j comes with z_j from the V-cycle's last sweep (krylov.hpp) and is
// orthogonalised once by classical Gram–Schmidt; the basis is kept unnormalised (its lengths
// carried as scalars), which saves a pass over each new vector. The residual is the
// Givens-rotated estimate, confirmed against the true one before a solve is accepted (else the
// method restarts from the true residual), which also bounds what a loss of orthogonality could
// cost: iterations, never a wrong answer.
#include <vector>

#include "isph/ppe/krylov.hpp"

namespace isph {

class Gmres final : public KrylovMethod {
 public:
  static constexpr int restart = 30;

  KrylovResult solve(const CsrMatrix &A, const double *b, double *x, const Preconditioner &M, double tolerance,
                     int max_iterations) override;

 private:
  std::vector<std::vector<double>> v_;  ///< the basis u_j = η_j v_j, unnormalised (restart + 1)
  std::vector<std::vector<double>> z_;  ///< M⁻¹ u_j (restart)
};

}  // namespace isph
