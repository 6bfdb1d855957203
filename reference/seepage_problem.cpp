// The seepage reference: construction from the case, the mesh and the system, boundary values, assembly,
// the linear solve and run() (seepage-reference §1, §3.2, §3.3, §5.1, §8, §10). Elsewhere: the nonlinear solve
// (seepage_solve.cpp), the level search (upstream_level.cpp), refinement (seepage_refine.cpp), output.
#include "reference/seepage_problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>

#include "coupling/discretisation/zone_mesh.hpp"
#include "reference/seepage_internal.hpp"
#include "reference/zone_triangulation.hpp"

namespace isph::reference {

using namespace dealii;
using internal::format;

// ----------------------------------------------------------------------------------------------
// Construction: what the reference takes from the case.
// ----------------------------------------------------------------------------------------------

template <int dim>
SeepageProblem<dim>::SeepageProblem(const Case &c, std::ostream *progress)
    : case_(c), progress_(progress), mapping_(1), fe_(c.reference.degree), dof_handler_(triangulation_) {
  read_case();
  // The levels (seepage-reference §5.1, §6, §7.2): H1 given, or searched for the inflow's q.
  const Boundaries &b = case_.boundaries;
  tailwater_level_ = b.tailwater_level;
  if (b.reservoir_level) {
    upstream_level_ = *b.reservoir_level;
    if (upstream_level_ < tailwater_level_)
      case_.fail("boundaries.reservoir_level", "the reservoir level " + format(upstream_level_) +
                                                   " m lies below the tailwater level " + format(tailwater_level_) +
                                                   " m; the reference needs H1 ≥ H2");
  } else if (b.inflow) {
    level_from_discharge_ = true;
    target_discharge_ = b.inflow->unit_discharge;
  } else {
    case_.fail("boundaries.reservoir_level",
               "the continuum reference needs boundaries.reservoir_level or boundaries.inflow.unit_discharge");
  }
}

template <int dim>
SeepageProblem<dim>::SeepageProblem(const Case &c, const ManufacturedData<dim> &manufactured, std::ostream *progress)
    : case_(c), progress_(progress), manufactured_(manufactured), mapping_(1), fe_(c.reference.degree),
      dof_handler_(triangulation_) {
  read_case();
}

template <int dim>
void SeepageProblem<dim>::read_case() {
  // Gravity points down the last coordinate: z = x_{dim−1} is the elevation of ψ = h − z.
  const Vec2 &g = case_.gravity;
  if (g.x() != 0.0 || !(g.y() < 0.0))
    case_.fail("gravity", "the continuum reference needs gravity along −y (z up), found [" + format(g.x()) + ", " +
                              format(g.y()) + "]");
  // One source of truth for (a, b): the closure registry at each material's porosity (§2.1).
  for (const Material &m : case_.materials) {
    const Resistance r = evaluate_resistance(*m.closure, m.parameters, m.porosity, m.d50,
                                             case_.fluid.kinematic_viscosity, -g.y());
    coefficients_.push_back(r.head);
  }
  for (const Region &r : case_.regions)
    if (r.kind == RegionKind::porous && !(coefficients_[r.material].a > 0.0))
      case_.fail("materials." + case_.materials[r.material].name + ".porosity",
                 "the continuum reference needs a finite conductivity (porosity below 1) in region '" + r.name + "'");
}

template <int dim>
void SeepageProblem<dim>::set_regularisation(const RelativeConductivity &kr, double forchheimer) {
  kr_ = kr;
  forchheimer_ = forchheimer;
}

// ----------------------------------------------------------------------------------------------
// The mesh and the system.
// ----------------------------------------------------------------------------------------------

template <int dim>
void SeepageProblem<dim>::make_grid() {
  // The zone-aligned quadrilateral mesh of all porous regions (seepage-reference §1, §8.1):
  // material_id = material index, boundary_id = BoundaryKind (coupling/discretisation/zone_mesh.hpp).
  if constexpr (dim == 2) {
    build_zone_triangulation(make_zone_mesh(case_, case_.reference.mesh_size), triangulation_);
  } else {
    throw std::logic_error("SeepageProblem: only 2-D zone meshes are generated so far");
  }
  triangulation_.refine_global(case_.reference.global_refinements);
  cache_ = std::make_unique<GridTools::Cache<dim>>(triangulation_, mapping_);

  // The top of the upstream face: a reservoir above it overtops the body.
  crest_level_ = -std::numeric_limits<double>::infinity();
  for (const auto &cell : triangulation_.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == static_cast<types::boundary_id>(BoundaryKind::upstream))
        for (const auto v : cell->face(f)->vertex_indices())
          crest_level_ = std::max(crest_level_, cell->face(f)->vertex(v)[dim - 1]);
  if (manufactured_ && !std::isfinite(crest_level_)) crest_level_ = 0.0;
  if (!std::isfinite(crest_level_))
    case_.fail("regions", "the porous body has no upstream face (outward normal pointing upstream) for the reservoir");
}

template <int dim>
void SeepageProblem<dim>::setup_system() {
  dof_handler_.distribute_dofs(fe_);
  for (auto &cache : field_cache_) cache.assign(dof_handler_.get_triangulation().n_active_cells(), {});
  const auto n = dof_handler_.n_dofs();
  support_points_.resize(n);  // the vector overload expects the size
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support_points_);

  // Constraints in the order of seepage-reference §12.10: hanging nodes first; the Dirichlet rows
  // (which change with H1 and the active set) are added per solve in apply_boundary_values().
  hanging_constraints_.clear();
  DoFTools::make_hanging_node_constraints(dof_handler_, hanging_constraints_);
  hanging_constraints_.close();

  // One sparsity pattern for every constraint set: keep the constrained entries.
  DynamicSparsityPattern dsp(n);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, hanging_constraints_, /*keep_constrained_dofs=*/true);
  sparsity_pattern_.copy_from(dsp);
  system_matrix_.reinit(sparsity_pattern_);
  for (Vector<double> *v : {&solution_, &update_, &system_rhs_, &residual_, &diagonal_}) v->reinit(n);

  const auto extract = [&](BoundaryKind kind) {
    const IndexSet set = DoFTools::extract_boundary_dofs(dof_handler_, ComponentMask(),
                                                         {static_cast<types::boundary_id>(kind)});
    std::vector<types::global_dof_index> dofs;
    for (const auto i : set) dofs.push_back(i);
    return dofs;
  };
  upstream_dofs_ = extract(BoundaryKind::upstream);
  downstream_dofs_ = extract(BoundaryKind::downstream);
  active_.assign(n, false);
  classify_dofs();
  apply_boundary_values();
}

template <int dim>
void SeepageProblem<dim>::classify_dofs() {
  // The boundary table of seepage-reference §5.1, DoF by DoF (support points of FE_Q).
  const auto n = dof_handler_.n_dofs();
  role_.assign(n, Role::free);
  if (manufactured_) {
    const IndexSet all = DoFTools::extract_boundary_dofs(dof_handler_);
    for (const auto i : all) role_[i] = Role::prescribed;
    return;
  }
  const double tolerance = 1e-12 * std::max(1.0, std::abs(crest_level_));
  for (const auto i : upstream_dofs_)
    if (support_points_[i][dim - 1] <= upstream_level_ + tolerance) role_[i] = Role::reservoir;
  for (const auto i : downstream_dofs_) {
    if (role_[i] != Role::free) continue;
    role_[i] = support_points_[i][dim - 1] <= tailwater_level_ + tolerance ? Role::tailwater : Role::seepage;
  }
  if (std::none_of(role_.begin(), role_.end(), [](Role r) { return r == Role::reservoir; }))
    case_.fail(level_from_discharge_ ? "boundaries.inflow.unit_discharge" : "boundaries.reservoir_level",
               "the reservoir level " + format(upstream_level_) + " m lies below the porous body's upstream face");
}

template <int dim>
void SeepageProblem<dim>::set_upstream_level(double level) {
  // Warm start for the level search (§7.2): scale the previous head field about the tailwater, so
  // the interior follows the new reservoir head; the wetted upstream face is re-classified.
  if (solved_once_ && upstream_level_ > tailwater_level_ && level > tailwater_level_) {
    const double ratio = (level - tailwater_level_) / (upstream_level_ - tailwater_level_);
    for (auto &h : solution_) h = tailwater_level_ + (h - tailwater_level_) * ratio;
  }
  upstream_level_ = level;
  if (dof_handler_.has_active_dofs()) classify_dofs();
}

template <int dim>
void SeepageProblem<dim>::apply_boundary_values() {
  // Dirichlet heads: reservoir H1, tailwater H2, the active seepage face h = z; the Newton updates
  // see the same rows as homogeneous constraints (§12.10).
  update_constraints_.clear();
  DoFTools::make_hanging_node_constraints(dof_handler_, update_constraints_);
  for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i) {
    double value = 0.0;
    switch (role_[i]) {
      case Role::free: continue;
      case Role::reservoir: value = upstream_level_; break;
      case Role::tailwater: value = tailwater_level_; break;
      case Role::seepage:
        if (!active_[i]) continue;
        value = support_points_[i][dim - 1];
        break;
      case Role::prescribed: value = manufactured_->boundary_head->value(support_points_[i]); break;
    }
    if (update_constraints_.is_constrained(i)) continue;
    update_constraints_.add_line(i);
    solution_(i) = value;
  }
  update_constraints_.close();
  hanging_constraints_.distribute(solution_);
}

template <int dim>
std::pair<double, double> SeepageProblem<dim>::nodal_pressure_head_range(
    const typename DoFHandler<dim>::active_cell_iterator &cell) const {
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  cell->get_dof_indices(dofs);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto i : dofs) {
    const double psi = solution_(i) - support_points_[i][dim - 1];
    lo = std::min(lo, psi);
    hi = std::max(hi, psi);
  }
  return {lo, hi};
}

template <int dim>
bool SeepageProblem<dim>::update_cut_cells() {
  // A cell is cut if the ramp (shift − δ, shift) comes within δ of the range of ψ over its nodes
  // (the margin covers the polynomial between the nodes). The set only grows within a stage, so
  // the active-set loop that re-checks it terminates.
  cut_cell_.resize(triangulation_.n_active_cells(), false);
  if (manufactured_ && kr_.epsilon == 1.0) return false;
  bool changed = false;
  for (const auto &cell : dof_handler_.active_cell_iterators()) {
    if (cut_cell_[cell->active_cell_index()]) continue;
    const auto [lo, hi] = nodal_pressure_head_range(cell);
    if (lo - kr_.delta < kr_.shift && hi + kr_.delta > kr_.shift - kr_.delta) {
      cut_cell_[cell->active_cell_index()] = true;
      changed = true;
    }
  }
  return changed;
}

template <int dim>
void SeepageProblem<dim>::initial_guess() {
  // seepage-reference §8.2: linear in x between H1 at the heel and H2 at the toe.
  solution_ = 0.0;
  if (!manufactured_) {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
    for (const auto &p : support_points_) {
      x0 = std::min(x0, p[0]);
      x1 = std::max(x1, p[0]);
    }
    for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i) {
      const double t = (support_points_[i][0] - x0) / (x1 - x0);
      solution_(i) = upstream_level_ + t * (tailwater_level_ - upstream_level_);
    }
  }
  for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i)
    active_[i] = role_[i] == Role::seepage && solution_(i) >= support_points_[i][dim - 1];
}

// ----------------------------------------------------------------------------------------------
// assemble(): the residual and its linearisations (seepage-reference §3.2, §3.3).
// ----------------------------------------------------------------------------------------------

template <int dim>
void SeepageProblem<dim>::assemble(const Vector<double> &head, const Linearisation *linearisation) {
  // R(h)(φ_i) = ∫ k_r(ψ) K_F(|∇h|) ∇h·∇φ_i − f φ_i,   ψ = h − z.
  //
  // Linearisations in the direction δ (the matrix row i, column j with δ = φ_j):
  //   picard        ∫ k_r K_F ∇φ_j·∇φ_i                         (the frozen-coefficient problem of §3.2)
  //   newton_lagged ∫ k_r T(∇h) ∇φ_j·∇φ_i                       (SPD, §3.3 step 1)
  //   newton        + ∫ k_r'(ψ) φ_j K_F ∇h·∇φ_i                 (the full Jacobian, §3.3 step 2)
  // with the SPD Forchheimer tangent T of reference/constitutive.hpp.
  //
  // The residual is assembled without constraints, then condensed by the hanging nodes only: its
  // entries at Dirichlet DoFs are the consistent reaction fluxes of §7.1 (residual()). The right
  // side of a Newton step is −R with the constrained rows zeroed (homogeneous update constraints).
  //
  // Cells that the k_r ramp may cross use a 4 × 4 iterated Gauss rule (seepage-reference §4.2): with
  // a ramp about one cell wide, the plain rule samples k_r at too few points and the discrete
  // residual changes too abruptly as the phreatic line moves for Newton to converge. The set is
  // fixed during a Newton solve (update_cut_cells), so R stays one smooth function of h.
  const QGauss<dim> coarse(fe_.degree + 1);
  const QIterated<dim> fine(QGauss<1>(fe_.degree + 1), 4);
  const UpdateFlags flags = update_values | update_gradients | update_quadrature_points | update_JxW_values;
  FEValues<dim> coarse_values(mapping_, fe_, coarse, flags), fine_values(mapping_, fe_, fine, flags);
  const unsigned n = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_matrix(n, n);
  Vector<double> cell_residual(n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<double> values, source;
  std::vector<Tensor<1, dim>> gradients;

  residual_ = 0.0;
  if (linearisation) {
    system_matrix_ = 0.0;
    diagonal_ = 0.0;
  }
  for (const auto &cell : dof_handler_.active_cell_iterators()) {
    const bool cut = cell->active_cell_index() < cut_cell_.size() && cut_cell_[cell->active_cell_index()];
    FEValues<dim> &fe_values = cut ? fine_values : coarse_values;
    fe_values.reinit(cell);
    const unsigned nq = fe_values.n_quadrature_points;
    values.resize(nq);
    gradients.resize(nq);
    source.assign(nq, 0.0);
    fe_values.get_function_values(head, values);
    fe_values.get_function_gradients(head, gradients);
    if (manufactured_ && manufactured_->source) manufactured_->source->value_list(fe_values.get_quadrature_points(), source);
    const std::vector<HeadLossCoefficients> &coefficients = cell_coefficients(cell, fe_values, cut);
    cell_matrix = 0.0;
    cell_residual = 0.0;
    for (unsigned q = 0; q < nq; ++q) {
      const double a = coefficients[q].a, b = forchheimer_ * coefficients[q].b;
      const Tensor<1, dim> &g = gradients[q];
      const double psi = values[q] - fe_values.quadrature_point(q)[dim - 1];
      const double kr = kr_.value(psi);
      const double kf = forchheimer_conductivity(g.norm(), a, b);
      const double JxW = fe_values.JxW(q);
      const Tensor<1, dim> flux = kr * kf * g;  // = −U
      for (unsigned i = 0; i < n; ++i)
        cell_residual(i) += (flux * fe_values.shape_grad(i, q) - source[q] * fe_values.shape_value(i, q)) * JxW;
      if (!linearisation) continue;
      Tensor<2, dim> tangent;
      if (*linearisation == Linearisation::picard) {
        for (unsigned d = 0; d < dim; ++d) tangent[d][d] = kr * kf;
      } else {
        tangent = kr * forchheimer_tangent(g, a, b);
      }
      const double dkr = *linearisation == Linearisation::newton ? kr_.derivative(psi) : 0.0;
      for (unsigned i = 0; i < n; ++i) {
        const Tensor<1, dim> tg = tangent * fe_values.shape_grad(i, q);  // T symmetric
        const double advective = dkr * kf * (g * fe_values.shape_grad(i, q));
        for (unsigned j = 0; j < n; ++j)
          cell_matrix(i, j) += (tg * fe_values.shape_grad(j, q) + advective * fe_values.shape_value(j, q)) * JxW;
      }
    }
    cell->get_dof_indices(dofs);
    for (unsigned i = 0; i < n; ++i) residual_(dofs[i]) += cell_residual(i);
    if (linearisation) {
      for (unsigned i = 0; i < n; ++i) diagonal_(dofs[i]) += cell_matrix(i, i);
      update_constraints_.distribute_local_to_global(cell_matrix, dofs, system_matrix_);
    }
  }
  hanging_constraints_.condense(residual_);
  system_rhs_ = residual_;
  system_rhs_ *= -1.0;
  for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i)
    if (update_constraints_.is_constrained(i)) system_rhs_(i) = 0.0;
}

template <int dim>
const std::vector<HeadLossCoefficients> &SeepageProblem<dim>::cell_coefficients(
    const typename DoFHandler<dim>::active_cell_iterator &cell, const FEValues<dim> &fe_values, bool fine) const {
  // A resistance field is evaluated once per quadrature point of each rule (a kernel sum each);
  // the mesh, and with it the cache, changes only in setup_system.
  std::vector<HeadLossCoefficients> &values = field_cache_[fine ? 1 : 0][cell->active_cell_index()];
  if (values.size() != fe_values.n_quadrature_points) {
    values.resize(fe_values.n_quadrature_points);
    for (unsigned q = 0; q < values.size(); ++q) values[q] = resistance_at(cell->material_id(), fe_values.quadrature_point(q));
  }
  return values;
}

template <int dim>
void SeepageProblem<dim>::solve_linear_system() {
  // 2-D dams need 1e3–1e5 DoFs: a sparse direct solver is robust for the non-symmetric full
  // Newton matrix and for the ε-scaled dry zone alike (seepage-reference §10).
  SparseDirectUMFPACK direct;
  try {
    direct.initialize(system_matrix_);
  } catch (const std::exception &) {
    throw NonConvergence("the linearised system is singular (UMFPACK failed to factorise it)");
  }
  direct.vmult(update_, system_rhs_);
  update_constraints_.distribute(update_);
}

// ----------------------------------------------------------------------------------------------
// run()
// ----------------------------------------------------------------------------------------------

template <int dim>
void SeepageProblem<dim>::record_cycle(int cycle) {
  CycleSummary s;
  s.cycle = cycle;
  s.cells = triangulation_.n_active_cells();
  s.dofs = dof_handler_.n_dofs();
  s.upstream_level = upstream_level_;
  s.discharge_in = summary_.discharge_in;
  s.discharge_out = summary_.discharge_out;
  s.exit_height = manufactured_ ? 0.0 : exit_point()[dim - 1];
  std::vector<Point<dim>> probes;
  for (const PointProbe &p : case_.probe_points) {
    Point<dim> x;
    x[0] = p.position.x();
    x[dim - 1] = p.position.y();
    probes.push_back(x);
  }
  s.probe_pressure_heads = pressure_head_at(probes);
  summary_.cycle_summaries.push_back(s);
}

template <int dim>
void SeepageProblem<dim>::run() {
  const auto start = std::chrono::steady_clock::now();
  make_grid();
  setup_system();
  initial_guess();
  for (int cycle = 0; cycle <= case_.reference.adaptive_cycles; ++cycle) {
    cycle_ = cycle;
    if (cycle > 0) refine();
    solve();
    record_cycle(cycle);
  }
  summary_.upstream_level = upstream_level_;
  summary_.tailwater_level = tailwater_level_;
  summary_.level_from_discharge = level_from_discharge_;
  if (level_from_discharge_) summary_.target_discharge = target_discharge_;
  const Point<dim> exit = manufactured_ ? Point<dim>() : exit_point();
  summary_.exit_point[0] = exit[0];
  summary_.exit_point[1] = exit[dim - 1];
  summary_.seepage_nodes = 0;
  for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i)
    summary_.seepage_nodes += role_[i] == Role::seepage && active_[i];
  summary_.epsilon = kr_.epsilon;
  summary_.delta = kr_.delta;
  summary_.dofs = dof_handler_.n_dofs();
  summary_.cells = triangulation_.n_active_cells();
  summary_.cycles = case_.reference.adaptive_cycles + 1;
  summary_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template class SeepageProblem<2>;

}  // namespace isph::reference
