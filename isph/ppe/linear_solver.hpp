#pragma once
// The PPE's linear solver behind one interface, selected by name from the case
// (`isph.ppe.solver`, `isph.ppe.preconditioner`):
//   jacobi  — Eigen's CG or BiCGSTAB with a diagonal preconditioner (small systems, tests);
//   amg     — hypre BoomerAMG-preconditioned PCG, BiCGSTAB or GMRES. The AMG hierarchy is kept
//             across steps and rebuilt only when a row appears that it has never seen, when asked
//             (after a scheduled particle re-sort or a checkpoint) or when the iteration count
//             rises above `amg_rebuild_factor` times the count right after the last rebuild: the
//             set-up is most of the cost of a fresh AMG solve. Given the rows' global ids, it
//             follows rows that were renumbered or removed (particles through the outlet): the
//             solve runs in the hierarchy's row order (docs/performance.md). With BiCGSTAB or
//             GMRES (the default `cycle`) hypre only builds the hierarchy; the iterations and the
//             V-cycle run on the OpenMP threads (krylov.hpp, amg_vcycle.hpp).
// A solve that does not reach the tolerance is reported, never silently accepted.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "isph/ppe/csr_matrix.hpp"

namespace isph {

struct LinearSolveReport {
  int iterations = 0;
  double relative_residual = 0.0;  ///< ‖b − A x‖ / ‖b‖
  bool converged = false;
  bool preconditioner_rebuilt = false;
  double transfer_seconds = 0.0;  ///< handing the matrix and vectors to the solver library
  double setup_seconds = 0.0;     ///< preconditioner set-up (0 when the AMG hierarchy is reused)
  double solve_seconds = 0.0;  ///< Krylov iterations
};

struct LinearSolverSettings {
  std::string method;          ///< cg | bicgstab | gmres
  std::string preconditioner;  ///< amg | jacobi
  double tolerance = 1e-8;
  int max_iterations = 1000;
  double amg_rebuild_factor = 1.5;
  /// amg: how the matrix reaches hypre — `direct` fills its ParCSR arrays (diagonal first, as
  /// BoomerAMG's smoothers expect), `ij` goes through its IJ interface (the reference the direct
  /// fill is tested bit-identical against, and the benchmark's "before").
  std::string transfer = "direct";
  /// amg with bicgstab or gmres: `threaded` runs the Krylov method and the V-cycle on the OpenMP
  /// threads on the hierarchy BoomerAMG built (amg_vcycle.hpp, krylov.hpp); `hypre` runs hypre's
  /// own, on one core (Debian's hypre has no OpenMP).
  std::string cycle = "threaded";
};

/// What a solver carries from one solve to the next (the matrix its preconditioner was built
/// from), saved in checkpoints so a restarted run preconditions exactly as the uninterrupted one.
struct LinearSolverState {
  CsrMatrix setup_matrix;  ///< empty: nothing to restore
  std::vector<std::uint64_t> setup_row_ids;  ///< the global id of each of its rows (empty: none given)
  int iterations_after_rebuild = 1;
  bool rebuild_pending = true;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual LinearSolverState state() const { return {}; }
  virtual void restore(const LinearSolverState &) {}
  /// Solves A x = b; x holds the initial guess on entry. `row_ids`, if given, names each row by a
  /// global id (a particle's), so that a preconditioner can follow rows that were reordered.
  virtual LinearSolveReport solve(const CsrMatrix &A, const std::vector<double> &b, std::vector<double> &x,
                                  const std::vector<std::uint64_t> *row_ids = nullptr) = 0;
  /// The next solve rebuilds the preconditioner (the row order or structure changed).
  virtual void invalidate() {}
};

std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverSettings &settings);

}  // namespace isph
