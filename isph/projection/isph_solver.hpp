#pragma once
// The Enhanced ISPH projection solver (formulation §11), deal.II-tutorial style: one class for the
// problem with a few verbs — set up (the constructor), advance one step, checkpoint and restore —
// because the building blocks are separate objects and each stage of the step is a function of its
// own file taking explicit inputs (the StepContext, the neighbours, the particles and the StepState
// of the step so far). The published schemes act where the step calls their role
// (isph/schemes/); the step itself is `advance()` in isph_solver.cpp. docs/architecture.md maps it.
#include <memory>

#include "coupling/case/case.hpp"
#include "isph/boundaries/open_boundaries.hpp"
#include "isph/diagnostics/probes.hpp"
#include "isph/ppe/linear_solver.hpp"
#include "isph/ppe/pressure_equation.hpp"
#include "isph/porous/skeleton_table.hpp"
#include "isph/schemes/registry.hpp"
#include "isph/step/step_failure.hpp"
#include "isph/step/step_report.hpp"
#include "isph/step/step_state.hpp"

namespace isph {

template <int dim>
class IsphSolver {
 public:
  /// Sets up the run and evaluates the porous state of the initial particles (φ, V = V_0/φ).
  IsphSolver(const Case &c, ParticleSet<dim> particles);

  /// One projection step k → k+1. Throws StepFailure (the state is then not usable).
  StepReport advance();

  double time() const { return time_; }
  long step() const { return step_; }
  const ParticleSet<dim> &particles() const { return particles_; }
  double smoothing_length() const { return context_.kernel.h(); }
  /// The skeleton table's spacing and measured error (empty in clear water or with direct sums).
  const typename SkeletonTable<dim>::Accuracy &skeleton_table_accuracy() const { return skeleton_table_.accuracy(); }
  /// Sums over the clear-water lattice (formulation §6.4).
  const LatticeSums &lattice() const { return context_.clear_water; }

  /// What, besides the particles (which hold every field that influences the next step), a restart
  /// needs to repeat the uninterrupted run bit for bit: neighbour sums do not depend on the list
  /// history, the next scheduled re-sort follows from the last one, the AMG hierarchy is rebuilt
  /// from its saved matrix.
  struct Checkpoint {
    double time;
    long step;
    LinearSolverState linear_solver;
    OpenBoundaryCounts open_boundaries;
    std::uint64_t next_id;  ///< the global id the next spawned particle takes
    long resorted_at_step;  ///< the step whose starting state was last re-sorted by cell key
  };
  Checkpoint checkpoint() const;
  void restore(const Checkpoint &checkpoint);

  /// Particles through the inlet and the outlet since the start (formulation §14).
  const OpenBoundaryCounts &open_boundary_counts() const { return open_counts_; }
  bool has_open_boundaries() const { return open_boundaries_.active(); }

  /// Probes at the current positions (build one per set of readings).
  ProbeSampler<dim> probes() const { return ProbeSampler<dim>(context_, particles_); }
  double pressure_head_at(const Vec<dim> &point) const { return probes().pressure_head(point); }
  double surface_elevation_at(double x) const { return probes().surface_elevation(x); }
  /// The fluid volume the summation density measures at the predicted state of the last step
  /// (diagnostics/volumes.hpp); NaN after a step that exchanged particles through the open
  /// boundaries (its sums belong to the set before the exchange).
  double fluid_volume_by_density() const;
  /// ε_i = Γ_i/Γ_lat(φ_i) − 1 at the start of the last step (formulation §8.4; 0 but for fluid),
  /// in the particles' order of that step: another size after a step that exchanged particles.
  const std::vector<double> &last_density_deviation() const { return state_.deviation_k; }

 private:
  StepView<dim> view() const { return {context_, neighbours_, particles_, state_}; }
  /// Why the particles are re-sorted by cell key, if they are.
  enum class Resort { no, scheduled, after_exchange };
  void update_neighbours(Resort resort, StepReport &report);
  void evaluate_porous(const std::vector<Vec<dim>> &u_kinematic);
  void evaluate_state(const std::vector<Vec<dim>> &u_source, const std::vector<Vec<dim>> &u_kinematic,
                      PositionState state, StepReport &report);
  void solve_pressure(StepReport &report);

  void exchange_through_open_boundaries(StepReport &report);

  StepContext<dim> context_;
  SchemeSet<dim> schemes_;
  OpenBoundaries<dim> open_boundaries_;
  GradientCorrection<dim> gradient_correction_;
  NeighbourSearch<dim> neighbours_;
  PressureEquation<dim> pressure_equation_;
  std::unique_ptr<LinearSolver> linear_solver_;
  ParticleSet<dim> particles_;
  SkeletonTable<dim> skeleton_table_;
  StepState<dim> state_;
  double time_ = 0.0;
  long step_ = 0;
  OpenBoundaryCounts open_counts_;
  std::uint64_t next_id_ = 0;
  long resorted_at_step_;  ///< see Checkpoint; a fresh start re-sorts at step 0
  bool exchanged_ = false;  ///< the last step changed the particle set
};

}  // namespace isph
