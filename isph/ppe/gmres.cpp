#include "isph/ppe/gmres.hpp"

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

constexpr int m_max = Gmres::restart;
using Sums = std::array<double, m_max + 1>;  // a column: ⟨u_0..u_j, w⟩, or the Hessenberg entries 0..j+1

// Rows are taken in chunks short enough to stay in cache while every basis vector streams past.
constexpr int chunk = 512;

template <class Body>
void by_chunks(int begin, int end, Body &&body) {
  for (int c = begin; c < end; c += chunk) body(c, std::min(end, c + chunk));
}

double dot(const double *a, const double *b, int begin, int end) {
  double s = 0.0;
  for (int i = begin; i < end; ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

KrylovResult Gmres::solve(const CsrMatrix &matrix, const double *b, double *x, const Preconditioner &M,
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
  const double limit = tolerance * tolerance * bb;
  // The basis is kept unnormalised, u_j = η_j v_j.
  std::array<double, m_max + 1> eta{};
  if (v_.size() < static_cast<std::size_t>(m_max + 1)) v_.resize(m_max + 1);
  if (z_.size() < static_cast<std::size_t>(m_max)) z_.resize(m_max);
  auto basis = [&](std::vector<std::vector<double>> &set, int j) {
    if (set[j].size() != static_cast<std::size_t>(n)) set[j].resize(n);
    return set[j].data();
  };
  // w −= Σ_{l ≤ j} a_l u_l; returns ‖w‖².
  auto subtract = [&](double *w, int j, const Sums &a) {
    return sum_blocks<1>(n, [&](int begin, int end) {
      double ww = 0.0;
      by_chunks(begin, end, [&](int c, int e) {
        for (int l = 0; l <= j; ++l) {
          const double *ul = v_[l].data();
          const double al = a[l];
          for (int i = c; i < e; ++i) w[i] -= al * ul[i];
        }
        ww += dot(w, w, c, e);
      });
      return std::array<double, 1>{ww};
    })[0];
  };
  // ⟨u_l, w⟩ for l ≤ j.
  auto project = [&](const double *w, int j) {
    return sum_blocks<m_max + 1>(n, [&](int begin, int end) {
      Sums s{};
      by_chunks(begin, end, [&](int c, int e) {
        for (int l = 0; l <= j; ++l) s[l] += dot(v_[l].data(), w, c, e);
      });
      return s;
    });
  };

  // The Hessenberg matrix, reduced to upper triangular R by the rotations as it is built
  // (column j in H[j]), and the rotated right-hand side g = β e_1.
  std::array<Sums, m_max> H{};
  std::array<double, m_max> cs{}, sn{};
  std::array<double, m_max + 1> g{};

  double rr = residual(A, b, x, basis(v_, 0));
  int it = 0;
  while (rr > limit && it < max_iterations) {
    eta[0] = std::sqrt(rr);  // u_0 = r
    g.fill(0.0);
    g[0] = eta[0];
    int m = 0;
    while (m < m_max && it < max_iterations) {
      ++it;
      const int j = m;
      double *z = basis(z_, j), *w = basis(v_, j + 1);
      M(v_[j].data(), z, w);  // z = η_j M⁻¹ v_j, w = A z = η_j A M⁻¹ v_j
      // The part of w along v_l, a_l u_l with a_l = ⟨u_l, w⟩ / η_l², is removed: the Arnoldi
      // coefficient is a_l η_l / η_j, the remainder's length √ww / η_j.
      const Sums d = project(w, j);
      Sums a{};
      for (int l = 0; l <= j; ++l) a[l] = d[l] / (eta[l] * eta[l]);
      const double ww = subtract(w, j, a);
      Sums h{};
      for (int l = 0; l <= j; ++l) h[l] = a[l] * eta[l] / eta[j];
      h[j + 1] = std::sqrt(ww) / eta[j];
      eta[j + 1] = std::sqrt(ww);
      for (int l = 0; l < j; ++l) {
        const double t = cs[l] * h[l] + sn[l] * h[l + 1];
        h[l + 1] = -sn[l] * h[l] + cs[l] * h[l + 1];
        h[l] = t;
      }
      const double radius = std::hypot(h[j], h[j + 1]);
      if (radius == 0.0) break;  // no direction left in the space: restart from the true residual
      ++m;
      cs[j] = h[j] / radius;
      sn[j] = h[j + 1] / radius;
      const double next = h[j + 1];
      h[j] = radius;
      h[j + 1] = 0.0;
      H[j] = h;
      g[j + 1] = -sn[j] * g[j];
      g[j] = cs[j] * g[j];
      // Converged by the estimate, or the space holds the solution (a happy breakdown).
      if (g[j + 1] * g[j + 1] <= limit || next == 0.0) break;
    }
    // y = R⁻¹ g, x += Σ y_l M⁻¹ v_l = Σ (y_l / η_l) z_l, and the true residual of the new x.
    std::array<double, m_max> y{};
    for (int l = m - 1; l >= 0; --l) {
      double s = g[l];
      for (int k = l + 1; k < m; ++k) s -= H[k][l] * y[k];
      y[l] = s / H[l][l];
    }
    for (int l = 0; l < m; ++l) y[l] /= eta[l];
    for_each_block(n, [&](int begin, int end) {
      by_chunks(begin, end, [&](int c, int e) {
        for (int l = 0; l < m; ++l) {
          const double *zl = z_[l].data();
          for (int i = c; i < e; ++i) x[i] += y[l] * zl[i];
        }
      });
    });
    const double rr_before = rr;
    rr = residual(A, b, x, v_[0].data());
    if (m == 0 && rr >= rr_before) break;  // no progress possible
  }
  result.iterations = it;
  result.relative_residual = std::sqrt(rr / bb);
  result.converged = rr <= limit;
  return result;
}

}  // namespace isph
