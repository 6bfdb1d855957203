#pragma once
// One V(1,1)-cycle of algebraic multigrid on the OpenMP threads, on a hierarchy BoomerAMG built.
//
// Debian's hypre has no OpenMP, so its own cycle runs on one core; the hierarchy's set-up is rare
// (it is reused over many steps) but the cycle runs twice per BiCGSTAB iteration and was half the
// step at 10^5 particles. This is the cycle hypre is configured for (hypre_solver.cpp): from a
// zero guess, one forward Gauss–Seidel sweep on each level on the way down, Gaussian elimination
// (LU with partial pivoting) on the coarsest, one backward sweep on the way up; the fine level
// is the current matrix, the coarser ones the set-up's. The sweep down starts from 0, so a row
// reads only its block's columns before the diagonal, and nothing else. Where a row's columns lie
// in its block in ascending order (most of the finest level's) those are its first entries, read
// in place, and the residual after the sweep reads only the entries after the diagonal, all a row
// contributes once the sweep has solved its lower part and diagonal; the other rows' lower parts
// are kept apart in the row's order (LowerPart). The split rows multiply by the diagonal's
// reciprocal: a division in the sweep's chain of dependent rows cost its latency on every row.
// The Krylov method's product A u of the cycle's result is formed the same way after the last
// backward sweep: a row read in place needs only its entries before the diagonal. Where
// BoomerAMG's coarsening stops early it relaxes the coarsest level instead of eliminating, and so
// does this cycle. On several threads each thread sweeps its own block of rows and reads the other blocks' values from
// before the sweep — what hypre's "hybrid" Gauss–Seidel (relax types 3 and 4) does across MPI
// ranks or threads — so the result depends on the thread count but not on the run
// (docs/performance.md, "Stop 25").
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "isph/ppe/csr_matrix.hpp"
#include "isph/ppe/sparse_rows.hpp"

namespace isph {

/// A multigrid hierarchy, not owned: the operator of each level (level 0: the set-up matrix) and
/// the interpolation from each level to the next finer one.
struct AmgHierarchy {
  std::vector<SparseRows> operators;       ///< A_0 … A_{L−1}
  std::vector<SparseRows> interpolations;  ///< P_0 … P_{L−2}: P_l has A_l's rows, A_{l+1}'s columns
  /// The coarsest level: solved by LU (0), or relaxed by this many forward Gauss–Seidel sweeps
  /// from 0 — what BoomerAMG does instead of its elimination when coarsening stops early (no
  /// strong connections left) above its largest coarse size.
  int coarsest_sweeps = 0;
};

class AmgVCycle {
 public:
  /// Takes a hierarchy whose arrays outlive every apply() until the next rebuild; forms the
  /// restrictions Pᵀ and the coarsest level's LU, reusing the storage of the last hierarchy.
  void rebuild(const AmgHierarchy &hierarchy);

  int levels() const { return static_cast<int>(levels_.size()); }
  /// Forgets the hierarchy (before the arrays it points to go).
  void clear() {
    levels_.clear();
    fine_ = {};
  }

  /// Makes `fine` (the hierarchy's row count and order) the finest level's operator for the
  /// apply()s that follow, until it changes: call it again for another matrix or new values.
  void use_fine(const CsrMatrix &fine);

  /// u ≈ A⁻¹ f by one cycle from u = 0; where `Au` is not null, also A u with the finest level's
  /// operator, formed from the last sweep's sums: a row read in place takes only its entries before
  /// the diagonal, about half the work of the product.
  void apply(const double *f, double *u, double *Au = nullptr);

  /// The part of a level's rows that a forward sweep from u = 0 reads, one per thread's block of
  /// rows: the columns of its own block before the diagonal, in the row's order (the block's later
  /// columns are still 0 and the other blocks' are taken as 0), and the diagonal. A row whose
  /// columns lie in the block in ascending order (most of the finest level's: rows are ordered in
  /// space and assembled sorted) is read in place, its entries before the diagonal; the others'
  /// are copied. For the backward sweep, where each row's columns all lie in the block, the
  /// diagonal's entry in the row: the sweep then reads the row in two runs without testing a column.
  struct LowerPart {
    int begin = 0, end = 0;
    std::vector<int> offsets, columns;  ///< the copied rows' (offsets: end − begin + 1, from 0; empty for rows read in place)
    std::vector<double> values, inverse_diagonal;  ///< 1/a_ii (0 where a_ii = 0: the row is left alone)
    std::vector<int> diagonal_entry;  ///< −1: a column outside the block, or no diagonal
    /// The row is read in place (its diagonal_entry splits it; the residual after the sweep down
    /// reads what follows the diagonal), not copied.
    std::vector<std::uint8_t> in_place;
  };

 private:
  struct Level {
    SparseRows A;  ///< level 0: its row count (it smooths with use_fine()'s matrix) and a one-level LU's entries
    SparseRows P;  ///< to this level from the next coarser one (none on the coarsest)
    CsrMatrix R;   ///< Pᵀ: from this level to the next coarser one
    std::vector<LowerPart> lower;  ///< one per block, of the operator this level smooths with
    std::vector<double> f, u, r, before;
  };

  void down(const SparseRows &A, Level &level, const double *f, double *u, std::vector<double> &coarse_f);
  void up(const SparseRows &A, Level &level, const double *f, double *u, const std::vector<double> &coarse_u,
          double *Au);
  void relax_coarsest(const SparseRows &A, const double *f, double *u, std::vector<double> &before);

  std::vector<Level> levels_;
  SparseRows fine_;
  int coarsest_sweeps_ = 0;
  Eigen::PartialPivLU<Eigen::MatrixXd> coarsest_;
};

}  // namespace isph
