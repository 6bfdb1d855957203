// hypre BoomerAMG-preconditioned PCG / BiCGSTAB / GMRES with the AMG hierarchy reused across steps.
//
// BoomerAMG's solve takes the fine-level operator from its argument, so a hierarchy built for an
// earlier matrix of the same size still smooths with the current matrix; only the coarse levels
// are old. The Krylov method is given a no-op preconditioner set-up so that it never rebuilds the
// hierarchy by itself; this class decides when to (see linear_solver.hpp).
//
// The hierarchy's rows are named by the global ids the caller gives. A later matrix whose rows are
// all among them — reordered by a particle re-sort, or fewer after particles left — is handed to
// hypre in the hierarchy's row order, the rows that have gone kept as decoupled identity rows
// (right-hand side 0, so their solution is 0), and the solution is read back in the caller's order.
// A row the hierarchy has never seen forces a rebuild.
//
// With BiCGSTAB or GMRES the iterations run by default on the OpenMP threads (krylov.hpp,
// amg_vcycle.hpp):
// hypre builds the hierarchy and the cycle reads its levels in place; the matrix of each solve is
// used where it lies (copied only when its rows must be put in the hierarchy's order).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include "isph/ppe/amg_vcycle.hpp"
#include "isph/ppe/boomeramg.hpp"
#include "isph/ppe/gmres.hpp"
#include "isph/ppe/krylov.hpp"
#include "isph/ppe/linear_solver.hpp"
#include "isph/ppe/row_blocks.hpp"

namespace isph {

namespace {

void check(HYPRE_Int code, const char *what) {
  if (code != 0 && !HYPRE_CheckError(code, HYPRE_ERROR_CONV)) {
    HYPRE_ClearAllErrors();
    throw std::runtime_error(std::string("hypre: ") + what + " failed (error " + std::to_string(code) + ")");
  }
  HYPRE_ClearAllErrors();
}

/// hypre needs MPI; a serial run initialises it on first use (a singleton, no mpirun needed).
void ensure_mpi() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  std::atexit([] {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
  });
}

HYPRE_Int keep_hierarchy(HYPRE_Solver, HYPRE_Matrix, HYPRE_Vector, HYPRE_Vector) { return 0; }

/// Where each current row sits in the hierarchy's row order (identity: the same order).
struct RowMap {
  bool identity = true;
  std::vector<int> to_setup;    ///< current row → hierarchy row
  std::vector<int> from_setup;  ///< hierarchy row → current row, −1 for a row that has gone

  int rows(const CsrMatrix &A) const { return identity ? A.rows : static_cast<int>(from_setup.size()); }
  int source(int s) const { return identity ? s : from_setup[s]; }
  int column(int c) const { return identity ? c : to_setup[c]; }

  std::vector<double> gather(const std::vector<double> &v) const {
    std::vector<double> out;
    gather(v, out);
    return out;
  }
  void gather(const std::vector<double> &v, std::vector<double> &out) const {
    out.assign(from_setup.size(), 0.0);
    for (std::size_t s = 0; s < from_setup.size(); ++s)
      if (from_setup[s] >= 0) out[s] = v[from_setup[s]];
  }
};

/// The row offsets of A in the hierarchy's order, a row that has gone being one entry long.
std::vector<int> offsets_in_order(const CsrMatrix &A, const RowMap &map) {
  const int rows = map.rows(A);
  std::vector<int> offsets(rows + 1, 0);
  for (int s = 0; s < rows; ++s) {
    const int r = map.source(s);
    offsets[s + 1] = offsets[s] + (r < 0 ? 1 : A.row_offsets[r + 1] - A.row_offsets[r]);
  }
  return offsets;
}

/// The diagonal entry of row r (1 if it has none).
double diagonal_of(const CsrMatrix &M, int r) {
  for (int e = M.row_offsets[r]; e < M.row_offsets[r + 1]; ++e)
    if (M.columns[e] == r) return M.values[e];
  return 1.0;
}

/// The entries of A in the hierarchy's order, each row's diagonal first (the IJ interface's order,
/// which the smoothers rely on), the others in the order given, renumbered; a row that has gone
/// is an identity row scaled like the set-up matrix's row (right-hand side 0: decoupled, its
/// solution 0).
void fill_in_order(const CsrMatrix &A, const RowMap &map, const CsrMatrix &setup, const std::vector<int> &offsets,
                   HYPRE_Int *columns, HYPRE_Complex *values) {
  const int rows = static_cast<int>(offsets.size()) - 1;
#pragma omp parallel for schedule(static) if (rows >= row_blocks::parallel_rows)
  for (int s = 0; s < rows; ++s) {
    const int r = map.source(s);
    int k = offsets[s];
    if (r < 0) {
      columns[k] = s;
      values[k] = diagonal_of(setup, s);
      continue;
    }
    const int begin = A.row_offsets[r], end = A.row_offsets[r + 1];
    for (int e = begin; e < end; ++e)
      if (A.columns[e] == r) {
        columns[k] = s;
        values[k++] = A.values[e];
      }
    for (int e = begin; e < end; ++e)
      if (A.columns[e] != r) {
        columns[k] = map.column(A.columns[e]);
        values[k++] = A.values[e];
      }
  }
}

/// A in the hierarchy's row order, as fill_in_order lays it out, into P's storage.
void in_order(const CsrMatrix &A, const RowMap &map, const CsrMatrix &setup, CsrMatrix &P) {
  P.rows = map.rows(A);
  P.row_offsets = offsets_in_order(A, map);
  P.columns.resize(P.row_offsets.back());
  P.values.resize(P.row_offsets.back());
  fill_in_order(A, map, setup, P.row_offsets, P.columns.data(), P.values.data());
}

static_assert(std::is_same_v<HYPRE_Int, int> && std::is_same_v<HYPRE_Complex, double>,
              "the threaded cycle reads hypre's CSR arrays in place");

/// The diagonal block of a ParCSR matrix of one process (it has no other), in place.
SparseRows local_rows(hypre_ParCSRMatrix *M) {
  if (hypre_CSRMatrixNumNonzeros(hypre_ParCSRMatrixOffd(M)) > 0)
    throw std::logic_error("hypre: a one-process matrix with an off-process block");
  const hypre_CSRMatrix *d = hypre_ParCSRMatrixDiag(M);
  return {hypre_CSRMatrixNumRows(d), hypre_CSRMatrixI(d), hypre_CSRMatrixJ(d), hypre_CSRMatrixData(d)};
}

/// The operators and interpolations of a BoomerAMG set-up, in place (valid while it lives, and
/// the matrix it was set up with).
AmgHierarchy hierarchy_of(HYPRE_Solver amg) {
  auto *data = reinterpret_cast<hypre_ParAMGData *>(amg);
  const int levels = hypre_ParAMGDataNumLevels(data);
  AmgHierarchy h;
  for (int l = 0; l < levels; ++l) {
    h.operators.push_back(local_rows(hypre_ParAMGDataAArray(data)[l]));
    if (l + 1 < levels) h.interpolations.push_back(local_rows(hypre_ParAMGDataPArray(data)[l]));
  }
  // The coarsest level's relaxation as the set-up left it (it overrides the elimination asked for
  // when coarsening stopped above the largest coarse size).
  const HYPRE_Int coarsest = hypre_ParAMGDataGridRelaxType(data)[3];
  if (coarsest != 9 && coarsest != 3)
    throw std::logic_error("hypre: unexpected coarsest-level relaxation " + std::to_string(coarsest));
  h.coarsest_sweeps = coarsest == 9 ? 0 : hypre_ParAMGDataNumGridSweeps(data)[3];
  return h;
}

/// A BoomerAMG preconditioner as the PPE uses it: one V-cycle per application.
HYPRE_Solver create_boomeramg() {
  HYPRE_Solver amg = nullptr;
  check(HYPRE_BoomerAMGCreate(&amg), "BoomerAMGCreate");
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);  // one V-cycle per preconditioner application
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10);  // HMIS
  // Extended interpolation in its matrix-matrix form: its set-up takes 0.4–0.8 of extended+i's (type
  // 6) for the same iterations within ±0.13 a solve (docs/performance.md, "Stop 27").
  HYPRE_BoomerAMGSetInterpType(amg, 18);
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);
  // One hybrid Gauss–Seidel sweep forward on the way down and one backward on the way up, Gaussian
  // elimination on the coarsest level: half the smoothing work of a symmetric sweep on each leg,
  // for about one more BiCGSTAB iteration (two V-cycles) per solve; still a symmetric cycle
  // (docs/performance.md, "The V-cycle's smoother").
  HYPRE_BoomerAMGSetCycleRelaxType(amg, 3, 1);
  HYPRE_BoomerAMGSetCycleRelaxType(amg, 4, 2);
  HYPRE_BoomerAMGSetCycleRelaxType(amg, 9, 3);
  HYPRE_BoomerAMGSetNumSweeps(amg, 1);
  return amg;
}

/// The PPE matrix as hypre's ParCSR object, whichever way it was handed over.
class HypreMatrix {
 public:
  virtual ~HypreMatrix() = default;
  virtual HYPRE_ParCSRMatrix parcsr() const = 0;
};

/// One process owns every row: the matrix is ParCSR's diagonal block, filled in the hierarchy's
/// order straight into the arrays hypre allocates. No off-process block.
class DirectParCsrMatrix final : public HypreMatrix {
 public:
  DirectParCsrMatrix(const CsrMatrix &A, const RowMap &map, const CsrMatrix &setup) {
    const std::vector<int> offsets = offsets_in_order(A, map);
    const int rows = map.rows(A);
    HYPRE_BigInt starts[2] = {0, rows};
    matrix_ = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, rows, rows, starts, starts, 0, offsets.back(), 0);
    if (!matrix_) throw std::runtime_error("hypre: ParCSRMatrixCreate failed");
    check(hypre_ParCSRMatrixInitialize(matrix_), "ParCSRMatrixInitialize");
    hypre_CSRMatrix *diag = hypre_ParCSRMatrixDiag(matrix_);
    std::copy(offsets.begin(), offsets.end(), hypre_CSRMatrixI(diag));
    fill_in_order(A, map, setup, offsets, hypre_CSRMatrixJ(diag), hypre_CSRMatrixData(diag));
    hypre_ParCSRMatrixSetNumNonzeros(matrix_);
    check(hypre_MatvecCommPkgCreate(matrix_), "MatvecCommPkgCreate");
  }
  ~DirectParCsrMatrix() override { hypre_ParCSRMatrixDestroy(matrix_); }
  DirectParCsrMatrix(const DirectParCsrMatrix &) = delete;
  DirectParCsrMatrix &operator=(const DirectParCsrMatrix &) = delete;
  HYPRE_ParCSRMatrix parcsr() const override { return reinterpret_cast<HYPRE_ParCSRMatrix>(matrix_); }

 private:
  hypre_ParCSRMatrix *matrix_ = nullptr;
};

/// Through hypre's IJ interface (the reference the direct fill is tested bit-identical against).
class IjMatrix final : public HypreMatrix {
 public:
  IjMatrix(const CsrMatrix &A, const RowMap &map, const CsrMatrix &setup)
      : IjMatrix(map.identity ? A : ordered(A, map, setup)) {}
  explicit IjMatrix(const CsrMatrix &A) {
    const HYPRE_BigInt last = A.rows - 1;
    check(HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, last, 0, last, &ij_), "IJMatrixCreate");
    check(HYPRE_IJMatrixSetObjectType(ij_, HYPRE_PARCSR), "IJMatrixSetObjectType");
    std::vector<HYPRE_Int> sizes(A.rows);
    std::vector<HYPRE_BigInt> rows(A.rows);
    for (int i = 0; i < A.rows; ++i) {
      sizes[i] = A.row_offsets[i + 1] - A.row_offsets[i];
      rows[i] = i;
    }
    check(HYPRE_IJMatrixSetRowSizes(ij_, sizes.data()), "IJMatrixSetRowSizes");
    check(HYPRE_IJMatrixInitialize(ij_), "IJMatrixInitialize");
    std::vector<HYPRE_BigInt> columns(A.columns.begin(), A.columns.end());
    check(HYPRE_IJMatrixSetValues(ij_, A.rows, sizes.data(), rows.data(), columns.data(), A.values.data()),
          "IJMatrixSetValues");
    check(HYPRE_IJMatrixAssemble(ij_), "IJMatrixAssemble");
    check(HYPRE_IJMatrixGetObject(ij_, reinterpret_cast<void **>(&parcsr_)), "IJMatrixGetObject");
  }
  ~IjMatrix() override { HYPRE_IJMatrixDestroy(ij_); }
  IjMatrix(const IjMatrix &) = delete;
  IjMatrix &operator=(const IjMatrix &) = delete;
  HYPRE_ParCSRMatrix parcsr() const override { return parcsr_; }

 private:
  static CsrMatrix ordered(const CsrMatrix &A, const RowMap &map, const CsrMatrix &setup) {
    CsrMatrix P;
    in_order(A, map, setup, P);
    return P;
  }

  HYPRE_IJMatrix ij_ = nullptr;
  HYPRE_ParCSRMatrix parcsr_ = nullptr;
};

/// A vector of hypre's, its values copied in and out (one process owns every entry).
class HypreVector {
 public:
  explicit HypreVector(const std::vector<double> &values) {
    HYPRE_BigInt starts[2] = {0, static_cast<HYPRE_BigInt>(values.size())};
    vector_ = hypre_ParVectorCreate(MPI_COMM_SELF, static_cast<HYPRE_BigInt>(values.size()), starts);
    if (!vector_) throw std::runtime_error("hypre: ParVectorCreate failed");
    check(hypre_ParVectorInitialize(vector_), "ParVectorInitialize");
    std::copy(values.begin(), values.end(), hypre_VectorData(hypre_ParVectorLocalVector(vector_)));
  }
  ~HypreVector() { hypre_ParVectorDestroy(vector_); }
  HypreVector(const HypreVector &) = delete;
  HypreVector &operator=(const HypreVector &) = delete;
  HYPRE_ParVector par() const { return reinterpret_cast<HYPRE_ParVector>(vector_); }
  void get(std::vector<double> &values) const {
    const HYPRE_Complex *data = hypre_VectorData(hypre_ParVectorLocalVector(vector_));
    std::copy(data, data + values.size(), values.begin());
  }

 private:
  hypre_ParVector *vector_ = nullptr;
};

class HypreAmgSolver final : public LinearSolver {
 public:
  explicit HypreAmgSolver(const LinearSolverSettings &s)
      : settings_(s), krylov_(s.cycle == "threaded" ? make_krylov_method(s.method) : nullptr), threaded_(krylov_ != nullptr) {
    if (s.cycle != "threaded" && s.cycle != "hypre") throw std::invalid_argument("unknown AMG cycle '" + s.cycle + "'");
    ensure_mpi();
    check(HYPRE_Init(), "Init");
  }
  ~HypreAmgSolver() override { destroy_amg(); }

  void invalidate() override { rebuild_ = true; }

  LinearSolverState state() const override {
    return {setup_matrix_, setup_ids_, iterations_after_rebuild_, rebuild_};
  }

  void restore(const LinearSolverState &s) override {
    destroy_amg();
    rebuild_ = true;
    if (s.setup_matrix.rows > 0) {
      std::unique_ptr<HypreMatrix> matrix = hand_over(s.setup_matrix);
      const std::vector<double> zero(s.setup_matrix.rows, 0.0);
      const HypreVector b(zero), x(zero);
      build_amg(s.setup_matrix, s.setup_row_ids.empty() ? nullptr : &s.setup_row_ids, *matrix, b, x);
      // BoomerAMG keeps the set-up matrix as its fine level until the next solve replaces it.
      fine_matrix_ = std::move(matrix);
      rebuild_ = s.rebuild_pending;
    }
    iterations_after_rebuild_ = s.iterations_after_rebuild;
  }

  LinearSolveReport solve(const CsrMatrix &A, const std::vector<double> &b, std::vector<double> &x,
                          const std::vector<std::uint64_t> *row_ids) override {
    if (threaded_) return solve_on_threads(A, b, x, row_ids);
    LinearSolveReport report;
    const auto t0 = std::chrono::steady_clock::now();
    const RowMap map = map_rows(A, row_ids);
    std::unique_ptr<HypreMatrix> matrix = hand_over(A, map);
    const HypreVector rhs = map.identity ? HypreVector(b) : HypreVector(map.gather(b));
    HypreVector solution = map.identity ? HypreVector(x) : HypreVector(map.gather(x));
    const auto ta = std::chrono::steady_clock::now();
    if (rebuild_) {
      destroy_amg();
      build_amg(A, row_ids, *matrix, rhs, solution);
      report.preconditioner_rebuilt = true;
    }
    const auto t1 = std::chrono::steady_clock::now();

    HYPRE_Solver krylov = nullptr;
    const bool cg = settings_.method == "cg";
    HYPRE_Int code = 0;
    if (cg) {
      check(HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &krylov), "PCGCreate");
      HYPRE_PCGSetTol(krylov, settings_.tolerance);
      HYPRE_PCGSetMaxIter(krylov, settings_.max_iterations);
      HYPRE_PCGSetTwoNorm(krylov, 1);
      HYPRE_PCGSetRelChange(krylov, 0);
      HYPRE_PCGSetPrecond(krylov, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                          reinterpret_cast<HYPRE_PtrToSolverFcn>(keep_hierarchy), amg_);
      check(HYPRE_ParCSRPCGSetup(krylov, matrix->parcsr(), rhs.par(), solution.par()), "PCGSetup");
      code = HYPRE_ParCSRPCGSolve(krylov, matrix->parcsr(), rhs.par(), solution.par());
      HYPRE_PCGGetNumIterations(krylov, &report.iterations);
      HYPRE_PCGGetFinalRelativeResidualNorm(krylov, &report.relative_residual);
      HYPRE_ParCSRPCGDestroy(krylov);
    } else if (settings_.method == "gmres") {
      // Right-preconditioned (hypre applies A M⁻¹), so the residual it tests is the true one, as
      // BiCGSTAB's; one V-cycle per iteration where BiCGSTAB takes two. Restarted as the threaded one.
      check(HYPRE_ParCSRGMRESCreate(MPI_COMM_SELF, &krylov), "GMRESCreate");
      HYPRE_GMRESSetKDim(krylov, Gmres::restart);
      HYPRE_GMRESSetTol(krylov, settings_.tolerance);
      HYPRE_GMRESSetMaxIter(krylov, settings_.max_iterations);
      HYPRE_GMRESSetPrecond(krylov, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                            reinterpret_cast<HYPRE_PtrToSolverFcn>(keep_hierarchy), amg_);
      check(HYPRE_ParCSRGMRESSetup(krylov, matrix->parcsr(), rhs.par(), solution.par()), "GMRESSetup");
      code = HYPRE_ParCSRGMRESSolve(krylov, matrix->parcsr(), rhs.par(), solution.par());
      HYPRE_GMRESGetNumIterations(krylov, &report.iterations);
      HYPRE_GMRESGetFinalRelativeResidualNorm(krylov, &report.relative_residual);
      HYPRE_ParCSRGMRESDestroy(krylov);
    } else {
      check(HYPRE_ParCSRBiCGSTABCreate(MPI_COMM_SELF, &krylov), "BiCGSTABCreate");
      HYPRE_BiCGSTABSetTol(krylov, settings_.tolerance);
      HYPRE_BiCGSTABSetMaxIter(krylov, settings_.max_iterations);
      HYPRE_BiCGSTABSetPrecond(krylov, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                               reinterpret_cast<HYPRE_PtrToSolverFcn>(keep_hierarchy), amg_);
      check(HYPRE_ParCSRBiCGSTABSetup(krylov, matrix->parcsr(), rhs.par(), solution.par()), "BiCGSTABSetup");
      code = HYPRE_ParCSRBiCGSTABSolve(krylov, matrix->parcsr(), rhs.par(), solution.par());
      HYPRE_BiCGSTABGetNumIterations(krylov, &report.iterations);
      HYPRE_BiCGSTABGetFinalRelativeResidualNorm(krylov, &report.relative_residual);
      HYPRE_ParCSRBiCGSTABDestroy(krylov);
    }
    HYPRE_ClearAllErrors();
    (void)code;  // convergence is judged from the residual below
    if (map.identity) {
      solution.get(x);
    } else {
      std::vector<double> in_setup_order(map.from_setup.size());
      solution.get(in_setup_order);
      for (std::size_t r = 0; r < x.size(); ++r) x[r] = in_setup_order[map.to_setup[r]];
    }
    const auto t2 = std::chrono::steady_clock::now();

    // Judge convergence ourselves: hypre reports a relative norm of 0 for a zero right-hand side.
    report.converged = report.relative_residual <= settings_.tolerance * (1.0 + 1e-6);
    fine_matrix_ = std::move(matrix);  // BoomerAMG keeps a pointer to the last fine-level operator
    return finish(report, t0, ta, t1, t2);
  }

 private:
  using Clock = std::chrono::steady_clock;

  LinearSolveReport finish(LinearSolveReport report, Clock::time_point t0, Clock::time_point ta,
                           Clock::time_point t1, Clock::time_point t2) {
    if (report.preconditioner_rebuilt) iterations_after_rebuild_ = std::max(1, report.iterations);
    rebuild_ = report.iterations > settings_.amg_rebuild_factor * iterations_after_rebuild_ + 1;
    report.transfer_seconds = std::chrono::duration<double>(ta - t0).count();
    report.setup_seconds = std::chrono::duration<double>(t1 - ta).count();
    report.solve_seconds = std::chrono::duration<double>(t2 - t1).count();
    return report;
  }

  /// The Krylov method and the V-cycle on the threads; hypre only builds the hierarchy.
  LinearSolveReport solve_on_threads(const CsrMatrix &A, const std::vector<double> &b, std::vector<double> &x,
                                     const std::vector<std::uint64_t> *row_ids) {
    LinearSolveReport report;
    const auto t0 = Clock::now();
    const RowMap map = map_rows(A, row_ids);
    std::unique_ptr<HypreMatrix> setup_matrix;
    if (rebuild_) setup_matrix = hand_over(A);
    if (!map.identity) {
      in_order(A, map, setup_matrix_, ordered_);
      map.gather(b, ordered_b_);
      map.gather(x, ordered_x_);
    }
    const auto ta = Clock::now();
    if (rebuild_) {
      const std::vector<double> zero(A.rows, 0.0);
      const HypreVector rhs(zero), solution(zero);
      destroy_amg();
      build_amg(A, row_ids, *setup_matrix, rhs, solution);
      fine_matrix_ = std::move(setup_matrix);  // the hierarchy's finest level
      report.preconditioner_rebuilt = true;
    }
    const auto t1 = Clock::now();
    const CsrMatrix &fine = map.identity ? A : ordered_;
    const double *rhs = map.identity ? b.data() : ordered_b_.data();
    double *solution = map.identity ? x.data() : ordered_x_.data();
    cycle_.use_fine(fine);
    const KrylovResult k = krylov_->solve(
        fine, rhs, solution, [&](const double *v, double *z, double *Az) { cycle_.apply(v, z, Az); }, settings_.tolerance,
        settings_.max_iterations);
    if (!map.identity)
      for (std::size_t r = 0; r < x.size(); ++r) x[r] = ordered_x_[map.to_setup[r]];
    const auto t2 = Clock::now();
    report.iterations = k.iterations;
    report.relative_residual = k.relative_residual;
    report.converged = k.converged;
    return finish(report, t0, ta, t1, t2);
  }

  std::unique_ptr<HypreMatrix> hand_over(const CsrMatrix &A, const RowMap &map = RowMap{}) const {
    if (settings_.transfer == "ij") return std::make_unique<IjMatrix>(A, map, setup_matrix_);
    return std::make_unique<DirectParCsrMatrix>(A, map, setup_matrix_);
  }

  /// Where A's rows sit in the hierarchy; the identity, with a rebuild due, if it cannot be kept.
  RowMap map_rows(const CsrMatrix &A, const std::vector<std::uint64_t> *row_ids) {
    std::optional<RowMap> matched;
    if (!rebuild_) matched = match_rows(A, row_ids);
    if (!matched) rebuild_ = true;
    return rebuild_ ? RowMap{} : *matched;
  }

  /// Where A's rows sit in the hierarchy; none if some row is new to it.
  std::optional<RowMap> match_rows(const CsrMatrix &A, const std::vector<std::uint64_t> *row_ids) {
    if (!row_ids || setup_ids_.empty()) return A.rows == rows_ ? std::optional<RowMap>(RowMap{}) : std::nullopt;
    if (row_ids->size() != static_cast<std::size_t>(A.rows))
      throw std::logic_error("hypre solver: one global id per row expected");
    if (A.rows > rows_) return std::nullopt;
    if (A.rows == rows_ && *row_ids == setup_ids_) return RowMap{};
    // The rows change only when particles enter or leave: between two exchanges every solve has
    // the rows of the last.
    if (!matched_ids_.empty() && *row_ids == matched_ids_) return matched_;
    RowMap map;
    map.identity = false;
    map.to_setup.resize(A.rows);
    map.from_setup.assign(rows_, -1);
    for (int r = 0; r < A.rows; ++r) {
      const std::uint64_t id = (*row_ids)[r];
      const auto it = std::lower_bound(setup_order_.begin(), setup_order_.end(), std::make_pair(id, 0));
      if (it == setup_order_.end() || it->first != id) return std::nullopt;
      map.to_setup[r] = it->second;
      map.from_setup[it->second] = r;
    }
    matched_ids_ = *row_ids;
    matched_ = map;
    return map;
  }

  void build_amg(const CsrMatrix &A, const std::vector<std::uint64_t> *row_ids, const HypreMatrix &matrix,
                 const HypreVector &rhs, const HypreVector &solution) {
    amg_ = create_boomeramg();
    check(HYPRE_BoomerAMGSetup(amg_, matrix.parcsr(), rhs.par(), solution.par()), "BoomerAMGSetup");
    if (threaded_) cycle_.rebuild(hierarchy_of(amg_));
    rows_ = A.rows;
    setup_matrix_ = A;
    setup_ids_.clear();
    setup_order_.clear();
    matched_ids_.clear();
    if (row_ids && row_ids->size() == static_cast<std::size_t>(A.rows)) {
      setup_ids_ = *row_ids;
      setup_order_.reserve(A.rows);
      for (int r = 0; r < A.rows; ++r) setup_order_.emplace_back(setup_ids_[r], r);
      std::sort(setup_order_.begin(), setup_order_.end());
    }
  }

  void destroy_amg() {
    cycle_.clear();  // it points into the hierarchy and the set-up matrix
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    amg_ = nullptr;
    fine_matrix_.reset();
  }

  LinearSolverSettings settings_;
  std::unique_ptr<KrylovMethod> krylov_;  ///< on the threads; null: hypre's own iterations
  bool threaded_ = false;
  AmgVCycle cycle_;
  CsrMatrix ordered_;  ///< the matrix of a solve in the hierarchy's row order (kept: its storage is reused)
  std::vector<double> ordered_b_, ordered_x_;
  HYPRE_Solver amg_ = nullptr;
  std::unique_ptr<HypreMatrix> fine_matrix_;
  CsrMatrix setup_matrix_;
  std::vector<std::uint64_t> setup_ids_;                    ///< the global id of each hierarchy row
  std::vector<std::pair<std::uint64_t, int>> setup_order_;  ///< (id, hierarchy row), by id
  std::vector<std::uint64_t> matched_ids_;                  ///< the rows of the last map to the hierarchy
  RowMap matched_;
  int rows_ = -1;
  bool rebuild_ = true;
  int iterations_after_rebuild_ = 1;
};

}  // namespace

std::unique_ptr<LinearSolver> make_hypre_solver(const LinearSolverSettings &settings) {
  return std::make_unique<HypreAmgSolver>(settings);
}

struct BoomerAmg::Setup {
  explicit Setup(const CsrMatrix &A) : matrix(A, RowMap{}, CsrMatrix{}), zero(A.rows, 0.0) {}
  ~Setup() {
    if (amg) HYPRE_BoomerAMGDestroy(amg);
  }
  DirectParCsrMatrix matrix;
  std::vector<double> zero;
  HYPRE_Solver amg = nullptr;
};

BoomerAmg::BoomerAmg(const CsrMatrix &A) {
  ensure_mpi();
  setup_ = std::make_unique<Setup>(A);
  const HypreVector rhs(setup_->zero), solution(setup_->zero);
  setup_->amg = create_boomeramg();
  check(HYPRE_BoomerAMGSetup(setup_->amg, setup_->matrix.parcsr(), rhs.par(), solution.par()), "BoomerAMGSetup");
}

BoomerAmg::~BoomerAmg() = default;

AmgHierarchy BoomerAmg::hierarchy() const { return hierarchy_of(setup_->amg); }

std::vector<double> BoomerAmg::cycle(const std::vector<double> &f) const {
  const HypreVector rhs(f), u(setup_->zero);
  check(HYPRE_BoomerAMGSolve(setup_->amg, setup_->matrix.parcsr(), rhs.par(), u.par()), "BoomerAMGSolve");
  std::vector<double> out(f.size());
  u.get(out);
  return out;
}

}  // namespace isph
