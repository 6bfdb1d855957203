// The nonlinear solve of the seepage reference: continuation in (b, ε, δ) (seepage-reference §3.4), the
// seepage-face active set (§5.2), and Newton with line search and a Picard fallback (§3.2, §3.3, §12.2).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "reference/seepage_internal.hpp"
#include "reference/seepage_problem.hpp"

namespace isph::reference {

using namespace dealii;
using internal::format;

namespace {

const char *to_string(Linearisation l) {
  switch (l) {
    case Linearisation::picard: return "picard";
    case Linearisation::newton_lagged: return "newton-lagged";
    case Linearisation::newton: return "newton";
  }
  return "?";
}

}  // namespace

template <int dim>
double SeepageProblem<dim>::relative_residual() const {
  // ‖R on the free DoFs‖ / ‖R‖: at convergence the denominator is the norm of the reactions, so
  // the criterion is independent of units and of the mesh (with a floor for flow-free states).
  double floor = 0.0;
  for (const HeadLossCoefficients &m : coefficients_) floor = std::max(floor, 1e-14 / m.a);
  return system_rhs_.l2_norm() / std::max(residual_.l2_norm(), floor);
}

template <int dim>
void SeepageProblem<dim>::progress_line(const IterationRecord &r) const {
  if (!progress_) return;
  std::ostream &out = *progress_;
  out << "seepage: cycle " << r.cycle;
  if (level_from_discharge_) out << " | H1 #" << r.level_iteration << " " << format(r.upstream_level, 6) << " m";
  out << " | stage " << r.stage << " (eps " << format(kr_.epsilon, 2) << ", delta " << format(kr_.delta, 3) << " m"
      << (forchheimer_ == 1.0 ? "" : ", b x " + format(forchheimer_, 2)) << ") | active set " << r.active_set_iteration << " | it " << r.iteration
      << " " << r.step << " step " << format(r.step_length, 3) << " | residual " << std::scientific
      << std::setprecision(2) << r.residual << std::defaultfloat << "\n";
  out.flush();
}

template <int dim>
int SeepageProblem<dim>::newton(double tolerance, int stage_index, int active_set_iteration, bool may_stall) {
  // Newton with a backtracking (Armijo) line search on ‖R_free‖ (seepage-reference §3.3; the
  // globalisation of step-15/step-77). Fallbacks when the full step fails: the SPD tangent with k_r
  // lagged, then one Picard (frozen-coefficient) step, which is accepted as it is (§3.2, §12.2).
  const Linearisation first = Linearisation::newton;
  assemble(solution_, &first);
  double norm = system_rhs_.l2_norm();
  Vector<double> trial(solution_.size());
  std::vector<double> history;
  for (int it = 1;; ++it) {
    const double relative = relative_residual();
    if (!std::isfinite(relative))
      throw NonConvergence("the residual is not finite (NaN/Inf) after " + std::to_string(it - 1) + " iterations");
    if (relative <= tolerance) return it - 1;
    history.push_back(relative);
    // With a shorter continuation step to fall back on (continue_to), a stall ends the solve early:
    // after 20 iterations, less than a halving of the residual in the last ten.
    if (may_stall && history.size() > 20 && relative > 0.5 * history[history.size() - 11])
      throw NonConvergence("Newton stalled at the relative residual " + format(relative, 3) + " after " +
                           std::to_string(it - 1) + " iterations (H1 = " + format(upstream_level_, 6) + " m, eps " +
                           format(kr_.epsilon, 2) + ", delta " + format(kr_.delta, 3) + " m)");
    if (it > case_.reference.max_iterations)
      throw NonConvergence("Newton did not reach the relative residual " + format(tolerance, 2) + " in " +
                           std::to_string(case_.reference.max_iterations) + " iterations (residual " +
                           format(relative, 3) + ", H1 = " + format(upstream_level_, 6) + " m, eps " +
                           format(kr_.epsilon, 2) + ", delta " + format(kr_.delta, 3) + " m)");
    IterationRecord record{cycle_, level_iteration_, stage_index, active_set_iteration, it, "", 1.0, 0.0, upstream_level_};
    bool accepted = false, assembled = false;
    for (const Linearisation kind : {Linearisation::newton, Linearisation::newton_lagged}) {
      if (kind != first) assemble(solution_, &kind);
      solve_linear_system();
      for (double alpha = 1.0; alpha >= 1.0 / 1024.0; alpha *= 0.5) {
        trial = solution_;
        trial.add(alpha, update_);
        // The full step is usually accepted: assemble the next matrix with its residual.
        assembled = alpha == 1.0;
        assemble(trial, assembled ? &first : nullptr);
        if (system_rhs_.l2_norm() <= (1.0 - 1e-4 * alpha) * norm) {
          record.step = to_string(kind);
          record.step_length = alpha;
          accepted = true;
          break;
        }
      }
      if (accepted) break;
    }
    if (!accepted) {
      const Linearisation picard = Linearisation::picard;
      assemble(solution_, &picard);
      solve_linear_system();
      trial = solution_;
      trial += update_;
      record.step = to_string(picard);
      ++summary_.picard_steps;
      assembled = false;
    }
    solution_ = trial;
    if (!assembled) assemble(solution_, &first);
    norm = system_rhs_.l2_norm();
    record.residual = relative_residual();
    ++summary_.newton_iterations;
    summary_.history.push_back(record);
    progress_line(record);
  }
}

template <int dim>
void SeepageProblem<dim>::solve_stage(const Stage &stage, int stage_index, bool may_stall) {
  // The seepage face as a Signorini condition, by the primal–dual active set of step-41 adapted in
  // seepage-reference §5.2: solve with h = z imposed on the active DoFs, take the consistent nodal
  // outflow Λ_i = −R_i of the unconstrained residual, and update
  //     𝒜 = { i : Λ_i + c_i (h_i − z_i) > 0 },   c_i = c0 · A_ii,
  // until the set stops changing. An active DoF with inflow (Λ < 0) leaves; an inactive DoF with
  // h > z (a head above the face) enters. While the set still changes, Newton stops at a relative
  // residual of 1e-4 (an inexact inner solve: the set only needs the sign pattern); once it
  // holds, the stage tolerance is met and the set checked once more.
  set_regularisation(stage.kr, stage.forchheimer);
  cut_cell_.assign(triangulation_.n_active_cells(), false);
  update_cut_cells();
  const int limit = case_.reference.max_active_set_iterations;
  const double inexact = std::max(stage.tolerance, 1e-4);
  bool tight = inexact == stage.tolerance;
  for (int it = 1; it <= limit; ++it) {
    apply_boundary_values();
    newton(tight ? stage.tolerance : inexact, stage_index, it, may_stall);
    ++summary_.active_set_iterations;
    int changes = 0;
    for (types::global_dof_index i = 0; i < dof_handler_.n_dofs(); ++i) {
      if (role_[i] != Role::seepage) continue;
      const double lambda = -residual_(i);
      const double c = case_.reference.active_set_c0 * diagonal_(i);
      const bool now = lambda + c * (solution_(i) - support_points_[i][dim - 1]) > 0.0;
      if (now != active_[i]) {
        active_[i] = now;
        ++changes;
      }
    }
    // The phreatic line may have moved into cells integrated with the plain rule: re-solve then.
    if (update_cut_cells()) ++changes;
    if (changes == 0 && tight) return;
    tight = changes == 0;
  }
  throw NonConvergence("the seepage-face active set did not settle in " + std::to_string(limit) +
                       " iterations (H1 = " + format(upstream_level_, 6) + " m, eps " + format(stage.kr.epsilon, 2) +
                       ", delta " + format(stage.kr.delta, 3) + " m)");
}

template <int dim>
RelativeConductivity SeepageProblem<dim>::regularisation(double epsilon, double delta) const {
  // seepage-reference §4.1 with the shape and placement of `reference.ramp` (constitutive.hpp).
  RelativeConductivity kr{epsilon, delta, 0.0};
  const ReferenceSettings::Ramp ramp = case_.reference.ramp;
  if (ramp == ReferenceSettings::Ramp::centred) kr.shape = RelativeConductivity::Shape::logarithmic;
  if (ramp != ReferenceSettings::Ramp::linear_below) kr.shift = kr.ramp_mean() * delta;
  return kr;
}

template <int dim>
double SeepageProblem<dim>::cycle_delta(int cycle) const {
  // The ramp of the last cycle is delta_end; earlier cycles keep it at least one cell of their own
  // finest cells at the phreatic line (every cycle refines the cells the line cuts), so the ramp is
  // always resolved and each cycle starts from a converged, resolved solution of the one before.
  const ReferenceSettings &r = case_.reference;
  if (cycle >= r.adaptive_cycles) return r.delta_end;
  return std::max(r.delta_end, r.mesh_size / std::pow(2.0, r.global_refinements + cycle));
}

template <int dim>
std::vector<typename SeepageProblem<dim>::Stage> SeepageProblem<dim>::stages(Path path) const {
  // seepage-reference §3.4: a Darcy solve (b = 0) with a large ε and a wide ramp, then Forchheimer
  // stages that shrink ε and δ geometrically to the values of the current cycle. Intermediate stages
  // only need to be good starting points (tolerance 1e-6); the last one is solved to the case's
  // tolerance. A refined mesh starts from twice the previous cycle's δ (the transferred solution)
  // and steps to its own; the upstream-level search re-solves at the final values only.
  const ReferenceSettings &r = case_.reference;
  if (manufactured_) return {{manufactured_->relative_conductivity, 1.0, r.tolerance}};
  const double loose = std::max(r.tolerance, 1e-6);
  const double delta = cycle_delta(cycle_);
  const Stage final{regularisation(r.epsilon_end, delta), 1.0, r.tolerance};
  std::vector<Stage> list;
  switch (path) {
    case Path::final_only: return {final};
    case Path::from_previous_cycle: {
      // Twice the previous ramp first: the transferred solution is then a smooth start (it was
      // converged on the coarser mesh, and the finer one resolves the wider ramp well).
      const double previous = cycle_ > 0 ? cycle_delta(cycle_ - 1) : delta;
      list.push_back({regularisation(r.epsilon_end, 2.0 * previous), 1.0, loose});
      list.push_back(final);
      return list;
    }
    case Path::from_scratch: break;
  }
  const bool any_b = std::any_of(coefficients_.begin(), coefficients_.end(), [](const auto &m) { return m.b > 0.0; });
  const double delta_start = std::max(r.delta_start, delta);
  if (any_b) list.push_back({regularisation(r.epsilon_start, delta_start), 0.0, loose});
  const int steps = r.continuation_steps;
  for (int j = 0; j < steps; ++j) {
    const double t = steps == 1 ? 1.0 : static_cast<double>(j) / (steps - 1);
    const RelativeConductivity kr = regularisation(r.epsilon_start * std::pow(r.epsilon_end / r.epsilon_start, t),
                                                   delta_start * std::pow(delta / delta_start, t));
    list.push_back({kr, 1.0, j + 1 == steps ? r.tolerance : loose});
  }
  return list;
}

template <int dim>
void SeepageProblem<dim>::continue_to(const Stage &target, int stage_index, std::optional<State> &last, int depth) {
  // One continuation step (seepage-reference §3.4). A step too long for Newton (no convergence,
  // a stall) is halved: back to the last converged state, through the geometric midpoint in ε
  // and δ (and the mean fraction of b), then on to the target; at most five halvings.
  const bool same = last && last->stage.kr.epsilon == target.kr.epsilon && last->stage.kr.delta == target.kr.delta &&
                    last->stage.forchheimer == target.forchheimer;
  const bool can_halve = last && !same && depth < 5;
  std::string failure;
  try {
    solve_stage(target, stage_index, can_halve);
    last = State{solution_, active_, target};
    return;
  } catch (const NonConvergence &e) {
    failure = e.what();
  }
  if (!can_halve) throw NonConvergence(failure);
  solution_ = last->solution;
  active_ = last->active;
  const Stage middle{regularisation(std::sqrt(last->stage.kr.epsilon * target.kr.epsilon),
                                    std::sqrt(last->stage.kr.delta * target.kr.delta)),
                     0.5 * (last->stage.forchheimer + target.forchheimer),
                     std::max(case_.reference.tolerance, 1e-6)};
  continue_to(middle, stage_index, last, depth + 1);
  continue_to(target, stage_index, last, depth + 1);
}

template <int dim>
void SeepageProblem<dim>::solve_for_level(Path path) {
  const std::vector<Stage> list = stages(path);
  // A warm start continues from the current solution, converged at the current regularisation.
  std::optional<State> last;
  if (path != Path::from_scratch && solved_once_) last = State{solution_, active_, {kr_, forchheimer_, 0.0}};
  for (std::size_t s = 0; s < list.size(); ++s) continue_to(list[s], static_cast<int>(s), last, 0);
  solved_once_ = true;
  solved_cycle_ = cycle_;
  measure_discharge();
}

template <int dim>
typename SeepageProblem<dim>::Path SeepageProblem<dim>::next_path() const {
  if (!solved_once_) return Path::from_scratch;
  return solved_cycle_ == cycle_ ? Path::final_only : Path::from_previous_cycle;
}

template <int dim>
void SeepageProblem<dim>::solve() {
  if (level_from_discharge_)
    find_upstream_level();
  else
    solve_for_level(next_path());
}

// The members defined in this file, for dim = 2 (the class itself is instantiated in seepage_problem.cpp).
template double SeepageProblem<2>::relative_residual() const;
template void SeepageProblem<2>::progress_line(const IterationRecord &) const;
template int SeepageProblem<2>::newton(double, int, int, bool);
template void SeepageProblem<2>::solve_stage(const Stage &, int, bool);
template RelativeConductivity SeepageProblem<2>::regularisation(double, double) const;
template double SeepageProblem<2>::cycle_delta(int) const;
template std::vector<SeepageProblem<2>::Stage> SeepageProblem<2>::stages(Path) const;
template void SeepageProblem<2>::continue_to(const Stage &, int, std::optional<State> &, int);
template void SeepageProblem<2>::solve_for_level(Path);
template SeepageProblem<2>::Path SeepageProblem<2>::next_path() const;
template void SeepageProblem<2>::solve();

}  // namespace isph::reference
