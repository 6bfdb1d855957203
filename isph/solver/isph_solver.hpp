#pragma once
// The Enhanced ISPH projection solver (formulation §11), one class with a fixed sequence of verbs
// per step, deal.II-tutorial style:
//
//   update_neighbours → boundary_state(k) → predict → boundary_state(*) → detect_free_surface
//   → solve_pressure (assemble + solve the PPE) → correct → stabilise → move
//
// Boundaries are wall and dummy particle layers whose pressure is extrapolated from the fluid
// (Adami et al. 2012, V-weighted, substituted implicitly into the PPE — formulation §13.2,
// option B). The Neumann condition ∂p/∂n = ρ (g − a_w)·n enters once, through that extrapolation;
// the boundary particles carry the extrapolated fluid velocity into the HS source with its normal
// component replaced by the wall's (the kinematic part, (ρ/Δt)(u − u_w)·n, of the same condition),
// so a fluid at rest sees no velocity jump while fluid moving into a wall is repelled
// (docs/formulation-notes.md, "Wall boundary condition").
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/case/case.hpp"
#include "coupling/materials/resistance.hpp"
#include "isph/kernel/wendland.hpp"
#include "isph/neighbours/neighbour_list.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/ppe/csr_matrix.hpp"
#include "isph/ppe/linear_solver.hpp"
#include "isph/schemes/gradient_correction.hpp"
#include "isph/solver/lattice_reference.hpp"

namespace isph {

/// Why a step could not be completed; the run stops with this one-line diagnosis (exit code 3).
class StepFailure : public std::runtime_error {
 public:
  StepFailure(long step, double time, std::uint64_t particle, const std::string &what);
  long step;
  double time;
  std::uint64_t particle;  ///< global id, or UINT64_MAX if no single particle is to blame
};

/// What one step did and what it cost.
struct StepReport {
  double dt = 0.0;
  double max_speed = 0.0;                ///< max |u| over fluid particles after the step [m/s]
  double max_divergence_error = 0.0;     ///< max |∇·u^{k+1}| Δt over interior fluid particles
  int surface_particles = 0;
  LinearSolveReport ppe;
  bool neighbours_rebuilt = false;
  // wall time per stage [s]
  double t_neighbours = 0.0, t_pairs = 0.0, t_assembly = 0.0, t_ppe_transfer = 0.0, t_ppe_setup = 0.0,
         t_ppe_solve = 0.0;
};

/// Free-surface state of a fluid particle (formulation §12.4).
enum class SurfaceState : std::uint8_t { interior = 0, surface = 1, isolated = 2, band = 3 };

template <int dim>
class IsphSolver {
 public:
  IsphSolver(const Case &c, ParticleSet<dim> particles);

  /// One projection step k → k+1. Throws StepFailure (the state is then not usable).
  StepReport advance();

  double time() const { return time_; }
  long step() const { return step_; }
  const ParticleSet<dim> &particles() const { return particles_; }
  double smoothing_length() const { return kernel_.h(); }
  const LatticeSums &lattice() const { return lattice_; }
  /// The lattice Shepard sum Γ_lat(φ) at the local spacing d_0 φ^(−1/D) (formulation §8.4).
  double lattice_shepard(double phi) const;
  /// Dφ/Dt of each fluid particle at the predicted state of the last step (formulation §10.1).
  const std::vector<double> &porosity_rate() const { return phi_rate_; }

  /// Everything that, with the particles, determines the rest of the run: a run restarted from it
  /// repeats the uninterrupted run bit for bit (neighbour sums are order-independent of the list
  /// history, re-sorts happen at fixed steps, the AMG hierarchy is rebuilt from its saved matrix).
  struct Checkpoint {
    double time;
    long step;
    std::vector<Vec<dim>> acceleration;
    LinearSolverState linear_solver;
  };
  Checkpoint checkpoint() const;
  void restore(const Checkpoint &checkpoint);

  /// The fluid volume as the particles' summation density measures it, Σ_i φ_i V_i Γ_lat/Γ_i over
  /// fluid particles with a full kernel support (λ_min(B) ≥ 0.9) plus φ_i V_i over the others (at
  /// the predicted positions of the last step): equal to Σ φ V when the fluid is not compressed.
  double fluid_volume_by_density() const;

  /// Pressure head p/(ρ g) at a point by linear moving least squares over fluid and boundary
  /// particles with Shepard weights (Shepard where the fit is degenerate; 0 where no fluid is near).
  double pressure_head_at(const Vec<dim> &point) const;
  /// Free-surface elevation at abscissa x: the highest fluid particle within d_0 of x plus half its
  /// spacing (benchmarks.md §3.6), NaN where there is no fluid.
  double surface_elevation_at(double x) const;

 private:
  void update_neighbours(bool at_step_start, StepReport &report);
  void porous_state(const std::vector<Vec<dim>> &u);
  double lattice_neighbours(double phi) const;
  double table_lookup(const std::vector<double> &values, double phi) const;
  void reorder_particles();
  void boundary_state(const std::vector<Vec<dim>> &u_source, const std::vector<Vec<dim>> &u_kinematic, bool with_ghosts);
  void shepard_and_gc();
  void velocity_divergence(const std::vector<Vec<dim>> &u, std::vector<double> &divergence) const;
  double choose_time_step() const;
  void predict(double dt);
  void detect_free_surface();
  bool scan_region_is_empty(std::size_t i) const;
  void assemble_pressure_equation(double dt);
  void pin_floating_components(const std::vector<std::uint8_t> &anchored, double dt);
  void solve_pressure(double dt, StepReport &report);
  void correct(double dt);
  void stabilise(double dt);
  void move(double dt, StepReport &report);
  void check_state() const;

  bool is_fluid(std::size_t i) const { return particles_.kind[i] == ParticleKind::fluid; }
  bool is_boundary(std::size_t i) const {
    const ParticleKind k = particles_.kind[i];
    return k == ParticleKind::wall || k == ParticleKind::dummy || k == ParticleKind::buffer;
  }

  // problem data
  const Case &case_;
  WendlandQuintic<dim> kernel_;
  CellGrid<dim> grid_;
  LatticeSums lattice_;
  double rho0_, nu_, d0_, hl_factor_, viscous_factor_, identity_scale_;
  Vec<dim> gravity_;
  std::unique_ptr<LinearSolver> linear_solver_;

  // state
  ParticleSet<dim> particles_;
  double time_ = 0.0;
  long step_ = 0;
  std::vector<Vec<dim>> acceleration_;  ///< (u^{k+1} − u^k)/Δt of the last step, for the surface pressure

  // neighbours: fluid, wall, dummy and buffer particles among themselves; fluid particles to the
  // skeleton points separately (only the fluid fraction needs them, and there are many of them)
  NeighbourList<dim> neighbours_;
  NeighbourList<dim> skeleton_neighbours_;
  double search_radius_;
  bool force_rebuild_ = true;

  // porous medium (formulation §3–§5): per material, the solid fraction and the closure
  struct MaterialData {
    double solid_fraction;  ///< φ_p = 1 − n_w
    double d50;
    const ResistanceClosure *closure;
    ClosureParameters parameters;
  };
  std::vector<MaterialData> materials_;
  double skeleton_shepard_ = 1.0;  ///< Γ_s, the skeleton lattice's Shepard sum (formulation §4.2)
  double phi_floor_ = 0.0;
  std::vector<double> table_phi_, table_shepard_, table_neighbours_;  ///< Γ_lat(φ), lattice neighbours(φ)
  std::vector<double> phi_rate_, drag_c1_, drag_c2_;

  // per-step work arrays
  std::vector<Vec<dim>> x_old_, u_old_, u_star_;
  std::vector<double> shepard_, divergence_, epsilon_old_, divergence_old_, rhs_;
  std::vector<Tensor<dim>> correction_;
  std::vector<double> lambda_min_;
  std::vector<int> neighbour_count_;  ///< non-skeleton neighbours within the support
  std::vector<Vec<dim>> normal_;
  std::vector<SurfaceState> surface_;
  std::vector<double> surface_pressure_;
  // boundary extrapolation (CSR over boundary particles; empty rows elsewhere)
  std::vector<std::uint64_t> ex_offsets_;
  std::vector<std::uint32_t> ex_fluid_;
  std::vector<double> ex_weight_;
  std::vector<double> ex_hydrostatic_;  ///< β_b = ρ_0 (g − a_b)·Σ ω_bf (x_b − x_f)
  std::vector<Vec<dim>> u_boundary_source_, u_boundary_ghost_;
  // PPE
  std::vector<int> row_of_;
  std::vector<std::uint32_t> particle_of_row_;
  CsrMatrix matrix_;
  /// Per-thread assembly buffers, kept between steps so that their memory is reused (fresh
  /// allocations of this size cost page faults comparable to the assembly itself).
  struct AssemblyBuffer {
    std::vector<int> columns, lengths, slot, touched;
    std::vector<double> values, value;
    std::vector<std::pair<int, double>> entries;
  };
  std::vector<AssemblyBuffer> assembly_buffers_;
  std::vector<double> ppe_rhs_, ppe_solution_;
  std::vector<double> relaxation_;  ///< the density-relaxation part of each particle's PPE source
  std::vector<double> implicit_;    ///< 1 + Δt (c_1 + c_2 |u^k|): the point-implicit drag factor of the step
};

}  // namespace isph
