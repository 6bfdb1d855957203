// The threaded V-cycle, BiCGSTAB and GMRES (amg_vcycle.hpp, bicgstab.hpp, gmres.hpp) against
// hypre's own: on one thread the cycle is hypre's to round-off and each method takes hypre's
// iterations; on two, each thread's block of rows reads the other's values from before the sweep
// (hybrid Gauss–Seidel), which costs no iterations, and repeated solves are bit-identical.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "isph/ppe/amg_vcycle.hpp"
#include "isph/ppe/boomeramg.hpp"
#include "isph/ppe/gmres.hpp"
#include "isph/ppe/linear_solver.hpp"
#include "isph/ppe/row_blocks.hpp"
#include "tests/solver/relative_residual.hpp"

namespace isph {
namespace {

/// A 2-D nine-point convection–diffusion matrix on an n × n grid with Dirichlet rows on its
/// boundary: not symmetric, about the PPE's row length and row order (cells of a lattice).
CsrMatrix nine_point(int n, double peclet) {
  CsrMatrix A;
  A.rows = n * n;
  A.row_offsets.push_back(0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          const int a = i + di, b = j + dj;
          if (a < 0 || a >= n || b < 0 || b >= n) continue;
          double v = (di == 0 && dj == 0) ? 8.0 + 0.5 : -1.0;
          if (!(di == 0 && dj == 0)) v += peclet * (di + dj);
          A.columns.push_back(a * n + b);
          A.values.push_back(v);
        }
      A.row_offsets.push_back(static_cast<int>(A.columns.size()));
    }
  return A;
}

std::vector<double> smooth_field(int rows) {
  std::vector<double> f(rows);
  for (int i = 0; i < rows; ++i) f[i] = std::sin(0.013 * i) + 0.3 * std::cos(0.0021 * i * i);
  return f;
}

double max_abs(const std::vector<double> &v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

class OneThread : public testing::Test {
 protected:
  void SetUp() override {
    threads_ = omp_get_max_threads();
    omp_set_num_threads(1);
  }
  void TearDown() override { omp_set_num_threads(threads_); }
  int threads_ = 1;
};

// The whole cycle — forward Gauss–Seidel down, the coarsest level, interpolation, backward
// Gauss–Seidel up — applied to one right-hand side: hypre's and ours agree to a few units of
// round-off (1e-13 of the largest entry; a different smoother, ordering or coarsest-level
// treatment differs by 1e-9 to 1e-2). Both ways BoomerAMG ends a hierarchy are covered: an
// elimination on a level of at most 9 rows, and a Gauss–Seidel sweep on a larger one where the
// coarsening stopped (no strong connections left: the symmetric matrix here).
TEST_F(OneThread, TheCycleIsBoomerAmgsToRoundOff) {
  bool eliminated = false, relaxed = false;
  for (const double peclet : {0.0, 0.2})
    for (const int n : {50, 80}) {
      const CsrMatrix A = nine_point(n, peclet);
      const std::vector<double> f = smooth_field(A.rows);
      const BoomerAmg boomeramg(A);
      const AmgHierarchy h = boomeramg.hierarchy();
      (h.coarsest_sweeps == 0 ? eliminated : relaxed) = true;
      AmgVCycle cycle;
      cycle.rebuild(h);
      ASSERT_GE(cycle.levels(), 4);
      std::vector<double> ours(A.rows, 1.0);  // overwritten: the cycle starts from 0
      cycle.use_fine(A);
      cycle.apply(f.data(), ours.data());
      const std::vector<double> theirs = boomeramg.cycle(f);
      double difference = 0.0;
      for (int i = 0; i < A.rows; ++i) difference = std::max(difference, std::abs(ours[i] - theirs[i]));
      EXPECT_LE(difference, 1e-13 * max_abs(theirs)) << "n = " << n << ", Péclet " << peclet;
    }
  EXPECT_TRUE(eliminated);
  EXPECT_TRUE(relaxed);
}

LinearSolverSettings amg(const std::string &method, const std::string &cycle) {
  LinearSolverSettings s{method, "amg", 1e-10, 200, 1.5};
  s.cycle = cycle;
  return s;
}

LinearSolverSettings bicgstab_amg(const std::string &cycle) { return amg("bicgstab", cycle); }

const std::vector<std::string> threaded_methods{"bicgstab", "gmres"};

// Through the solver: the same iterations as hypre's BiCGSTAB or GMRES (restarted every 30) with
// its cycle, and the same solution to far below what the tolerance allows (1e-9 of the largest
// entry where 1e-10 relative residual leaves room for ~1e-8).
TEST_F(OneThread, SolvesAsHypresKrylovMethodsDo) {
  const CsrMatrix A = nine_point(80, 0.2);
  const std::vector<double> b = smooth_field(A.rows);
  for (const std::string &method : threaded_methods) {
    std::vector<double> x_ours(A.rows, 0.0), x_hypre(A.rows, 0.0);
    const LinearSolveReport ours = make_linear_solver(amg(method, "threaded"))->solve(A, b, x_ours);
    const LinearSolveReport theirs = make_linear_solver(amg(method, "hypre"))->solve(A, b, x_hypre);
    ASSERT_TRUE(ours.converged) << method;
    ASSERT_TRUE(theirs.converged) << method;
    EXPECT_EQ(ours.iterations, theirs.iterations) << method;
    double difference = 0.0;
    for (int i = 0; i < A.rows; ++i) difference = std::max(difference, std::abs(x_ours[i] - x_hypre[i]));
    EXPECT_LE(difference, 1e-9 * max_abs(x_hypre)) << method;
  }
}

// GMRES through its restarts: without a preconditioner the nine-point system takes well over 30
// iterations, so the basis is rebuilt from the true residual several times; the solve converges
// and reports the residual of the x it returns. From the exact solution it takes no iteration.
TEST_F(OneThread, GmresConvergesThroughRestarts) {
  const CsrMatrix A = nine_point(40, 0.2);
  const std::vector<double> b = smooth_field(A.rows);
  const KrylovMethod::Preconditioner identity = [&](const double *v, double *z, double *Az) {
    std::copy(v, v + A.rows, z);
    testing_support::multiply(A, z, Az);
  };
  Gmres gmres;
  std::vector<double> x(A.rows, 0.0);
  const KrylovResult r = gmres.solve(A, b.data(), x.data(), identity, 1e-10, 2000);
  ASSERT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 2 * Gmres::restart);
  const double true_residual = testing_support::relative_residual(A, b, x);
  EXPECT_LE(true_residual, 1e-10);
  EXPECT_NEAR(r.relative_residual, true_residual, 1e-3 * true_residual);
  std::vector<double> y = x;
  const KrylovResult again = gmres.solve(A, b.data(), y.data(), identity, 1e-10, 2000);
  EXPECT_TRUE(again.converged);
  EXPECT_EQ(again.iterations, 0);
}

// On two threads (rows above row_blocks::parallel_rows): converged, at most one iteration more
// than on one thread, the same solution within what the tolerance allows, and a second solve from
// the same start bit-identical to the first.
TEST(ThreadedAmg, TwoThreadsConvergeDeterministically) {
  const int threads = omp_get_max_threads();
  const CsrMatrix A = nine_point(120, 0.2);
  const std::vector<double> b = smooth_field(A.rows);
  for (const std::string &method : threaded_methods) {
    omp_set_num_threads(1);
    std::vector<double> x1(A.rows, 0.0);
    const LinearSolveReport one = make_linear_solver(amg(method, "threaded"))->solve(A, b, x1);
    omp_set_num_threads(2);
    int team = 0;
#pragma omp parallel
#pragma omp single
    team = omp_get_num_threads();
    std::vector<double> x2(A.rows, 0.0), x3(A.rows, 0.0);
    auto solver = make_linear_solver(amg(method, "threaded"));
    const LinearSolveReport two = solver->solve(A, b, x2);
    solver->invalidate();
    const LinearSolveReport again = solver->solve(A, b, x3);
    omp_set_num_threads(threads);
    ASSERT_EQ(team, 2) << "the runtime did not grant two threads";
    ASSERT_TRUE(one.converged) << method;
    ASSERT_TRUE(two.converged) << method;
    // BiCGSTAB counts whole iterations (two cycles), GMRES cycles: one BiCGSTAB iteration either way.
    EXPECT_LE(two.iterations, one.iterations + (method == "gmres" ? 2 : 1)) << method;
    EXPECT_EQ(two.iterations, again.iterations) << method;
    EXPECT_EQ(x2, x3) << method;
    double difference = 0.0;
    for (int i = 0; i < A.rows; ++i) difference = std::max(difference, std::abs(x2[i] - x1[i]));
    EXPECT_LE(difference, 1e-8 * max_abs(x1)) << method;
  }
}

/// The cycle written out plainly, for `blocks` blocks on levels of at least `parallel_rows` rows:
/// each block's forward sweep from 0 takes the other blocks' values as 0, its backward sweep takes
/// them from before the sweep (hybrid Gauss–Seidel); the coarsest level by LU or by its sweeps.
std::vector<double> hybrid_cycle(const CsrMatrix &fine, const AmgHierarchy &h, const std::vector<double> &f0,
                                 int blocks) {
  const std::size_t L = h.operators.size();
  std::vector<SparseRows> A(h.operators);
  A[0] = SparseRows::of(fine);
  std::vector<std::vector<double>> f(L), u(L);
  f[0] = f0;
  auto blocks_of = [&](int n) { return n < row_blocks::parallel_rows ? 1 : blocks; };
  auto sweep = [&](const SparseRows &M, const std::vector<double> &b, std::vector<double> &x, bool forward) {
    const std::vector<double> before = x;
    const int n = M.rows, B = blocks_of(n);
    for (int t = 0; t < B; ++t) {
      const int begin = row_blocks::block_begin(n, t, B), end = row_blocks::block_begin(n, t + 1, B);
      for (int k = 0; k < end - begin; ++k) {
        const int i = forward ? begin + k : end - 1 - k;
        double s = b[i], diagonal = 0.0;
        for (int e = M.offsets[i]; e < M.offsets[i + 1]; ++e) {
          const int j = M.columns[e];
          if (j == i) diagonal = M.values[e];
          else s -= M.values[e] * (j >= begin && j < end ? x[j] : before[j]);
        }
        x[i] = s / diagonal;
      }
    }
  };
  for (std::size_t l = 0; l + 1 < L; ++l) {
    u[l].assign(A[l].rows, 0.0);
    sweep(A[l], f[l], u[l], true);
    std::vector<double> r(A[l].rows);
    for (int i = 0; i < A[l].rows; ++i) r[i] = f[l][i] - row_dot(A[l], u[l].data(), i);
    f[l + 1].assign(A[l + 1].rows, 0.0);
    const SparseRows &P = h.interpolations[l];
    for (int i = 0; i < P.rows; ++i)
      for (int e = P.offsets[i]; e < P.offsets[i + 1]; ++e) f[l + 1][P.columns[e]] += P.values[e] * r[i];
  }
  const SparseRows &C = A[L - 1];
  if (h.coarsest_sweeps > 0) {
    u[L - 1].assign(C.rows, 0.0);
    for (int k = 0; k < h.coarsest_sweeps; ++k) sweep(C, f[L - 1], u[L - 1], true);
  } else {
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(C.rows, C.rows);
    for (int r = 0; r < C.rows; ++r)
      for (int e = C.offsets[r]; e < C.offsets[r + 1]; ++e) dense(r, C.columns[e]) += C.values[e];
    const Eigen::Map<const Eigen::VectorXd> coarse_f(f[L - 1].data(), C.rows);
    const Eigen::VectorXd coarse = dense.partialPivLu().solve(coarse_f);
    u[L - 1].assign(coarse.data(), coarse.data() + C.rows);
  }
  for (int l = static_cast<int>(L) - 2; l >= 0; --l) {
    for (int i = 0; i < A[l].rows; ++i) u[l][i] += row_dot(h.interpolations[l], u[l + 1].data(), i);
    sweep(A[l], f[l], u[l], false);
  }
  return u[0];
}

// On two threads the cycle is the plain hybrid cycle above to round-off, though its forward sweeps
// read only each row's lower part within its block, the residual after them only the columns after
// the diagonal (the rest the sweep has just solved for), and it multiplies by the diagonal's
// reciprocal. The entries agree to a few units of round-off (measured: 5.5e-16 of the largest); a
// residual that skips a row's columns in the other block (the half row taken for such rows too)
// misses by 0.31 of it.
TEST(ThreadedAmg, TwoThreadsCycleIsBlockHybridGaussSeidelToRoundOff) {
  const int threads = omp_get_max_threads();
  const CsrMatrix A = nine_point(120, 0.2);
  const std::vector<double> f = smooth_field(A.rows);
  const BoomerAmg boomeramg(A);
  const AmgHierarchy h = boomeramg.hierarchy();
  ASSERT_GE(h.operators.size(), 3u);
  ASSERT_GE(h.operators[1].rows, row_blocks::parallel_rows);  // two levels split into blocks
  omp_set_num_threads(2);
  int team = 0;
#pragma omp parallel
#pragma omp single
  team = omp_get_num_threads();
  AmgVCycle cycle;
  cycle.rebuild(h);
  cycle.use_fine(A);
  std::vector<double> ours(A.rows, 1.0);
  cycle.apply(f.data(), ours.data());
  omp_set_num_threads(threads);
  ASSERT_EQ(team, 2) << "the runtime did not grant two threads";
  const std::vector<double> plain = hybrid_cycle(A, h, f, 2);
  double largest = 0.0, difference = 0.0;
  for (int i = 0; i < A.rows; ++i) {
    largest = std::max(largest, std::abs(plain[i]));
    difference = std::max(difference, std::abs(ours[i] - plain[i]));
  }
  EXPECT_LE(difference, 1e-14 * largest);
}

// The product A u the cycle forms from its last sweep (the Krylov methods' A M⁻¹ v): a row read in
// place takes f_i + Σ_{j<i} a_ij (u_j − u_j before the sweep), which is (A u)_i up to the round-off of
// u_i = s/a_ii; rows whose columns are not in ascending order (every seventh row here, reversed) or
// cross a block take the full product. On 1 and 2 threads it agrees with the product of the cycle's
// own u to 1e-12 of the largest |a_ij u_j| (measured: 3.5e-16 on 1 and on 2 threads), and the
// cycle's u is the same to the bit with or without it. Taking the entries after the diagonal
// instead misses by 0.12 of that scale, u_j alone instead of its change by 0.5.
TEST(ThreadedAmg, ProductFromTheLastSweepIsTheMatrixProductToRoundOff) {
  const int threads = omp_get_max_threads();
  CsrMatrix A = nine_point(120, 0.2);
  for (int i = 0; i < A.rows; i += 7) {
    std::reverse(A.columns.begin() + A.row_offsets[i], A.columns.begin() + A.row_offsets[i + 1]);
    std::reverse(A.values.begin() + A.row_offsets[i], A.values.begin() + A.row_offsets[i + 1]);
  }
  const std::vector<double> f = smooth_field(A.rows);
  const BoomerAmg boomeramg(A);
  const AmgHierarchy h = boomeramg.hierarchy();
  for (const int team : {1, 2}) {
    omp_set_num_threads(team);
    AmgVCycle cycle;
    cycle.rebuild(h);
    cycle.use_fine(A);
    std::vector<double> u(A.rows, 1.0), plain_u(A.rows, 1.0), Au(A.rows, 0.0);
    cycle.apply(f.data(), u.data(), Au.data());
    cycle.apply(f.data(), plain_u.data());
    omp_set_num_threads(threads);
    EXPECT_EQ(u, plain_u) << team << " threads";
    std::vector<double> product(A.rows);
    testing_support::multiply(A, u.data(), product.data());
    double scale = 0.0, difference = 0.0;
    for (int i = 0; i < A.rows; ++i) {
      for (int e = A.row_offsets[i]; e < A.row_offsets[i + 1]; ++e)
        scale = std::max(scale, std::abs(A.values[e] * u[A.columns[e]]));
      difference = std::max(difference, std::abs(Au[i] - product[i]));
    }
    std::printf("  %d threads: max |(A u) - product| = %.1e of max |a_ij u_j|\n", team, difference / scale);
    EXPECT_LE(difference, 1e-12 * scale) << team << " threads";
  }
}

// Out of iterations: not converged, and the residual reported is that of the x returned.
TEST(ThreadedAmg, ReportsTheTrueResidualWhenOutOfIterations) {
  const CsrMatrix A = nine_point(80, 0.2);
  const std::vector<double> b = smooth_field(A.rows);
  for (const std::string &method : threaded_methods) {
    LinearSolverSettings s = amg(method, "threaded");
    s.max_iterations = 1;
    std::vector<double> x(A.rows, 0.0);
    const LinearSolveReport r = make_linear_solver(s)->solve(A, b, x);
    EXPECT_FALSE(r.converged) << method;
    EXPECT_EQ(r.iterations, 1) << method;
    const double true_residual = testing_support::relative_residual(A, b, x);
    EXPECT_NEAR(r.relative_residual, true_residual, 1e-12 * true_residual) << method;
    EXPECT_GT(r.relative_residual, 1e-10) << method;
  }
}

// A hierarchy of one level (an LU of the set-up matrix; BoomerAMG coarsens anything larger than
// one row at least once, as a 4-row matrix showed): solved, and re-solved for a slightly
// different matrix with the same hierarchy.
TEST(ThreadedAmg, SolvesOnAOneLevelHierarchy) {
  const CsrMatrix A = nine_point(1, 0.2), B = nine_point(1, 0.25);
  ASSERT_EQ(BoomerAmg(A).hierarchy().operators.size(), 1u);
  const std::vector<double> b = smooth_field(A.rows);
  auto solver = make_linear_solver(bicgstab_amg("threaded"));
  std::vector<double> x(A.rows, 0.0), y(A.rows, 0.0);
  const LinearSolveReport first = solver->solve(A, b, x);
  const LinearSolveReport second = solver->solve(B, b, y);
  EXPECT_TRUE(first.converged);
  EXPECT_LE(first.iterations, 1);  // an exact preconditioner
  EXPECT_FALSE(second.preconditioner_rebuilt);
  EXPECT_TRUE(second.converged);
}

}  // namespace
}  // namespace isph
