#include "isph/projection/isph_solver.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "isph/diagnostics/divergence_error.hpp"
#include "isph/diagnostics/state_check.hpp"
#include "isph/diagnostics/volumes.hpp"
#include "isph/free_surface/free_surface.hpp"
#include "isph/projection/corrector.hpp"
#include "isph/projection/move_particles.hpp"
#include "isph/projection/predictor.hpp"
#include "isph/projection/time_step.hpp"
#include "isph/step/stopwatch.hpp"

namespace isph {

namespace {

template <int dim>
LaplacianCoefficient<dim> laplacian_of(const SchemeSet<dim> &schemes, const StepContext<dim> &context) {
  const Scheme<dim> *hl = schemes.only(SchemeRole::laplacian);
  return hl ? hl->laplacian(context) : LaplacianCoefficient<dim>::morris(context.kernel);
}

template <int dim>
GradientCorrection<dim> gradient_correction_of(const SchemeSet<dim> &schemes) {
  const Scheme<dim> *gc = schemes.only(SchemeRole::gradient_correction);
  return gc ? gc->gradient_correction() : GradientCorrection<dim>{};
}

LinearSolverSettings linear_solver_settings(const PpeSettings &ppe) {
  LinearSolverSettings s;
  s.method = ppe.solver;
  s.preconditioner = ppe.preconditioner;
  s.tolerance = ppe.tolerance;
  s.max_iterations = ppe.max_iterations;
  s.amg_rebuild_factor = ppe.amg_rebuild_factor;
  return s;
}

}  // namespace

template <int dim>
IsphSolver<dim>::IsphSolver(const Case &c, ParticleSet<dim> particles)
    : context_(c),
      schemes_(c.isph.schemes, context_),
      open_boundaries_(c),
      gradient_correction_(gradient_correction_of(schemes_)),
      pressure_equation_(context_, laplacian_of(schemes_, context_)),
      linear_solver_(make_linear_solver(linear_solver_settings(c.isph.ppe))),
      particles_(std::move(particles)),
      resorted_at_step_(-context_.settings.reorder_interval) {
  for (const std::uint64_t id : particles_.id) next_id_ = std::max(next_id_, id + 1);
  if (!context_.medium.empty() && context_.settings.skeleton_sums == SkeletonSums::table) {
    skeleton_table_ = SkeletonTable<dim>(context_, particles_);
    const auto &a = skeleton_table_.accuracy();
    if (a.max_phi_error > SkeletonTable<dim>::phi_tolerance) {
      std::ostringstream m;
      m << "the skeleton table misses its bound: |Δφ| = " << a.max_phi_error << " > "
        << SkeletonTable<dim>::phi_tolerance << " at spacing " << a.spacing
        << " m against the direct sums (an unusual skeleton layout); use 'direct'";
      c.fail("isph.skeleton_sums", m.str());
    }
  }
  neighbours_.update(context_, particles_, false);
  evaluate_porous(particles_.velocity);
  neighbours_.force_rebuild();  // the first step builds its lists as a restart does
}

// ---------------------------------------------------------------------------------------------
// One step k → k+1 (formulation §11).
// ---------------------------------------------------------------------------------------------
template <int dim>
StepReport IsphSolver<dim>::advance() {
  StepReport report;
  const StepView<dim> v = view();
  StepState<dim> &s = state_;
  // Δt from u^k (formulation §15; §11 computes it at the end of the previous step: the same number).
  s.dt = report.dt = stable_time_step(context_, particles_);
  require_time_step_above_floor(context_, particles_, s.dt, step_, time_);
  // Re-sorting restores the cache locality of the pair loops; one after an exchange does that as
  // well, so the schedule counts from the last re-sort of either kind.
  const bool resort_due = step_ - resorted_at_step_ >= context_.settings.reorder_interval;
  update_neighbours(resort_due ? Resort::scheduled : Resort::no, report);  // 1. neighbours at r^k
  {
    Stopwatch pairs(report.t_pairs);
    // 2.–3. State k: porous state, walls (with the ghost velocities of the viscous term), kernel
    // sums, the ECS inputs ε^k and what the schemes take from state k.
    evaluate_state(particles_.velocity, particles_.velocity, PositionState::k, report);
    density_deviation(s.sums, particles_, context_.lattice, s.deviation_k);
    schemes_.for_all([&](Scheme<dim> &scheme) { scheme.at_state_k(v); });
    predict(context_, s.sums.viscous, s.porous, s.dt, particles_, s.prediction);  // 4. predictor
  }
  update_neighbours(Resort::no, report);  // 5. state *: neighbours at r*, ...
  {
    Stopwatch pairs(report.t_pairs);
    // ... the porous state with the velocity of the particles' motion, u^k, not u* [derived]:
    // u* − u^k = Δt a* is the part the pressure is about to cancel (gravity at rest), and counting
    // it as motion into the medium makes the source demand an expansion at every porosity interface
    // of a fluid at rest (measured: a 50 % pressure spike above a porous layer at the first step; a
    // (1/φ)∇·(φ∇p) Laplacian fixes the statics but grows unstable at the interface within 2 s). The
    // same split as at walls (boundaries/wall_extrapolation.hpp).
    evaluate_state(s.prediction.u_star, s.prediction.u_old, PositionState::star, report);
    detect_free_surface(context_, neighbours_.all(), s.sums, s.prediction, particles_, s.surface);
    build_ppe_source(v, schemes_, s.source);
  }
  solve_pressure(report);  // 6.–7. PPE, wall pressures
  {
    Stopwatch pairs(report.t_pairs);
    correct_velocities(v, particles_.velocity);  // 8. corrector, then DS
    schemes_.for_each(SchemeRole::velocity_correction,
                      [&](const Scheme<dim> &scheme) { scheme.correct_velocities(v, particles_.velocity); });
    // A diagnostic only (it changes nothing of the state): one pair loop, every few steps.
    if (step_ % context_.settings.divergence_check_interval == 0)
      report.max_divergence_error = max_divergence_error(v, s.divergence);
    report.max_speed = move_particles(context_, s.prediction, s.dt, particles_);  // 9. positions
  }
  exchange_through_open_boundaries(report);  // 10. inlet and outlet
  for (const SurfaceState state : s.surface.state) report.surface_particles += state != SurfaceState::interior;
  time_ += s.dt;
  ++step_;
  check_particles(context_, particles_, step_, time_);  // 11. the state check
  return report;
}

/// The inlet converts and spawns, the outlet removes (formulation §14); a changed set is re-sorted by
/// cell key at once, so the order and the lists at the end of every step are those of a fresh start
/// from this state (which a restart is).
template <int dim>
void IsphSolver<dim>::exchange_through_open_boundaries(StepReport &report) {
  exchanged_ = false;
  if (!open_boundaries_.active()) return;
  {
    Stopwatch watch(report.t_neighbours);
    exchanged_ = open_boundaries_.exchange(context_, particles_, open_counts_, next_id_);
  }
  if (exchanged_) update_neighbours(Resort::after_exchange, report);  // re-sort, rebuild, new PPE rows
}

template <int dim>
void IsphSolver<dim>::update_neighbours(Resort resort, StepReport &report) {
  Stopwatch watch(report.t_neighbours);
  const typename NeighbourSearch<dim>::Update update = neighbours_.update(context_, particles_, resort != Resort::no);
  // A scheduled re-sort also refreshes the AMG hierarchy (kept longer, it goes stale in a fast
  // flow: docs/performance.md). After an exchange the solver follows the renumbered rows by id.
  if (update.resorted && resort == Resort::scheduled) linear_solver_->invalidate();
  if (update.resorted) resorted_at_step_ = resort == Resort::after_exchange ? step_ + 1 : step_;
  report.neighbours_rebuilt |= update.rebuilt;
}

/// φ, V, m, Dφ/Dt and the drag of the fluid particles at their current positions.
template <int dim>
void IsphSolver<dim>::evaluate_porous(const std::vector<Vec<dim>> &u_kinematic) {
  if (context_.settings.skeleton_sums == SkeletonSums::table)
    evaluate_porous_state(context_, skeleton_table_, u_kinematic, particles_, state_.porous);
  else
    evaluate_porous_state(context_, neighbours_.skeleton(), u_kinematic, particles_, state_.porous);
}

/// The porous state, the wall extrapolation and the kernel sums of the current positions, with the
/// divergence of u_source where a scheme reads it (the ECS input at state k, the HS source at state *);
/// at state k the walls' ghost velocities and the predictor's viscous sum, at state * the geometry
/// (B, the gradient correction, the normal) that the surface detection and the corrector read.
template <int dim>
void IsphSolver<dim>::evaluate_state(const std::vector<Vec<dim>> &u_source, const std::vector<Vec<dim>> &u_kinematic,
                                     PositionState state, StepReport &report) {
  const bool at_k = state == PositionState::k;
  {
    Stopwatch porous(report.t_porous);
    evaluate_porous(u_kinematic);
  }
  extrapolate_to_walls(context_, neighbours_.all(), particles_, u_source, u_kinematic, at_k, state_.walls);
  const StateVelocity<dim> velocity{u_source, state_.walls, schemes_.read_divergence(state), at_k,
                                    context_.settings.phi_weighted_viscosity};
  compute_kernel_sums(context_, neighbours_.all(), particles_, gradient_correction_, state_.sums, &velocity, !at_k);
}

template <int dim>
void IsphSolver<dim>::solve_pressure(StepReport &report) {
  {
    Stopwatch watch(report.t_assembly);
    pressure_equation_.assemble(view());
  }
  report.ppe = linear_solver_->solve(pressure_equation_.matrix(), pressure_equation_.rhs(), pressure_equation_.solution(),
                                     &pressure_equation_.row_ids());
  report.t_ppe_transfer = report.ppe.transfer_seconds;
  report.t_ppe_setup = report.ppe.setup_seconds;
  report.t_ppe_solve = report.ppe.solve_seconds;
  if (!report.ppe.converged) {
    std::ostringstream s;
    s << "the pressure Poisson equation did not converge: relative residual " << report.ppe.relative_residual
      << " after " << report.ppe.iterations << " iterations (tolerance " << context_.settings.ppe.tolerance << ")";
    throw StepFailure(step_ + 1, time_ + state_.dt, StepFailure::no_particle, s.str());
  }
  pressure_equation_.scatter_solution(particles_.pressure);
  set_wall_pressures(state_.walls, particles_);
}

template <int dim>
typename IsphSolver<dim>::Checkpoint IsphSolver<dim>::checkpoint() const {
  return {time_, step_, linear_solver_->state(), open_counts_, next_id_, resorted_at_step_};
}

template <int dim>
void IsphSolver<dim>::restore(const Checkpoint &c) {
  time_ = c.time;
  step_ = c.step;
  open_counts_ = c.open_boundaries;
  next_id_ = std::max(next_id_, c.next_id);
  resorted_at_step_ = c.resorted_at_step;
  neighbours_.force_rebuild();
  linear_solver_->restore(c.linear_solver);
}

template <int dim>
double IsphSolver<dim>::fluid_volume_by_density() const {
  if (exchanged_) return std::numeric_limits<double>::quiet_NaN();
  return isph::fluid_volume_by_density(particles_, state_.sums, context_.lattice);
}

template class IsphSolver<2>;

}  // namespace isph
