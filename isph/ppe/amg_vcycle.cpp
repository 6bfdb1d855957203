#include "isph/ppe/amg_vcycle.hpp"

#include <algorithm>
#include <stdexcept>

#include "isph/ppe/row_blocks.hpp"

namespace isph {

namespace {

/// R = Pᵀ (P with `columns` columns), into R's storage.
void transpose(const SparseRows &P, int columns, CsrMatrix &R) {
  const int entries = P.offsets[P.rows];
  R.rows = columns;
  R.row_offsets.assign(columns + 1, 0);
  for (int e = 0; e < entries; ++e) ++R.row_offsets[P.columns[e] + 1];
  for (int c = 0; c < columns; ++c) R.row_offsets[c + 1] += R.row_offsets[c];
  R.columns.resize(entries);
  R.values.resize(entries);
  std::vector<int> next(R.row_offsets.begin(), R.row_offsets.end() - 1);
  for (int r = 0; r < P.rows; ++r)
    for (int e = P.offsets[r]; e < P.offsets[r + 1]; ++e) {
      const int k = next[P.columns[e]]++;
      R.columns[k] = r;
      R.values[k] = P.values[e];
    }
}

/// Row i's Gauss–Seidel update of A u = f in a sweep over the block [begin, end). A column
/// outside the block is read from `before` (the values before the sweep), or taken as 0 when
/// `before` is null (a sweep from u = 0).
template <bool whole>
void sweep_row(const SparseRows &A, const double *f, double *u, const double *before, int i, int begin, int end) {
  double s = f[i], diagonal = 0.0;
  for (int e = A.offsets[i]; e < A.offsets[i + 1]; ++e) {
    const int j = A.columns[e];
    if (j == i) {
      diagonal = A.values[e];
    } else if (whole || (j >= begin && j < end)) {
      s -= A.values[e] * u[j];
    } else if (before) {
      s -= A.values[e] * before[j];
    }
  }
  if (diagonal != 0.0) u[i] = s / diagonal;
}

/// One Gauss–Seidel sweep over rows [begin, end), forward or backward.
template <bool forward, bool whole>
void sweep_rows(const SparseRows &A, const double *f, double *u, const double *before, int begin, int end) {
  for (int n = 0; n < end - begin; ++n)
    sweep_row<whole>(A, f, u, before, forward ? begin + n : end - 1 - n, begin, end);
}

template <bool forward>
void sweep(const SparseRows &A, const double *f, double *u, const double *before, int begin, int end) {
  if (begin == 0 && end == A.rows)  // one block: every column is the block's own
    sweep_rows<forward, true>(A, f, u, before, begin, end);
  else
    sweep_rows<forward, false>(A, f, u, before, begin, end);
}

/// The rows [begin, end) of a level that `block` of `blocks` sweeps.
struct Block {
  int begin, end;
  Block(int n, int block, int blocks)
      : begin(row_blocks::block_begin(n, block, blocks)), end(row_blocks::block_begin(n, block + 1, blocks)) {}
};

/// Rows [begin, end) of A's part that a forward sweep from zero reads, into `lower`'s storage: a
/// row whose columns lie in the block in ascending order is read in place (its entries before
/// the diagonal), the others' columns of the block before the diagonal are copied.
void split_lower(const SparseRows &A, int begin, int end, AmgVCycle::LowerPart &lower) {
  lower.begin = begin;
  lower.end = end;
  lower.offsets.resize(end - begin + 1);
  lower.inverse_diagonal.resize(end - begin);
  lower.diagonal_entry.resize(end - begin);
  lower.in_place.resize(end - begin);
  lower.columns.clear();
  lower.values.clear();
  lower.offsets[0] = 0;
  for (int i = begin; i < end; ++i) {
    double diagonal = 0.0;
    int diagonal_entry = -1;
    bool inside = true, ascending = true;
    for (int e = A.offsets[i], previous = -1; e < A.offsets[i + 1]; ++e) {
      const int j = A.columns[e];
      inside = inside && j >= begin && j < end;
      ascending = ascending && previous < j;
      previous = j;
      if (j == i) diagonal = A.values[e], diagonal_entry = e;
    }
    const bool in_place = inside && ascending && diagonal_entry >= 0 && diagonal != 0.0;
    if (!in_place)
      for (int e = A.offsets[i]; e < A.offsets[i + 1]; ++e)
        if (const int j = A.columns[e]; j >= begin && j < i) {
          lower.columns.push_back(j);
          lower.values.push_back(A.values[e]);
        }
    lower.inverse_diagonal[i - begin] = diagonal != 0.0 ? 1.0 / diagonal : 0.0;
    lower.diagonal_entry[i - begin] = inside ? diagonal_entry : -1;
    lower.in_place[i - begin] = in_place;
    lower.offsets[i - begin + 1] = static_cast<int>(lower.columns.size());
  }
}

/// A's lower parts, one per block of rows, each formed on its block's thread.
void split_lower(const SparseRows &A, std::vector<AmgVCycle::LowerPart> &lower) {
  lower.resize(row_blocks::blocks_for(A.rows));
  int team = 1;
  row_blocks::in_blocks(A.rows, [&](int t, int T) {
    if (t == 0) team = T;
    const auto [begin, end] = Block(A.rows, t, T);
    split_lower(A, begin, end, lower[t]);
  });
  lower.resize(team);  // the runtime may grant fewer threads than asked for
}

/// The forward Gauss–Seidel sweep from u = 0 over one block, on its lower part: the same sums, in
/// the same order, as sweep<true> with `before` null, without the terms that are exactly 0.
void sweep_from_zero(const SparseRows &A, const AmgVCycle::LowerPart &lower, const double *f, double *u) {
  const int *offsets = lower.offsets.data(), *columns = lower.columns.data();
  const double *values = lower.values.data();
  for (int n = 0; n < lower.end - lower.begin; ++n) {
    const int i = lower.begin + n;
    double s = f[i];
    if (lower.in_place[n])  // the entries before the diagonal
      for (int e = A.offsets[i]; e < lower.diagonal_entry[n]; ++e) s -= A.values[e] * u[A.columns[e]];
    else
      for (int e = offsets[n]; e < offsets[n + 1]; ++e) s -= values[e] * u[columns[e]];
    if (lower.inverse_diagonal[n] != 0.0) u[i] = s * lower.inverse_diagonal[n];
  }
}

/// r = f − A u over one block just after sweep_from_zero: a row whose columns lie in the block in
/// ascending order satisfied its lower part and diagonal in the sweep, so its residual is what its
/// later columns now contribute, −Σ_{j>i} a_ij u_j: half the row (it differs from the full sum in
/// the round-off of u_i = s/a_ii). Other rows take the full sum.
void residual_after_sweep(const SparseRows &A, const AmgVCycle::LowerPart &lower, const double *f, const double *u,
                          double *r) {
  for (int i = lower.begin; i < lower.end; ++i) {
    if (!lower.in_place[i - lower.begin]) {
      r[i] = f[i] - row_dot(A, u, i);
      continue;
    }
    double s = 0.0;
    for (int e = lower.diagonal_entry[i - lower.begin] + 1; e < A.offsets[i + 1]; ++e) s -= A.values[e] * u[A.columns[e]];
    r[i] = s;
  }
}

/// The backward Gauss–Seidel sweep over one block (after interpolation), reading the other
/// blocks' values from `before`: the same sums, in the same order, as sweep<false>, a row whose
/// columns all lie in the block read in two runs around its diagonal.
void sweep_back(const SparseRows &A, const AmgVCycle::LowerPart &lower, const double *f, double *u,
                const double *before) {
  const int begin = lower.begin, end = lower.end;
  for (int i = end - 1; i >= begin; --i) {
    const int d = lower.diagonal_entry[i - begin];
    if (d < 0) {
      sweep_row<false>(A, f, u, before, i, begin, end);
      continue;
    }
    double s = f[i];
    for (int e = A.offsets[i]; e < d; ++e) s -= A.values[e] * u[A.columns[e]];
    for (int e = d + 1; e < A.offsets[i + 1]; ++e) s -= A.values[e] * u[A.columns[e]];
    if (A.values[d] != 0.0) u[i] = s * lower.inverse_diagonal[i - begin];
  }
}

/// A u over one block just after sweep_back (every block's sweep done): a row read in place solved
/// a_ii u_i = f_i − Σ_{j>i} a_ij u_j − Σ_{j<i} a_ij before_j, its earlier columns still holding their
/// values from before the sweep, so (A u)_i = f_i + Σ_{j<i} a_ij (u_j − before_j): the entries before
/// the diagonal only (it differs from the full product in the round-off of u_i = s/a_ii). Other rows
/// take the full product.
void product_after_sweep_back(const SparseRows &A, const AmgVCycle::LowerPart &lower, const double *f, const double *u,
                              const double *before, double *Au) {
  for (int i = lower.begin; i < lower.end; ++i) {
    const int n = i - lower.begin;
    if (!lower.in_place[n]) {
      Au[i] = row_dot(A, u, i);
      continue;
    }
    double s = f[i];
    for (int e = A.offsets[i]; e < lower.diagonal_entry[n]; ++e) {
      const int j = A.columns[e];
      s += A.values[e] * (u[j] - before[j]);
    }
    Au[i] = s;
  }
}

}  // namespace

void AmgVCycle::rebuild(const AmgHierarchy &h) {
  const std::size_t L = h.operators.size();
  if (L == 0 || h.interpolations.size() + 1 != L) throw std::logic_error("AmgVCycle: inconsistent hierarchy");
  levels_.resize(L);
  for (std::size_t l = 0; l < L; ++l) {
    Level &level = levels_[l];
    const int n = h.operators[l].rows;
    level.A = h.operators[l];
    level.P = l + 1 < L ? h.interpolations[l] : SparseRows{};
    if (l + 1 < L) transpose(level.P, h.operators[l + 1].rows, level.R);
    if (l > 0 && l + 1 < L) split_lower(level.A, level.lower);  // level 0's: use_fine()
    level.f.resize(l > 0 ? n : 0);
    level.u.resize(l > 0 ? n : 0);
    level.r.resize(l + 1 < L ? n : 0);
    level.before.resize(n);
  }
  fine_ = {};
  coarsest_sweeps_ = h.coarsest_sweeps;
  if (coarsest_sweeps_ == 0) {
    const SparseRows &C = levels_.back().A;
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(C.rows, C.rows);
    for (int r = 0; r < C.rows; ++r)
      for (int e = C.offsets[r]; e < C.offsets[r + 1]; ++e) dense(r, C.columns[e]) += C.values[e];
    coarsest_.compute(dense);
  }
}

void AmgVCycle::relax_coarsest(const SparseRows &A, const double *f, double *u, std::vector<double> &before) {
  const int n = A.rows;
  if (coarsest_sweeps_ == 0) {
    Eigen::Map<Eigen::VectorXd>(u, n) = coarsest_.solve(Eigen::Map<const Eigen::VectorXd>(f, n));
    return;
  }
  row_blocks::in_blocks(n, [&](int t, int T) {
    const auto [begin, end] = Block(n, t, T);
    std::fill(u + begin, u + end, 0.0);
    sweep<true>(A, f, u, nullptr, begin, end);
    for (int k = 1; k < coarsest_sweeps_; ++k) {
#pragma omp barrier
      if (T > 1) std::copy(u + begin, u + end, before.data() + begin);
#pragma omp barrier
      sweep<true>(A, f, u, T > 1 ? before.data() : nullptr, begin, end);
    }
  });
}

void AmgVCycle::down(const SparseRows &A, Level &level, const double *f, double *u, std::vector<double> &coarse_f) {
  const int n = A.rows, nc = level.R.rows;
  const SparseRows R = SparseRows::of(level.R);
  row_blocks::in_blocks(n, [&](int t, int T) {
    const auto [begin, end] = Block(n, t, T);
    std::fill(u + begin, u + end, 0.0);
    // The full sweep where the lower part is missing or was split for another team.
    if (T == static_cast<int>(level.lower.size()))
      sweep_from_zero(A, level.lower[t], f, u);
    else
      sweep<true>(A, f, u, nullptr, begin, end);
#pragma omp barrier
    if (T == static_cast<int>(level.lower.size()))
      residual_after_sweep(A, level.lower[t], f, u, level.r.data());
    else
      for (int i = begin; i < end; ++i) level.r[i] = f[i] - row_dot(A, u, i);
#pragma omp barrier
    const auto [coarse_begin, coarse_end] = Block(nc, t, T);
    for (int i = coarse_begin; i < coarse_end; ++i) coarse_f[i] = row_dot(R, level.r.data(), i);
  });
}

void AmgVCycle::up(const SparseRows &A, Level &level, const double *f, double *u, const std::vector<double> &coarse_u,
                   double *Au) {
  const int n = A.rows;
  const SparseRows &P = level.P;
  row_blocks::in_blocks(n, [&](int t, int T) {
    const auto [begin, end] = Block(n, t, T);
    for (int i = begin; i < end; ++i) u[i] += row_dot(P, coarse_u.data(), i);
    if (T > 1 || Au) std::copy(u + begin, u + end, level.before.data() + begin);
#pragma omp barrier
    // The split rows where they were made for this team (not on the coarsest level).
    const bool split = T == static_cast<int>(level.lower.size());
    if (split)
      sweep_back(A, level.lower[t], f, u, T > 1 ? level.before.data() : nullptr);
    else
      sweep<false>(A, f, u, T > 1 ? level.before.data() : nullptr, begin, end);
    if (!Au) return;
#pragma omp barrier
    if (split)
      product_after_sweep_back(A, level.lower[t], f, u, level.before.data(), Au);
    else
      for (int i = begin; i < end; ++i) Au[i] = row_dot(A, u, i);
  });
}

void AmgVCycle::use_fine(const CsrMatrix &fine) {
  if (levels_.empty()) throw std::logic_error("AmgVCycle: no hierarchy");
  if (fine.rows != levels_[0].A.rows) throw std::logic_error("AmgVCycle: the matrix is not the hierarchy's size");
  fine_ = SparseRows::of(fine);
  if (levels() > 1) split_lower(fine_, levels_[0].lower);
}

void AmgVCycle::apply(const double *f, double *u, double *Au) {
  const int L = levels();
  if (L == 0) throw std::logic_error("AmgVCycle: no hierarchy");
  if (fine_.rows != levels_[0].A.rows) throw std::logic_error("AmgVCycle: no fine matrix of the hierarchy's size");
  const SparseRows &A0 = fine_;
  if (L == 1) {
    relax_coarsest(coarsest_sweeps_ == 0 ? levels_[0].A : A0, f, u, levels_[0].before);
    if (Au) row_blocks::for_each_block(A0.rows, [&](int begin, int end) {
      for (int i = begin; i < end; ++i) Au[i] = row_dot(A0, u, i);
    });
    return;
  }
  auto op = [&](int l) -> const SparseRows & { return l == 0 ? A0 : levels_[l].A; };
  auto rhs = [&](int l) -> const double * { return l == 0 ? f : levels_[l].f.data(); };
  auto sol = [&](int l) -> double * { return l == 0 ? u : levels_[l].u.data(); };
  for (int l = 0; l + 1 < L; ++l) down(op(l), levels_[l], rhs(l), sol(l), levels_[l + 1].f);
  Level &c = levels_.back();
  relax_coarsest(c.A, c.f.data(), c.u.data(), c.before);
  for (int l = L - 2; l >= 0; --l) up(op(l), levels_[l], rhs(l), sol(l), levels_[l + 1].u, l == 0 ? Au : nullptr);
}

}  // namespace isph
