// The PPE linear solvers on a 2-D Poisson matrix (5-point, Dirichlet): every backend reaches the
// tolerance, the AMG hierarchy is reused and rebuilt as documented, and a solver restored from
// its saved state gives the same iterates bit for bit.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "isph/ppe/linear_solver.hpp"

namespace isph {
namespace {

CsrMatrix poisson(int n, double shift = 0.0) {
  CsrMatrix A;
  A.rows = n * n;
  A.row_offsets.push_back(0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int r = i * n + j;
      auto add = [&](int c, double v) {
        A.columns.push_back(c);
        A.values.push_back(v);
      };
      if (i > 0) add(r - n, -1.0);
      if (j > 0) add(r - 1, -1.0);
      add(r, 4.0 + shift);
      if (j < n - 1) add(r + 1, -1.0);
      if (i < n - 1) add(r + n, -1.0);
      A.row_offsets.push_back(static_cast<int>(A.columns.size()));
    }
  return A;
}

double relative_residual(const CsrMatrix &A, const std::vector<double> &b, const std::vector<double> &x) {
  double r2 = 0, b2 = 0;
  for (int i = 0; i < A.rows; ++i) {
    double s = 0;
    for (int k = A.row_offsets[i]; k < A.row_offsets[i + 1]; ++k) s += A.values[k] * x[A.columns[k]];
    r2 += (b[i] - s) * (b[i] - s);
    b2 += b[i] * b[i];
  }
  return std::sqrt(r2 / b2);
}

class EveryBackend : public testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(EveryBackend, ReachesTheTolerance) {
  LinearSolverSettings s;
  s.method = GetParam().first;
  s.preconditioner = GetParam().second;
  s.tolerance = 1e-10;
  s.max_iterations = 2000;
  const CsrMatrix A = poisson(40);
  std::vector<double> b(A.rows, 1.0), x(A.rows, 0.0);
  const LinearSolveReport r = make_linear_solver(s)->solve(A, b, x);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(relative_residual(A, b, x), 1.01e-10);
  EXPECT_NEAR(r.relative_residual, relative_residual(A, b, x), 1e-11);
  if (s.preconditioner == "amg") {
    EXPECT_LT(r.iterations, 20);
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, EveryBackend,
                         testing::Values(std::make_pair("cg", "jacobi"), std::make_pair("bicgstab", "jacobi"),
                                         std::make_pair("gmres", "jacobi"), std::make_pair("cg", "amg"),
                                         std::make_pair("bicgstab", "amg"), std::make_pair("gmres", "amg")));

TEST(HypreAmg, ReusesTheHierarchyAndRebuildsWhenAsked) {
  LinearSolverSettings s{"cg", "amg", 1e-8, 200, 1.5};
  auto solver = make_linear_solver(s);
  const CsrMatrix A = poisson(30), B = poisson(30, 0.01);
  std::vector<double> b(A.rows, 1.0), x(A.rows, 0.0);
  EXPECT_TRUE(solver->solve(A, b, x).preconditioner_rebuilt);
  std::fill(x.begin(), x.end(), 0.0);
  const LinearSolveReport reused = solver->solve(B, b, x);  // same size, similar matrix: reuse
  EXPECT_FALSE(reused.preconditioner_rebuilt);
  EXPECT_TRUE(reused.converged);
  EXPECT_LE(relative_residual(B, b, x), 1.01e-8);
  solver->invalidate();
  EXPECT_TRUE(solver->solve(B, b, x).preconditioner_rebuilt);
  const CsrMatrix C = poisson(31);
  std::vector<double> c(C.rows, 1.0), y(C.rows, 0.0);
  EXPECT_TRUE(solver->solve(C, c, y).preconditioner_rebuilt);  // size changed
}

TEST(HypreAmg, RestoredStateGivesBitIdenticalSolves) {
  LinearSolverSettings s{"bicgstab", "amg", 1e-9, 200, 1.5};
  const CsrMatrix A = poisson(25), B = poisson(25, 0.05);
  std::vector<double> b(A.rows);
  for (int i = 0; i < A.rows; ++i) b[i] = std::sin(0.1 * i);
  auto first = make_linear_solver(s);
  std::vector<double> x(A.rows, 0.0);
  first->solve(A, b, x);
  const LinearSolverState saved = first->state();
  std::vector<double> x1(A.rows, 0.0), x2(A.rows, 0.0);
  first->solve(B, b, x1);
  auto second = make_linear_solver(s);
  second->restore(saved);
  second->solve(B, b, x2);
  EXPECT_EQ(x1, x2);
}

/// A 5-point convection–diffusion matrix: not symmetric, the diagonal in the middle of each row.
CsrMatrix convection_diffusion(int n, double peclet) {
  CsrMatrix A = poisson(n);
  for (int r = 0; r < A.rows; ++r)
    for (int k = A.row_offsets[r]; k < A.row_offsets[r + 1]; ++k) {
      const int c = A.columns[k];
      if (c == r - 1 || c == r - n) A.values[k] -= peclet;
      if (c == r + 1 || c == r + n) A.values[k] += peclet;
    }
  return A;
}

// The ParCSR arrays filled directly (the default) against hypre's own IJ assembly: the same
// iterations and the same solution bit for bit, for a fresh hierarchy and a reused one.
TEST(HypreAmg, DirectParCsrFillSolvesBitIdenticallyToTheIjInterface) {
  for (const std::string method : {"cg", "bicgstab", "gmres"}) {
    const bool symmetric = method == "cg";
    const CsrMatrix A = symmetric ? poisson(30) : convection_diffusion(30, 0.3);
    const CsrMatrix B = symmetric ? poisson(30, 0.02) : convection_diffusion(30, 0.35);
    std::vector<double> b(A.rows);
    for (int i = 0; i < A.rows; ++i) b[i] = std::cos(0.07 * i) + 0.5;
    LinearSolverSettings s{method, "amg", 1e-9, 200, 1.5};
    s.transfer = "ij";
    auto via_ij = make_linear_solver(s);
    s.transfer = "direct";
    auto direct = make_linear_solver(s);
    for (const CsrMatrix *M : {&A, &B}) {
      std::vector<double> x1(A.rows, 0.0), x2(A.rows, 0.0);
      const LinearSolveReport r1 = via_ij->solve(*M, b, x1), r2 = direct->solve(*M, b, x2);
      EXPECT_TRUE(r1.converged) << method;
      EXPECT_EQ(r1.iterations, r2.iterations) << method;
      EXPECT_EQ(r1.preconditioner_rebuilt, r2.preconditioner_rebuilt) << method;
      EXPECT_EQ(x1, x2) << method;
    }
  }
}

}  // namespace
}  // namespace isph
