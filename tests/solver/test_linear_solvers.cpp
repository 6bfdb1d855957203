// The PPE linear solvers on a 2-D Poisson matrix (5-point, Dirichlet): every backend reaches the
// tolerance, the AMG hierarchy is reused and rebuilt as documented (it follows rows named by
// global ids through a permutation and through removals), and a solver restored from its saved
// state gives the same iterates bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "isph/ppe/linear_solver.hpp"
#include "tests/solver/relative_residual.hpp"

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

using testing_support::relative_residual;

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
    s.cycle = "hypre";  // hypre's own iterations on the matrix handed over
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

namespace isph {
namespace {

/// The rows `keep` of A (in that order) with their columns among them: a re-sort (a permutation)
/// or particles gone (fewer rows), as the PPE sees them.
CsrMatrix rows_of(const CsrMatrix &A, const std::vector<int> &keep) {
  std::vector<int> new_index(A.rows, -1);
  for (std::size_t k = 0; k < keep.size(); ++k) new_index[keep[k]] = static_cast<int>(k);
  CsrMatrix B;
  B.rows = static_cast<int>(keep.size());
  B.row_offsets.push_back(0);
  for (const int r : keep) {
    std::vector<std::pair<int, double>> row;
    for (int e = A.row_offsets[r]; e < A.row_offsets[r + 1]; ++e)
      if (new_index[A.columns[e]] >= 0) row.emplace_back(new_index[A.columns[e]], A.values[e]);
    std::sort(row.begin(), row.end());
    for (const auto &[c, v] : row) B.columns.push_back(c), B.values.push_back(v);
    B.row_offsets.push_back(static_cast<int>(B.columns.size()));
  }
  return B;
}

template <typename T>
std::vector<T> pick(const std::vector<T> &v, const std::vector<int> &keep) {
  std::vector<T> out;
  for (const int k : keep) out.push_back(v[k]);
  return out;
}

struct Numbered {
  CsrMatrix A, B;  ///< the set-up matrix and a later one (same rows, slightly different values)
  std::vector<double> b;
  std::vector<std::uint64_t> ids;
  std::vector<int> shuffled;  ///< a re-sort of the rows
};

Numbered numbered_system() {
  Numbered s{convection_diffusion(30, 0.3), convection_diffusion(30, 0.33), {}, {}, {}};
  for (int i = 0; i < s.A.rows; ++i) {
    s.b.push_back(std::cos(0.07 * i) + 0.5);
    s.ids.push_back(1000 + 7 * static_cast<std::uint64_t>(i));
  }
  s.shuffled.resize(s.A.rows);
  std::iota(s.shuffled.begin(), s.shuffled.end(), 0);
  std::shuffle(s.shuffled.begin(), s.shuffled.end(), std::mt19937(42));
  return s;
}

// A re-sort renumbers the rows; given their ids, the solver keeps the hierarchy and iterates on
// the same system in the hierarchy's order: the same iterations as an unpermuted solve and the
// same solution to round-off (the entries of a row are summed in another order).
TEST(HypreAmg, FollowsRowsThroughAPermutation) {
  const Numbered s = numbered_system();
  LinearSolverSettings settings{"bicgstab", "amg", 1e-10, 200, 1.5};
  auto unpermuted = make_linear_solver(settings), permuted = make_linear_solver(settings);
  std::vector<double> x(s.A.rows, 0.0), y(s.A.rows, 0.0);
  ASSERT_TRUE(unpermuted->solve(s.A, s.b, x, &s.ids).preconditioner_rebuilt);
  ASSERT_TRUE(permuted->solve(s.A, s.b, y, &s.ids).preconditioner_rebuilt);

  std::fill(x.begin(), x.end(), 0.0);
  const LinearSolveReport r1 = unpermuted->solve(s.B, s.b, x, &s.ids);
  const CsrMatrix PB = rows_of(s.B, s.shuffled);
  const std::vector<double> Pb = pick(s.b, s.shuffled);
  const std::vector<std::uint64_t> Pids = pick(s.ids, s.shuffled);
  std::vector<double> Py(s.A.rows, 0.0);
  const LinearSolveReport r2 = permuted->solve(PB, Pb, Py, &Pids);
  EXPECT_FALSE(r2.preconditioner_rebuilt);
  EXPECT_TRUE(r2.converged);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_LE(relative_residual(PB, Pb, Py), 1.01e-10);
  double largest = 0.0, difference = 0.0;
  for (int k = 0; k < s.A.rows; ++k) {
    largest = std::max(largest, std::abs(x[s.shuffled[k]]));
    difference = std::max(difference, std::abs(Py[k] - x[s.shuffled[k]]));
  }
  EXPECT_LE(difference, 1e-12 * largest);  // round-off of ~10 iterations on a 900-row system
}

// Rows that have gone (particles through the outlet) stay in the hierarchy as decoupled identity
// rows; a row it has never seen (a particle through the inlet) forces a rebuild.
TEST(HypreAmg, KeepsTheHierarchyWhenRowsGoAndRebuildsForANewOne) {
  const Numbered s = numbered_system();
  LinearSolverSettings settings{"bicgstab", "amg", 1e-10, 200, 1.5};
  auto solver = make_linear_solver(settings);
  std::vector<double> x(s.A.rows, 0.0);
  ASSERT_TRUE(solver->solve(s.A, s.b, x, &s.ids).preconditioner_rebuilt);

  std::vector<int> fewer(s.shuffled.begin() + 5, s.shuffled.end());  // five rows gone, the rest re-sorted
  const CsrMatrix C = rows_of(s.B, fewer);
  const std::vector<double> c = pick(s.b, fewer);
  const std::vector<std::uint64_t> ids = pick(s.ids, fewer);
  std::vector<double> y(C.rows, 0.0);
  const LinearSolveReport kept = solver->solve(C, c, y, &ids);
  EXPECT_FALSE(kept.preconditioner_rebuilt);
  EXPECT_TRUE(kept.converged);
  EXPECT_LE(relative_residual(C, c, y), 1.01e-10);

  std::vector<std::uint64_t> renamed = ids;
  renamed.back() = 5;  // an id the hierarchy has never seen
  std::fill(y.begin(), y.end(), 0.0);
  const LinearSolveReport rebuilt = solver->solve(C, c, y, &renamed);
  EXPECT_TRUE(rebuilt.preconditioner_rebuilt);
  EXPECT_TRUE(rebuilt.converged);
}

// The hand-over in the hierarchy's order, filled directly and through IJ: bit-identical too,
// with rows renumbered and rows gone.
TEST(HypreAmg, RowsInTheHierarchysOrderSolveBitIdenticallyThroughIj) {
  const Numbered s = numbered_system();
  LinearSolverSettings settings{"bicgstab", "amg", 1e-9, 200, 1.5};
  settings.cycle = "hypre";  // hypre's own iterations on the matrix handed over
  settings.transfer = "ij";
  auto via_ij = make_linear_solver(settings);
  settings.transfer = "direct";
  auto direct = make_linear_solver(settings);
  std::vector<double> x1(s.A.rows, 0.0), x2(s.A.rows, 0.0);
  via_ij->solve(s.A, s.b, x1, &s.ids);
  direct->solve(s.A, s.b, x2, &s.ids);
  const std::vector<int> fewer(s.shuffled.begin() + 3, s.shuffled.end());
  const CsrMatrix C = rows_of(s.B, fewer);
  const std::vector<double> c = pick(s.b, fewer);
  const std::vector<std::uint64_t> ids = pick(s.ids, fewer);
  std::vector<double> y1(C.rows, 0.0), y2(C.rows, 0.0);
  const LinearSolveReport r1 = via_ij->solve(C, c, y1, &ids), r2 = direct->solve(C, c, y2, &ids);
  EXPECT_FALSE(r1.preconditioner_rebuilt);
  EXPECT_TRUE(r1.converged);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(y1, y2);
}

// The saved state carries the ids, so a restored solver maps a re-sorted system as the original does.
TEST(HypreAmg, RestoredStateFollowsRowsBitIdentically) {
  const Numbered s = numbered_system();
  LinearSolverSettings settings{"bicgstab", "amg", 1e-9, 200, 1.5};
  auto first = make_linear_solver(settings);
  std::vector<double> x(s.A.rows, 0.0);
  first->solve(s.A, s.b, x, &s.ids);
  const LinearSolverState saved = first->state();
  EXPECT_EQ(saved.setup_row_ids, s.ids);
  const CsrMatrix PB = rows_of(s.B, s.shuffled);
  const std::vector<double> Pb = pick(s.b, s.shuffled);
  const std::vector<std::uint64_t> Pids = pick(s.ids, s.shuffled);
  std::vector<double> x1(s.A.rows, 0.0), x2(s.A.rows, 0.0);
  const LinearSolveReport r1 = first->solve(PB, Pb, x1, &Pids);
  auto second = make_linear_solver(settings);
  second->restore(saved);
  const LinearSolveReport r2 = second->solve(PB, Pb, x2, &Pids);
  EXPECT_FALSE(r1.preconditioner_rebuilt);
  EXPECT_FALSE(r2.preconditioner_rebuilt);
  EXPECT_EQ(x1, x2);
}

}  // namespace
}  // namespace isph
