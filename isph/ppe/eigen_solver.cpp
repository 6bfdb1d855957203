// Eigen Krylov solvers with a Jacobi (diagonal) preconditioner, on the CSR arrays in place.
#include <chrono>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <unsupported/Eigen/IterativeSolvers>

#include "isph/ppe/linear_solver.hpp"

namespace isph {

std::unique_ptr<LinearSolver> make_hypre_solver(const LinearSolverSettings &settings);

namespace {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

template <typename Krylov>
class EigenJacobiSolver final : public LinearSolver {
 public:
  explicit EigenJacobiSolver(const LinearSolverSettings &s) : settings_(s) {}

  LinearSolveReport solve(const CsrMatrix &A, const std::vector<double> &b, std::vector<double> &x,
                          const std::vector<std::uint64_t> *) override {
    LinearSolveReport report;
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::Map<const RowMatrix> matrix(A.rows, A.rows, A.nonzeros(), A.row_offsets.data(), A.columns.data(),
                                             A.values.data());
    Krylov krylov;
    krylov.setTolerance(settings_.tolerance);
    krylov.setMaxIterations(settings_.max_iterations);
    krylov.compute(matrix);
    const auto t1 = std::chrono::steady_clock::now();
    const Eigen::Map<const Eigen::VectorXd> rhs(b.data(), A.rows);
    Eigen::Map<Eigen::VectorXd> solution(x.data(), A.rows);
    solution = krylov.solveWithGuess(rhs, Eigen::VectorXd(solution));
    const auto t2 = std::chrono::steady_clock::now();
    report.iterations = static_cast<int>(krylov.iterations());
    const double norm_b = rhs.norm();
    report.relative_residual = norm_b > 0 ? (rhs - matrix * solution).norm() / norm_b : (matrix * solution).norm();
    report.converged = report.relative_residual <= settings_.tolerance * (1.0 + 1e-6) || norm_b == 0.0;
    report.preconditioner_rebuilt = true;
    report.setup_seconds = std::chrono::duration<double>(t1 - t0).count();
    report.solve_seconds = std::chrono::duration<double>(t2 - t1).count();
    return report;
  }

 private:
  LinearSolverSettings settings_;
};

using JacobiCg = Eigen::ConjugateGradient<RowMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>>;
using JacobiBicgstab = Eigen::BiCGSTAB<RowMatrix, Eigen::DiagonalPreconditioner<double>>;
using JacobiGmres = Eigen::GMRES<RowMatrix, Eigen::DiagonalPreconditioner<double>>;

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverSettings &settings) {
  if (settings.preconditioner == "amg") return make_hypre_solver(settings);
  if (settings.method == "cg") return std::make_unique<EigenJacobiSolver<JacobiCg>>(settings);
  if (settings.method == "gmres") return std::make_unique<EigenJacobiSolver<JacobiGmres>>(settings);
  return std::make_unique<EigenJacobiSolver<JacobiBicgstab>>(settings);
}

}  // namespace isph
