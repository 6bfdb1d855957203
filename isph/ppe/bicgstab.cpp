#include "isph/ppe/bicgstab.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "isph/ppe/krylov_vectors.hpp"
#include "isph/ppe/row_blocks.hpp"
#include "isph/ppe/sparse_rows.hpp"

namespace isph {

namespace {

using row_blocks::for_each_block;
using row_blocks::sum_blocks;
using krylov_vectors::residual;

/// (⟨a, y⟩, ⟨b, y⟩).
std::array<double, 2> dots(int n, const double *y, const double *a, const double *b) {
  return sum_blocks<2>(n, [&](int begin, int end) {
    double ay = 0.0, by = 0.0;
    for (int i = begin; i < end; ++i) {
      ay += a[i] * y[i];
      by += b[i] * y[i];
    }
    return std::array<double, 2>{ay, by};
  });
}

/// x += α v, r −= α q; returns (‖r‖², ⟨r0, r⟩).
std::array<double, 2> update(int n, double alpha, const double *v, const double *q, double *x, double *r,
                             const double *r0) {
  return sum_blocks<2>(n, [&](int begin, int end) {
    double rr = 0.0, r0r = 0.0;
    for (int i = begin; i < end; ++i) {
      x[i] += alpha * v[i];
      r[i] -= alpha * q[i];
      rr += r[i] * r[i];
      r0r += r0[i] * r[i];
    }
    return std::array<double, 2>{rr, r0r};
  });
}

}  // namespace

KrylovResult Bicgstab::solve(const CsrMatrix &matrix, const double *b, double *x, const Preconditioner &M,
                             double tolerance, int max_iterations) {
  const SparseRows A = SparseRows::of(matrix);
  const int n = A.rows;
  KrylovResult result;
  const double bb = krylov_vectors::squared_norm(n, b);
  if (bb == 0.0) {
    krylov_vectors::zero(n, x);
    result.converged = true;
    return result;
  }
  for (auto *w : {&r_, &r0_, &p_, &v_, &q_, &s_}) w->resize(n);
  double *r = r_.data(), *r0 = r0_.data(), *p = p_.data(), *v = v_.data(), *q = q_.data(), *s = s_.data();
  const double limit = tolerance * tolerance * bb;
  double rr = 0.0, rho = 0.0, r0r0 = 0.0;

  // (Re)starts the directions from the true residual of x.
  auto restart = [&] {
    rr = residual(A, b, x, r);
    for_each_block(n, [&](int begin, int end) {
      std::copy(r + begin, r + end, r0 + begin);
      std::copy(r + begin, r + end, p + begin);
    });
    rho = r0r0 = rr;
  };
  // A converged recursive residual is accepted only if the true one agrees; else a restart.
  auto confirmed = [&] {
    restart();
    return rr <= limit;
  };
  // A coefficient's denominator lost to round-off against its factors: the method has broken
  // down (as hypre's test against the machine epsilon).
  constexpr double epsilon = 1e-14;
  auto negligible = [&](double value, double scale) { return std::abs(value) <= epsilon * scale; };

  restart();
  int it = 0;
  while (rr > limit && it < max_iterations) {
    ++it;
    M(p, v, q);  // v = M⁻¹ p, q = A v
    const auto [r0q, qq] = dots(n, q, r0, q);
    if (negligible(r0q, std::sqrt(r0r0 * qq))) {
      restart();
      continue;
    }
    const double alpha = rho / r0q;
    rr = update(n, alpha, v, q, x, r, r0)[0];
    if (rr <= limit) {
      if (confirmed()) break;
      continue;
    }
    M(r, v, s);  // v = M⁻¹ r, s = A v
    const auto [sr, ss] = dots(n, s, r, s);
    const double omega = ss > 0.0 ? sr / ss : 0.0;
    const auto [rr_new, rho_new] = update(n, omega, v, s, x, r, r0);
    rr = rr_new;
    if (rr <= limit) {
      if (confirmed()) break;
      continue;
    }
    if (omega == 0.0 || rho_new == 0.0) {
      restart();
      continue;
    }
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    for_each_block(n, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) p[i] = r[i] + beta * (p[i] - omega * q[i]);
    });
  }
  if (rr > limit) rr = residual(A, b, x, r);  // not converged: report the true residual
  result.iterations = it;
  result.relative_residual = std::sqrt(rr / bb);
  result.converged = rr <= limit;
  return result;
}

}  // namespace isph
