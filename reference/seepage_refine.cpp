// Adaptive refinement of the seepage reference: Kelly indicator, phreatic-line and exit-point markers,
// solution transfer (seepage-reference §8.4, §12.5); and the exit point itself, which the summary reports.
#include <cmath>
#include <limits>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_refinement.h>
#include <deal.II/numerics/error_estimator.h>
#include <deal.II/numerics/solution_transfer.h>

#include "reference/seepage_problem.hpp"

namespace isph::reference {

using namespace dealii;

template <int dim>
void SeepageProblem<dim>::refine() {
  // Kelly's jump indicator, weighted by √(mean k_r) over the cell: in the dry zone the head carries
  // no flux (k_r = ε) and needs no resolution; in the wet zone the weight is one.
  Vector<float> indicator(triangulation_.n_active_cells());
  KellyErrorEstimator<dim>::estimate(mapping_, dof_handler_, QGauss<dim - 1>(fe_.degree + 1), {}, solution_, indicator);
  const QGauss<dim> quadrature(fe_.degree + 1);
  FEValues<dim> fe_values(mapping_, fe_, quadrature, update_values | update_quadrature_points | update_JxW_values);
  std::vector<double> values(quadrature.size());
  for (const auto &cell : dof_handler_.active_cell_iterators()) {
    fe_values.reinit(cell);
    fe_values.get_function_values(solution_, values);
    double kr = 0.0, measure = 0.0;
    for (unsigned q = 0; q < quadrature.size(); ++q) {
      kr += kr_.value(values[q] - fe_values.quadrature_point(q)[dim - 1]) * fe_values.JxW(q);
      measure += fe_values.JxW(q);
    }
    indicator[cell->active_cell_index()] *= static_cast<float>(std::sqrt(kr / measure));
  }
  GridRefinement::refine_and_coarsen_fixed_number(triangulation_, indicator, case_.reference.refine_fraction, 0.0);

  // Always refine where the phreatic line ψ_h = 0 crosses a cell (sign change over its nodes)...
  std::vector<Point<dim>> singular;
  if (!manufactured_) {
    singular.push_back(exit_point());
    // ... and around the exit point and the tailwater / seepage-face junction, where ∇h is
    // singular (seepage-reference §12.5).
    double junction = -std::numeric_limits<double>::infinity();
    Point<dim> at;
    for (const auto i : downstream_dofs_)
      if (role_[i] == Role::tailwater && support_points_[i][dim - 1] > junction)
        junction = support_points_[i][dim - 1], at = support_points_[i];
    if (std::isfinite(junction)) singular.push_back(at);
  }
  for (const auto &cell : dof_handler_.active_cell_iterators()) {
    const auto [lo, hi] = nodal_pressure_head_range(cell);
    bool mark = !manufactured_ && lo < 0.0 && hi > 0.0;
    for (const Point<dim> &p : singular) mark = mark || cell->center().distance(p) < cell->diameter();
    if (mark) cell->set_refine_flag();
  }

  const Vector<double> previous = solution_;
  SolutionTransfer<dim> transfer(dof_handler_);
  triangulation_.prepare_coarsening_and_refinement();
  transfer.prepare_for_coarsening_and_refinement(previous);
  triangulation_.execute_coarsening_and_refinement();
  setup_system();
  transfer.interpolate(previous, solution_);
  hanging_constraints_.distribute(solution_);
  // The active set by position: the old active DoFs carried h = z, which FE_Q interpolation keeps
  // on the straight seepage face.
  const double tolerance = 1e-10 * std::max(1.0, std::abs(crest_level_));
  for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i)
    active_[i] = role_[i] == Role::seepage && solution_(i) >= support_points_[i][dim - 1] - tolerance;
}

template <int dim>
Point<dim> SeepageProblem<dim>::exit_point() const {
  // The top of the wetted seepage face; without one, the top of the tailwater face.
  Point<dim> best;
  double z = -std::numeric_limits<double>::infinity();
  for (const auto i : downstream_dofs_)
    if (((role_[i] == Role::seepage && active_[i]) || role_[i] == Role::tailwater) && support_points_[i][dim - 1] > z)
      z = support_points_[i][dim - 1], best = support_points_[i];
  if (!std::isfinite(z)) best[dim - 1] = std::numeric_limits<double>::quiet_NaN();
  return best;
}

// The members defined in this file, for dim = 2 (the class itself is instantiated in seepage_problem.cpp).
template void SeepageProblem<2>::refine();
template Point<2> SeepageProblem<2>::exit_point() const;

}  // namespace isph::reference
