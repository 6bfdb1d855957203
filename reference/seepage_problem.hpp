#pragma once
// Steady unconfined Darcy–Forchheimer seepage through a zoned dam: the continuum reference of
// seepage-reference.md, in the style of the deal.II tutorials (step-6, step-15, step-41, step-77).
//
// The unknown is the piezometric head h on a fixed, zone-aligned quadrilateral mesh of the porous
// body (seepage-reference §1). The Darcy flux is
//
//     U = −k_r(ψ) K_F(|∇h|) ∇h ,    ψ = h − z ,    ∇·U = f  (f = 0 except for manufactured tests),
//
// with the closed-form Forchheimer conductivity K_F (§3.1) of each zone's (a, b) and the
// regularised relative conductivity k_r (§4.1) that switches off the unsaturated zone above the
// phreatic line ψ = 0. Boundary conditions (§5.1, §6): h = H1 on the upstream face below the
// reservoir level, h = H2 on the downstream face below the tailwater, a Signorini seepage face
// (h ≤ z, outflow ≥ 0, complementary) above the tailwater, no flow elsewhere.
//
// The verbs, called in this order by run():
//   setup_system()  DoFs, hanging-node constraints, sparsity, the boundary DoF sets (§10);
//   assemble()      the residual R(h)(v) = ∫ k_r K_F ∇h·∇v − f v and its linearisation (§3.2, §3.3);
//   solve()         continuation in (b, ε, δ) (§3.4) × seepage-face active set (§5.2) × Newton with
//                   line search and a Picard fallback (seepage_solve.cpp), inside a secant search for
//                   H1 when the case prescribes a discharge instead (§7.2, upstream_level.cpp);
//   refine()        Kelly indicator + phreatic-line and exit-point markers, SolutionTransfer (§8.4,
//                   seepage_refine.cpp);
//   output()        VTU, samples at points, the phreatic line (seepage_output.cpp).
#include <array>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include "coupling/case/case.hpp"
#include "reference/constitutive.hpp"
#include "reference/seepage.hpp"

namespace isph::reference {

/// How the nonlinear residual is linearised for one step (seepage-reference §3.2, §3.3).
enum class Linearisation {
  picard,         ///< secant: ∫ k_r K_F ∇δ·∇v (SPD, linearly convergent)
  newton_lagged,  ///< ∫ k_r T(∇h) ∇δ·∇v, k_r lagged (SPD)
  newton,         ///< full Jacobian: + ∫ k_r'(ψ) δ K_F ∇h·∇v (non-symmetric)
};

/// Data for verification problems that are not dams (seepage-reference §9, V2): the head on the
/// whole boundary is prescribed and a source f drives the flow.
template <int dim>
struct ManufacturedData {
  const dealii::Function<dim> *boundary_head = nullptr;  ///< h on ∂Ω (every boundary DoF)
  const dealii::Function<dim> *source = nullptr;         ///< f in −∇·(k_r K_F ∇h) = f
  RelativeConductivity relative_conductivity{1.0, 1.0};  ///< fixed k_r (ε = 1: k_r ≡ 1)
};

template <int dim>
class SeepageProblem {
 public:
  /// Reads what the reference needs from the case (closure coefficients per material, levels,
  /// continuation settings); throws CaseError for a case it cannot solve.
  SeepageProblem(const Case &c, std::ostream *progress = nullptr);
  /// The same for a manufactured problem on the case's porous body (no levels needed).
  SeepageProblem(const Case &c, const ManufacturedData<dim> &manufactured, std::ostream *progress = nullptr);

  /// make_grid, then per adaptive cycle: (refine,) setup_system, solve; records the summary.
  void run();

  // ------------------------------------------------------------------------------------------
  // The verbs.
  /// The zone mesh of the case's porous regions, globally refined `reference.global_refinements` times.
  void make_grid();
  /// DoFs, constraints, sparsity and boundary roles on the current mesh.
  void setup_system();
  /// seepage-reference §8.2: h linear in x from H1 to H2 (zero for manufactured problems).
  void initial_guess();
  /// Assembles at `head`: the residual (always) and, with a linearisation, its matrix.
  void assemble(const dealii::Vector<double> &head, const Linearisation *linearisation);
  void solve();
  void refine();
  void output_vtu(std::ostream &out) const;

  // ------------------------------------------------------------------------------------------
  // Results and sampling (seepage_output.cpp).
  const SeepageSummary &summary() const { return summary_; }
  /// h at points; boundary points are found (tolerance ladder in reference coordinates, clamped
  /// into the cell: seepage-reference §12.10); NaN for points outside the body.
  std::vector<double> head_at(const std::vector<dealii::Point<dim>> &points) const;
  std::vector<double> pressure_head_at(const std::vector<dealii::Point<dim>> &points) const;
  std::vector<dealii::Point<dim>> phreatic_line() const;
  double free_surface_elevation(double x) const;

  // For tests and drivers.
  const dealii::DoFHandler<dim> &dof_handler() const { return dof_handler_; }
  const dealii::Vector<double> &solution() const { return solution_; }
  dealii::Vector<double> &solution() { return solution_; }
  const dealii::Mapping<dim> &mapping() const { return mapping_; }
  /// R condensed by the hanging nodes (after assemble): entries at Dirichlet DoFs are reactions.
  const dealii::Vector<double> &residual() const { return residual_; }
  const dealii::SparseMatrix<double> &system_matrix() const { return system_matrix_; }
  /// Hanging nodes and the current Dirichlet rows, homogeneous (the constraints of a Newton update).
  const dealii::AffineConstraints<double> &update_constraints() const { return update_constraints_; }
  /// Fixes the regularisation and the fraction of b (1: Forchheimer, 0: Darcy) of assemble()
  /// (normally set by solve() along the continuation).
  void set_regularisation(const RelativeConductivity &kr, double forchheimer);
  /// Head-loss coefficients a, b of a material (index of the case's materials).
  const HeadLossCoefficients &coefficients(unsigned material) const { return coefficients_.at(material); }
  /// Replaces the zones' constant (a, b) by a field of position, e.g. the particles' kernel-smoothed
  /// porosity (seepage-reference §12.7); set before run(). Where the field has no resistance (a ≤ 0:
  /// beyond the reach of the particles' skeleton) the zone's constants stay.
  void set_resistance_field(std::function<HeadLossCoefficients(const dealii::Point<dim> &)> field) {
    resistance_field_ = std::move(field);
  }
  /// (a, b) at a point of a cell of `material`: the field if one is set, else the zone's constants.
  HeadLossCoefficients resistance_at(unsigned material, const dealii::Point<dim> &point) const {
    if (resistance_field_) {
      const HeadLossCoefficients m = resistance_field_(point);
      if (m.a > 0.0) return m;
    }
    return coefficients_.at(material);
  }
  /// Upstream level H1 for the next solve (discharge-driven cases search it themselves).
  void set_upstream_level(double level);

 private:
  /// What a DoF is for the boundary conditions of §5.1.
  enum class Role : unsigned char {
    free,        ///< interior or natural (no-flow) boundary
    reservoir,   ///< upstream face below H1: h = H1
    tailwater,   ///< downstream face below H2: h = H2
    seepage,     ///< downstream face above H2: Signorini candidate (h = z when active)
    prescribed,  ///< manufactured problems: h given on the whole boundary
  };
  struct Stage {
    RelativeConductivity kr;
    double forchheimer;  ///< fraction of b
    double tolerance;
  };
  /// A converged state to continue from.
  struct State {
    dealii::Vector<double> solution;
    std::vector<bool> active;
    Stage stage;
  };

  // Set-up, boundary values, the linear solve, the summary (seepage_problem.cpp).
  void read_case();
  void classify_dofs();
  void apply_boundary_values();
  bool update_cut_cells();
  /// min and max of ψ = h − z over the nodes (support points) of a cell.
  std::pair<double, double> nodal_pressure_head_range(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell) const;
  void solve_linear_system();
  /// (a, b) at the quadrature points of `fe_values` on `cell` (`fine`: the cut-cell rule), cached.
  const std::vector<HeadLossCoefficients> &cell_coefficients(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                                                             const dealii::FEValues<dim> &fe_values, bool fine) const;
  void record_cycle(int cycle);

  // The nonlinear solve and its continuation (seepage_solve.cpp).
  /// Where a solve starts: nothing (the initial guess), the previous cycle's transferred solution
  /// (or a solution of this cycle through a wider ramp), or a converged solution of this cycle
  /// (the upstream-level search).
  enum class Path { from_scratch, from_previous_cycle, final_only };
  Path next_path() const;
  RelativeConductivity regularisation(double epsilon, double delta) const;
  double cycle_delta(int cycle) const;
  std::vector<Stage> stages(Path path) const;
  void solve_for_level(Path path);
  void solve_stage(const Stage &stage, int stage_index, bool may_stall);
  void continue_to(const Stage &target, int stage_index, std::optional<State> &last, int depth);
  int newton(double tolerance, int stage_index, int active_set_iteration, bool may_stall);
  double relative_residual() const;
  void progress_line(const IterationRecord &r) const;

  // The discharge and the upstream-level search (upstream_level.cpp).
  void find_upstream_level();
  /// H1(q) of the 1-D Forchheimer–Dupuit model (V5) that starts the level search (§7.2).
  std::function<double(double)> upstream_level_model() const;
  double solve_at_level(double level);
  void measure_discharge();
  double body_width_at(double z) const;

  // Refinement (seepage_refine.cpp) and sampling (seepage_output.cpp).
  dealii::Point<dim> exit_point() const;
  /// Top of the body on the vertical through x (NaN if x misses it).
  double body_top_at(double x) const;
  /// The active cell and reference point containing p (boundary points included), or none.
  std::optional<std::pair<typename dealii::DoFHandler<dim>::active_cell_iterator, dealii::Point<dim>>> locate(
      const dealii::Point<dim> &p, typename dealii::Triangulation<dim>::active_cell_iterator &hint) const;

  Case case_;
  std::ostream *progress_;
  std::optional<ManufacturedData<dim>> manufactured_;
  std::vector<HeadLossCoefficients> coefficients_;  ///< (a, b) per material (closure registry)
  std::function<HeadLossCoefficients(const dealii::Point<dim> &)> resistance_field_;  ///< empty: sharp zones
  /// (a, b) per active cell at the quadrature points of the coarse [0] and the cut-cell rule [1].
  mutable std::array<std::vector<std::vector<HeadLossCoefficients>>, 2> field_cache_;
  bool level_from_discharge_ = false;
  double target_discharge_ = 0.0;
  double upstream_level_ = 0.0, tailwater_level_ = 0.0;
  double crest_level_ = 0.0;  ///< top of the upstream face: H1 above it overtops the body

  dealii::Triangulation<dim> triangulation_;
  dealii::MappingQ<dim> mapping_;
  dealii::FE_Q<dim> fe_;
  dealii::DoFHandler<dim> dof_handler_;
  std::unique_ptr<dealii::GridTools::Cache<dim>> cache_;

  dealii::AffineConstraints<double> hanging_constraints_;
  dealii::AffineConstraints<double> update_constraints_;  ///< hanging + homogeneous Dirichlet (Newton updates)
  dealii::SparsityPattern sparsity_pattern_;
  dealii::SparseMatrix<double> system_matrix_;
  dealii::Vector<double> solution_, update_, system_rhs_, residual_, diagonal_;
  std::vector<dealii::Point<dim>> support_points_;
  std::vector<Role> role_;
  std::vector<bool> active_;  ///< seepage DoFs where h = z is imposed (the active set)
  std::vector<bool> cut_cell_;  ///< cells integrated with the fine rule (the k_r ramp may cross them)
  std::vector<dealii::types::global_dof_index> upstream_dofs_, downstream_dofs_;

  RelativeConductivity kr_{1.0, 1.0};
  double forchheimer_ = 1.0;  ///< fraction of b in use (the continuation switches it on)
  bool solved_once_ = false;
  int cycle_ = 0, solved_cycle_ = -1, level_iteration_ = 0;
  SeepageSummary summary_;
};

}  // namespace isph::reference
