// hypre BoomerAMG-preconditioned PCG / BiCGSTAB / GMRES with the AMG hierarchy reused across steps.
//
// BoomerAMG's solve takes the fine-level operator from its argument, so a hierarchy built for an
// earlier matrix of the same size still smooths with the current matrix; only the coarse levels
// are old. The Krylov method is given a no-op preconditioner set-up so that it never rebuilds the
// hierarchy by itself; this class decides when to (see linear_solver.hpp).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include "isph/ppe/linear_solver.hpp"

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

/// The PPE matrix as hypre's ParCSR object, whichever way it was handed over.
class HypreMatrix {
 public:
  virtual ~HypreMatrix() = default;
  virtual HYPRE_ParCSRMatrix parcsr() const = 0;
};

/// One process owns every row: the matrix is ParCSR's diagonal block, copied row by row into the
/// arrays hypre allocates, each row's diagonal entry first (the IJ interface's order, which the
/// smoothers rely on), the others in the order given. No off-process block.
class DirectParCsrMatrix final : public HypreMatrix {
 public:
  explicit DirectParCsrMatrix(const CsrMatrix &A) {
    HYPRE_BigInt starts[2] = {0, A.rows};
    matrix_ = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, A.rows, A.rows, starts, starts, 0, A.nonzeros(), 0);
    if (!matrix_) throw std::runtime_error("hypre: ParCSRMatrixCreate failed");
    check(hypre_ParCSRMatrixInitialize(matrix_), "ParCSRMatrixInitialize");
    hypre_CSRMatrix *diag = hypre_ParCSRMatrixDiag(matrix_);
    HYPRE_Int *row_offsets = hypre_CSRMatrixI(diag), *columns = hypre_CSRMatrixJ(diag);
    HYPRE_Complex *values = hypre_CSRMatrixData(diag);
    std::copy(A.row_offsets.begin(), A.row_offsets.end(), row_offsets);
#pragma omp parallel for schedule(static) if (A.rows >= 20000)
    for (int r = 0; r < A.rows; ++r) {
      const int begin = A.row_offsets[r], end = A.row_offsets[r + 1];
      int k = begin;
      for (int e = begin; e < end; ++e)
        if (A.columns[e] == r) {
          columns[k] = r;
          values[k++] = A.values[e];
        }
      for (int e = begin; e < end; ++e)
        if (A.columns[e] != r) {
          columns[k] = A.columns[e];
          values[k++] = A.values[e];
        }
    }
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

class IjMatrix final : public HypreMatrix {
 public:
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
  explicit HypreAmgSolver(const LinearSolverSettings &s) : settings_(s) {
    ensure_mpi();
    check(HYPRE_Init(), "Init");
  }
  ~HypreAmgSolver() override { destroy_amg(); }

  void invalidate() override { rebuild_ = true; }

  LinearSolverState state() const override { return {setup_matrix_, iterations_after_rebuild_, rebuild_}; }

  void restore(const LinearSolverState &s) override {
    destroy_amg();
    rebuild_ = true;
    if (s.setup_matrix.rows > 0) {
      std::unique_ptr<HypreMatrix> matrix = hand_over(s.setup_matrix);
      const std::vector<double> zero(s.setup_matrix.rows, 0.0);
      const HypreVector b(zero), x(zero);
      build_amg(s.setup_matrix, *matrix, b, x);
      // BoomerAMG keeps the set-up matrix as its fine level until the next solve replaces it.
      fine_matrix_ = std::move(matrix);
      rebuild_ = s.rebuild_pending;
    }
    iterations_after_rebuild_ = s.iterations_after_rebuild;
  }

  LinearSolveReport solve(const CsrMatrix &A, const std::vector<double> &b, std::vector<double> &x) override {
    LinearSolveReport report;
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<HypreMatrix> matrix = hand_over(A);
    HypreVector rhs(b), solution(x);
    const auto ta = std::chrono::steady_clock::now();
    if (A.rows != rows_) rebuild_ = true;
    if (rebuild_) {
      destroy_amg();
      build_amg(A, *matrix, rhs, solution);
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
      // BiCGSTAB's; one V-cycle per iteration where BiCGSTAB takes two. Restarted every 30.
      check(HYPRE_ParCSRGMRESCreate(MPI_COMM_SELF, &krylov), "GMRESCreate");
      HYPRE_GMRESSetKDim(krylov, 30);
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
    solution.get(x);
    const auto t2 = std::chrono::steady_clock::now();

    // Judge convergence ourselves: hypre reports a relative norm of 0 for a zero right-hand side.
    report.converged = report.relative_residual <= settings_.tolerance * (1.0 + 1e-6);
    if (report.preconditioner_rebuilt) iterations_after_rebuild_ = std::max(1, report.iterations);
    rebuild_ = report.iterations > settings_.amg_rebuild_factor * iterations_after_rebuild_ + 1;
    fine_matrix_ = std::move(matrix);  // BoomerAMG keeps a pointer to the last fine-level operator
    report.transfer_seconds = std::chrono::duration<double>(ta - t0).count();
    report.setup_seconds = std::chrono::duration<double>(t1 - ta).count();
    report.solve_seconds = std::chrono::duration<double>(t2 - t1).count();
    return report;
  }

 private:
  std::unique_ptr<HypreMatrix> hand_over(const CsrMatrix &A) const {
    if (settings_.transfer == "ij") return std::make_unique<IjMatrix>(A);
    return std::make_unique<DirectParCsrMatrix>(A);
  }

  void build_amg(const CsrMatrix &A, const HypreMatrix &matrix, const HypreVector &rhs, const HypreVector &solution) {
    check(HYPRE_BoomerAMGCreate(&amg_), "BoomerAMGCreate");
    HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
    HYPRE_BoomerAMGSetMaxIter(amg_, 1);  // one V-cycle per preconditioner application
    HYPRE_BoomerAMGSetTol(amg_, 0.0);
    HYPRE_BoomerAMGSetCoarsenType(amg_, 10);  // HMIS
    HYPRE_BoomerAMGSetInterpType(amg_, 6);    // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(amg_, 4);
    HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.25);
    HYPRE_BoomerAMGSetRelaxType(amg_, 6);  // hybrid symmetric Gauss–Seidel
    HYPRE_BoomerAMGSetNumSweeps(amg_, 1);
    check(HYPRE_BoomerAMGSetup(amg_, matrix.parcsr(), rhs.par(), solution.par()), "BoomerAMGSetup");
    rows_ = A.rows;
    setup_matrix_ = A;
  }

  void destroy_amg() {
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    amg_ = nullptr;
    fine_matrix_.reset();
  }

  LinearSolverSettings settings_;
  HYPRE_Solver amg_ = nullptr;
  std::unique_ptr<HypreMatrix> fine_matrix_;
  CsrMatrix setup_matrix_;
  int rows_ = -1;
  bool rebuild_ = true;
  int iterations_after_rebuild_ = 1;
};

}  // namespace

std::unique_ptr<LinearSolver> make_hypre_solver(const LinearSolverSettings &settings) {
  return std::make_unique<HypreAmgSolver>(settings);
}

}  // namespace isph
