// The discharge of the seepage reference: the consistent reaction fluxes (seepage-reference §7.1) and the
// search for the upstream level H1 that passes a prescribed unit discharge (§7.2, with the V5 model of §9).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "reference/dupuit.hpp"
#include "reference/seepage_internal.hpp"
#include "reference/seepage_problem.hpp"

namespace isph::reference {

using namespace dealii;
using internal::format;

template <int dim>
void SeepageProblem<dim>::measure_discharge() {
  // Consistent reaction fluxes (seepage-reference §7.1): R at the Dirichlet DoFs is the nodal
  // boundary flux ∫ −U·n φ_i, so Q_in = Σ_reservoir R_i and Q_out = −Σ_{tailwater, active} R_i.
  // Σ_i R_i = 0 (the shape functions sum to one), hence |Q_in − Q_out| = |Σ_free R_i|: the mass
  // balance closes to the solver tolerance.
  double in = 0.0, tail = 0.0, seep = 0.0;
  for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i) {
    if (role_[i] == Role::reservoir) in += residual_(i);
    else if (role_[i] == Role::tailwater) tail -= residual_(i);
    else if (role_[i] == Role::seepage && active_[i]) seep -= residual_(i);
  }
  summary_.discharge_in = in;
  summary_.discharge_out = tail + seep;
  summary_.seepage_discharge = seep;
  const double q = std::max(std::abs(in), std::abs(tail + seep));
  summary_.mass_balance_error = q > 0.0 ? std::abs(in - tail - seep) / q : 0.0;
}

template <int dim>
double SeepageProblem<dim>::body_width_at(double z) const {
  // Horizontal extent of the body at height z, from the straight boundary faces.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto &cell : triangulation_.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary()) continue;
      const Point<dim> p0 = cell->face(f)->vertex(0), p1 = cell->face(f)->vertex(1);
      const double z0 = p0[dim - 1], z1 = p1[dim - 1];
      if ((z - z0) * (z - z1) > 0.0 || z0 == z1) continue;
      const double x = p0[0] + (z - z0) / (z1 - z0) * (p1[0] - p0[0]);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  return hi > lo ? hi - lo : 0.0;
}

template <int dim>
std::function<double(double)> SeepageProblem<dim>::upstream_level_model() const {
  // H1(q) of the 1-D model of V5 for the dominant material and the body's mean width between base and mid-height.
  const double h2 = tailwater_level_;
  double z0 = std::numeric_limits<double>::infinity(), area_max = -1.0;
  std::vector<double> area(coefficients_.size(), 0.0);
  for (const auto &cell : triangulation_.active_cell_iterators()) {
    area[cell->material_id()] += cell->measure();
    for (const auto v : cell->vertex_indices()) z0 = std::min(z0, cell->vertex(v)[dim - 1]);
  }
  unsigned dominant = 0;
  for (unsigned m = 0; m < area.size(); ++m)
    if (area[m] > area_max) area_max = area[m], dominant = m;
  const HeadLossCoefficients &m = coefficients_[dominant];
  const double length = 0.5 * (body_width_at(z0 + 1e-9 * (crest_level_ - z0)) + body_width_at(0.5 * (z0 + crest_level_)));
  return [m, length, z0, h2](double discharge) {
    return z0 + forchheimer_dupuit_upstream_level(discharge, m.a, m.b, length, std::max(h2 - z0, 0.0));
  };
}

template <int dim>
double SeepageProblem<dim>::solve_at_level(double level) {
  // One evaluation of G(H1) = Q_in(H1) − q* for the level search, warm-started from the last
  // converged solution (scaled to the new level). A warm start that fails is retried from the same
  // solution through a wider ramp, and last from scratch with the full continuation.
  ++level_iteration_;
  ++summary_.level_iterations;
  const Vector<double> saved = solution_;
  const std::vector<bool> saved_active = active_;
  const double saved_level = upstream_level_;
  const Path path = next_path();
  set_upstream_level(level);
  try {
    solve_for_level(path);
  } catch (const NonConvergence &) {
    bool solved = false;
    if (path == Path::final_only) {
      solution_ = saved;
      active_ = saved_active;
      upstream_level_ = saved_level;
      set_upstream_level(level);
      try {
        solve_for_level(Path::from_previous_cycle);
        solved = true;
      } catch (const NonConvergence &) {
      }
    }
    if (!solved) {
      initial_guess();
      solve_for_level(Path::from_scratch);
    }
  }
  return summary_.discharge_in - target_discharge_;
}

template <int dim>
void SeepageProblem<dim>::find_upstream_level() {
  // The discharge-driven case (seepage-reference §7.2): G(H1) = Q_in(H1) − q* increases with H1.
  // The first level is the 1-D Forchheimer–Dupuit estimate of V5 for the body's mean width between
  // mid-height and base (on refined meshes: the previous cycle's level); the second is a Newton
  // step with the slope dH1/dq of that 1-D model; then secant steps until the root is bracketed,
  // and Illinois regula falsi inside the bracket. Stops at |G| ≤ discharge_tolerance · q*.
  const double q = target_discharge_;
  const double tolerance = case_.reference.discharge_tolerance * q;
  const double h2 = tailwater_level_;

  const std::function<double(double)> model_level = upstream_level_model();
  const double model_slope = (model_level(1.001 * q) - model_level(0.999 * q)) / (0.002 * q);  // dH1/dq
  const double floor = h2 + 1e-6 * (crest_level_ - h2);
  const auto admissible = [&](double level) { return std::clamp(level, floor, crest_level_); };

  const auto check_crest = [&](double level, double g) {
    if (level >= crest_level_ && g < 0.0)
      case_.fail("boundaries.inflow.unit_discharge",
                 "the porous body cannot pass q = " + format(q) + " m²/s below its crest at " + format(crest_level_) +
                     " m (Q_in = " + format(summary_.discharge_in) + " m²/s at H1 = crest); the dam would overtop");
  };

  double a = admissible(solved_once_ ? upstream_level_ : model_level(q));
  double Ga = solve_at_level(a);
  if (std::abs(Ga) <= tolerance) return;
  check_crest(a, Ga);
  double b = admissible(a - Ga * model_slope);
  if (b == a) b = admissible(a - std::copysign(0.01 * (crest_level_ - h2), Ga));
  // Bracket [lo, hi] with G(lo) < 0 < G(hi), once known; the level H2 itself passes nothing.
  bool bracketed = false;
  double lo = h2, Glo = -q, hi = 0.0, Ghi = 0.0;
  int side = 0;
  const auto include = [&](double level, double g) {
    if (g < 0.0 && (!bracketed || level > lo)) lo = level, Glo = g;
    if (g > 0.0) {
      if (!bracketed || level < hi) hi = level, Ghi = g;
      bracketed = true;
    }
  };
  include(a, Ga);
  std::vector<double> widths;
  for (int it = 0; it < 40; ++it) {
    const double Gb = solve_at_level(b);
    if (std::abs(Gb) <= tolerance) return;
    check_crest(b, Gb);
    const bool was = bracketed;
    include(b, Gb);
    double next;
    if (bracketed) {
      // The wetted upstream face grows by whole DoFs, so G has small steps (where a face node
      // turns Dirichlet). A bracket narrower than 1e-7 of the head range locates the level as well
      // as the mesh can; the remaining misfit Q_in − q* is reported.
      if (hi - lo <= 1e-7 * (crest_level_ - h2)) return;
      // Illinois: halve the retained end's value when the same end is kept twice; bisect when two
      // steps have not halved the bracket (a step of G defeats the secant).
      const int now = Gb < 0.0 ? -1 : +1;
      if (was && now == side) (now < 0 ? Ghi : Glo) *= 0.5;
      side = now;
      widths.push_back(hi - lo);
      next = (lo * Ghi - hi * Glo) / (Ghi - Glo);
      if (widths.size() > 2 && widths.back() > 0.5 * widths[widths.size() - 3]) next = 0.5 * (lo + hi);
    } else {
      const double slope = (Gb - Ga) / (b - a);
      next = slope > 0.0 ? b - Gb / slope : b - Gb * model_slope;
      next = std::clamp(next, b - 4.0 * std::abs(b - a), b + 4.0 * std::abs(b - a));  // no wild secant steps
    }
    a = b, Ga = Gb;
    b = admissible(next);
  }
  throw NonConvergence("the upstream-level search did not reach |Q_in − q| < " + format(tolerance, 2) +
                       " m²/s in 40 solves (H1 = " + format(upstream_level_, 8) + " m, Q_in = " +
                       format(summary_.discharge_in, 8) + " m²/s)");
}

// The members defined in this file, for dim = 2 (the class itself is instantiated in seepage_problem.cpp).
template void SeepageProblem<2>::measure_discharge();
template double SeepageProblem<2>::body_width_at(double) const;
template std::function<double(double)> SeepageProblem<2>::upstream_level_model() const;
template double SeepageProblem<2>::solve_at_level(double);
template void SeepageProblem<2>::find_upstream_level();

}  // namespace isph::reference
