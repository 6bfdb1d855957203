#pragma once
// The steady Darcy–Forchheimer seepage reference behind a deal.II-free interface: what the `isph
// seepage` command and the coupling layer use (solve a case, sample the head at transducers and
// particle positions, write the results). The solver itself is SeepageProblem<dim>
// (reference/seepage_problem.hpp); only reference/ compiles deal.II headers.
#include <functional>
#include <iosfwd>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/case/case.hpp"
#include "coupling/materials/resistance.hpp"

namespace isph::reference {

template <int dim>
class SeepageProblem;

/// The nonlinear solve, the active set or the upstream-level search did not converge. The message
/// is a one-line diagnosis; no result is reported.
class NonConvergence : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One nonlinear iteration (the convergence history).
struct IterationRecord {
  int cycle = 0;                 ///< adaptive refinement cycle
  int level_iteration = 0;       ///< solve of the upstream-level search (0 when H1 is given)
  int stage = 0;                 ///< continuation stage (0: Darcy start, then Forchheimer)
  int active_set_iteration = 0;  ///< primal–dual active-set iteration on the seepage face
  int iteration = 0;             ///< Newton/Picard iteration within the active-set iteration
  std::string step;              ///< "newton", "newton-lagged" (k_r lagged) or "picard"
  double step_length = 1.0;      ///< accepted line-search step
  double residual = 0.0;         ///< ‖R_free‖ / ‖R‖ after the step
  double upstream_level = 0.0;   ///< H1 of this solve [m]
};

/// The state at the end of one adaptive cycle (the mesh study of seepage-reference §9, V6).
struct CycleSummary {
  int cycle = 0;
  unsigned cells = 0, dofs = 0;
  double upstream_level = 0.0;  ///< H1 [m]
  double discharge_in = 0.0;    ///< Q_in [m²/s]
  double discharge_out = 0.0;   ///< Q_out [m²/s]
  double exit_height = 0.0;     ///< height of the exit point [m]
  std::vector<double> probe_pressure_heads;  ///< at the case's probe points [m]
};

struct SeepageSummary {
  double upstream_level = 0.0;    ///< H1 [m] (given, or found from the inflow q)
  double tailwater_level = 0.0;   ///< H2 [m]
  bool level_from_discharge = false;
  double target_discharge = std::numeric_limits<double>::quiet_NaN();  ///< q* [m²/s] when H1 is searched
  double discharge_in = 0.0;      ///< consistent reaction flux through the reservoir face [m²/s]
  double discharge_out = 0.0;     ///< through the tailwater face and the seepage face [m²/s]
  double seepage_discharge = 0.0; ///< the part of Q_out through the seepage face [m²/s]
  double mass_balance_error = 0.0;  ///< |Q_in − Q_out| / max(|Q_in|, |Q_out|)
  double exit_point[2] = {0.0, 0.0};  ///< top of the wetted seepage face (or of the tailwater face) [m]
  unsigned seepage_nodes = 0;     ///< active (wetted) DoFs on the seepage face
  double epsilon = 0.0, delta = 0.0;  ///< final regularisation ε, δ [m]
  int newton_iterations = 0;      ///< all nonlinear iterations (Newton and Picard)
  int picard_steps = 0;           ///< Picard fallback steps among them
  int active_set_iterations = 0;
  int level_iterations = 0;       ///< solves of the upstream-level search
  unsigned dofs = 0, cells = 0;
  int cycles = 0;
  double wall_time = 0.0;         ///< [s]
  std::vector<CycleSummary> cycle_summaries;
  std::vector<IterationRecord> history;
};

/// Solves the steady seepage of a case (seepage-reference §8) and answers questions about it.
class Seepage {
 public:
  /// Checks the case for what the reference needs (levels, gravity, a porous body); throws
  /// CaseError. `progress` (may be null) receives one line per nonlinear iteration.
  explicit Seepage(const Case &c, std::ostream *progress = nullptr);
  ~Seepage();
  Seepage(const Seepage &) = delete;
  Seepage &operator=(const Seepage &) = delete;

  /// Head-loss coefficients (a, b) as a field of position instead of the zones' constants (the
  /// particles' porosity: isph/setup/continuum_reference.hpp); before run(). a > 0 in the body.
  void set_resistance_field(std::function<HeadLossCoefficients(const Vec2 &)> field);

  /// Meshes, solves, refines (`reference.adaptive_cycles`). Throws NonConvergence.
  void run();

  const SeepageSummary &summary() const;
  /// Piezometric head h [m] at points; points are found on the boundary too (seepage-reference
  /// §12.10); NaN for points outside the porous body.
  std::vector<double> head_at(const std::vector<Vec2> &points) const;
  /// Pressure head ψ = h − z = p/(ρg) [m] at points (NaN outside the porous body).
  std::vector<double> pressure_head_at(const std::vector<Vec2> &points) const;
  /// The phreatic line ψ_h = 0 inside the body, ordered by x.
  std::vector<Vec2> phreatic_line() const;
  /// Free-surface elevation [m] at abscissa x (a gauge station): the phreatic line inside the body,
  /// the seepage face below the exit point, H1 upstream and H2 downstream of the body.
  double free_surface_elevation(double x) const;
  /// The solution as VTU: head, pressure head, Darcy velocity, k_r, material.
  void write_vtu(std::ostream &out) const;

 private:
  std::unique_ptr<SeepageProblem<2>> problem_;
};

}  // namespace isph::reference
