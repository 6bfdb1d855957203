#pragma once
// The Krylov methods that run on the OpenMP threads around the threaded V-cycle (bicgstab.hpp,
// gmres.hpp), chosen by the case's `isph.ppe.solver`. Both are right-preconditioned, so the
// residual they test is b − A x itself, relative to ‖b‖; both confirm a converged estimate against
// the true residual before accepting it; both form their sums by row blocks added in block order
// (row_blocks.hpp): deterministic for a given thread count.
#include <functional>
#include <memory>
#include <string>

#include "isph/ppe/csr_matrix.hpp"

namespace isph {

struct KrylovResult {
  int iterations = 0;              ///< BiCGSTAB: whole iterations (two V-cycles each); GMRES: V-cycles
  double relative_residual = 0.0;  ///< ‖b − A x‖ / ‖b‖, of the x returned
  bool converged = false;
};

class KrylovMethod {
 public:
  /// z = M⁻¹ v (z is overwritten) and Az = A z with the matrix being solved: the V-cycle forms the
  /// product from its last sweep for about half the work of a separate one (amg_vcycle.hpp).
  using Preconditioner = std::function<void(const double *v, double *z, double *Az)>;

  virtual ~KrylovMethod() = default;
  /// Solves A x = b to ‖b − A x‖ ≤ tolerance ‖b‖; x holds the initial guess on entry.
  virtual KrylovResult solve(const CsrMatrix &A, const double *b, double *x, const Preconditioner &M,
                             double tolerance, int max_iterations) = 0;
};

/// `bicgstab` or `gmres` (restarted every 30 iterations); nullptr for any other name.
std::unique_ptr<KrylovMethod> make_krylov_method(const std::string &name);

}  // namespace isph
