#pragma once
// The PPE (formulation §8.2, §8.5), one row per fluid particle, assembled row by row into CSR:
//
//     Σ_j c_ij (p_i − p_j) = −V_i (ρ_0/Δt) (1 + Δt c_i) RHS_i ,   c_ij = V_i V_j g(r_ij)  (ppe/laplacian.hpp),
//
// i.e. the Laplacian equation multiplied by −V_i (symmetric in the fluid–fluid part), with the drag
// factor of the drag-consistent projection (porous/drag.hpp) on the source. Neighbours with known
// pressure move to the right-hand side: surface particles (p_s) and the hydrostatic offsets β_b of
// boundary particles, whose unknown part Σ ω_bf p_f is substituted into the row (so rows near walls
// reach one support further and the matrix is not symmetric: BiCGSTAB, not CG). Surface, isolated
// and band particles keep identity rows, so the dimension does not change with the surface.
//
// First-moment consistency [derived]: where the stencil is one-sided (under the free surface, at
// irregular particles and interfaces) Σ_j c_ij (p_j − p_i) of a linear field is m_i·∇p with
// m_i = Σ_j V_j c_ij r_ij, not 0. Subtracting m_i·∇p with the steady-state gradient of the momentum
// equation, ρ_0 (g + a_drag), makes hydrostatic pressure (and the pressure of uniform seepage) an
// exact discrete solution. The particle's own acceleration is not used: fed back through this term,
// a spurious acceleration at an interface amplifies itself.
#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

#include "isph/neighbours/nearly_sorted.hpp"
#include "isph/ppe/csr_matrix.hpp"
#include "isph/ppe/laplacian.hpp"
#include "isph/step/step_state.hpp"

namespace isph {

template <int dim>
class PressureEquation {
 public:
  /// A row whose own net coefficient is below this fraction of its diagonal has no equation: a
  /// particle whose only pressure neighbours are walls extrapolating from itself (one that slipped
  /// into a wall, or a lone particle on it). It gets p = 0, like a splash.
  static constexpr double no_equation_fraction = 1e-12;

  PressureEquation(const StepContext<dim> &context, const LaplacianCoefficient<dim> &laplacian);

  /// Assembles the system of the predicted state; the initial guess is p^k (warm start).
  void assemble(const StepView<dim> &view);

  const CsrMatrix &matrix() const { return matrix_; }
  const std::vector<double> &rhs() const { return rhs_; }
  /// The global id of each row's particle (the linear solver follows rows across re-sorts by it).
  const std::vector<std::uint64_t> &row_ids() const { return row_ids_; }
  std::vector<double> &solution() { return solution_; }
  /// Writes the solution to the fluid particles' pressures.
  void scatter_solution(std::vector<double> &pressure) const;

 private:
  /// Per-thread assembly buffers, kept between steps so that their memory is reused (fresh
  /// allocations of this size cost page faults comparable to the assembly itself). Cache-line
  /// aligned: each thread writes its vectors' headers at every entry, and neighbouring buffers on
  /// one line made the assembly at 10^5 on 2 threads 30 ms instead of 20 in some processes (as
  /// malloc happened to place the array).
  struct alignas(64) RowBuffer {
    std::vector<int> columns, lengths, slot, touched;
    std::vector<double> values, value;
    std::vector<std::pair<int, double>> entries;
    int row_entries = 0;   ///< the current row's: touched[0, row_entries), value[0, row_entries)
    int diagonal = -1;     ///< the current row's entry of its own column, while it appends directly
    bool slotted = false;  ///< the current row finds its entries by column (it reached a wall's stencil)
    /// Room for any row of a matrix with `rows` rows (its columns are distinct), so that adding an
    /// entry never grows a vector: a call in the pair loop made it keep its sums on the stack.
    void prepare(int rows) {
      if (slot.size() < static_cast<std::size_t>(rows)) slot.resize(rows, -1);  // reset to −1 after each row
      if (touched.size() < static_cast<std::size_t>(rows)) {
        touched.resize(rows);
        value.resize(rows);
      }
      row_entries = 0;
    }
    /// Adds v to the row's entry in `column`. Until the row reaches a wall its columns are distinct
    /// (its fluid neighbours and itself), so an entry is appended as it comes; a wall's stencil can
    /// repeat a column, so from then on the row finds its entries through `slot`. Either way an
    /// entry is its running sum from 0 in the order its terms came.
    void add(int column, double v) {
      if (!slotted) {
        touched[row_entries] = column;
        value[row_entries++] = 0.0 + v;
        return;
      }
      int &s = slot[column];
      if (s < 0) {
        s = row_entries++;
        touched[s] = column;
        value[s] = 0.0;
      }
      value[s] += v;
    }
    /// Before the first of a wall's stencil entries: the row's entries so far get their slots.
    void use_slots() {
      if (slotted) return;
      for (int k = 0; k < row_entries; ++k) slot[touched[k]] = k;
      slotted = true;
    }
    /// The current row's entry of `column`, which it has.
    double &entry(int column) { return value[slotted ? slot[column] : diagonal]; }
    /// Appends the row, sorted by column (a canonical row, as Eigen and hypre prefer). The columns
    /// arrive sorted where the row has no wall (the neighbour list ascends, rows follow particle
    /// order and the diagonal's entry is made where it belongs), else nearly sorted (the wall
    /// stencils' new columns), so an insertion sort does it in about one pass; a row with more
    /// adjacent descents goes to std::sort (the same result: columns are unique).
    static constexpr int max_descents_for_insertion = 8;
    void finish_row() {
      const std::size_t n = row_entries;
      if (!std::is_sorted(touched.begin(), touched.begin() + n)) {  // sorted in place, by pairs
        entries.resize(n);
        for (std::size_t k = 0; k < n; ++k) entries[k] = {touched[k], value[k]};
        sort_nearly_sorted(entries.begin(), entries.end(), max_descents_for_insertion);
        for (std::size_t k = 0; k < n; ++k) std::tie(touched[k], value[k]) = entries[k];
      }
      columns.insert(columns.end(), touched.begin(), touched.begin() + n);
      values.insert(values.end(), value.begin(), value.begin() + n);
      if (slotted)
        for (std::size_t k = 0; k < n; ++k) slot[touched[k]] = -1;
      lengths.push_back(static_cast<int>(n));
      row_entries = 0;
      diagonal = -1;
      slotted = false;
    }
  };

  void number_rows(const ParticleSet<dim> &particles);
  void split_by_work(const StepView<dim> &view, int threads, std::vector<int> &block_first) const;
  void assemble_block(const StepView<dim> &view, int first, int last, RowBuffer &buffer);
  void assemble_interior_row(const StepView<dim> &view, int row, RowBuffer &buffer);
  void make_identity_row(int row, double pressure, RowBuffer &buffer);
  void concatenate(const std::vector<int> &block_first, int thread, const RowBuffer &buffer);
  void pin_floating_components(const StepView<dim> &view);

  const StepContext<dim> &context_;
  LaplacianCoefficient<dim> laplacian_;
  double identity_scale_;  ///< diagonal of identity rows: V_0² Σ_lattice c_ij/V_j, like an interior row's
  std::vector<int> row_of_;
  std::vector<std::uint32_t> particle_of_row_;
  std::vector<std::uint64_t> row_ids_;
  CsrMatrix matrix_;
  std::vector<double> rhs_, solution_;
  std::vector<std::uint8_t> anchored_;  ///< the row sees a known pressure (directly or via a wall)
  std::vector<RowBuffer> buffers_;
  std::vector<std::uint8_t> reached_;  ///< pin_floating_components' marks, kept between steps
  std::vector<int> reach_stack_;
};

}  // namespace isph
