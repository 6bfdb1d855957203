#pragma once
// What one step did and what it cost; the run driver accumulates it, the benchmark reports it.
#include "isph/ppe/linear_solver.hpp"

namespace isph {

struct StepReport {
  double dt = 0.0;
  double max_speed = 0.0;                ///< max |u| over fluid particles after the step [m/s]
  double max_divergence_error = 0.0;     ///< max |∇·u^{k+1} + (1/φ) Dφ/Dt| Δt over interior fluid particles
                                         ///< (0 on steps between isph.divergence_check_interval)
  int surface_particles = 0;
  LinearSolveReport ppe;
  bool neighbours_rebuilt = false;
  // wall time per stage [s]; t_porous (the skeleton sums, formulation §4) is part of t_pairs
  double t_neighbours = 0.0, t_porous = 0.0, t_pairs = 0.0, t_assembly = 0.0, t_ppe_transfer = 0.0, t_ppe_setup = 0.0,
         t_ppe_solve = 0.0;
};

/// The stage split summed over steps [s] (isph_bench's columns, summary.json's stage_seconds).
struct StageSeconds {
  double neighbours = 0.0, porous_state = 0.0, pair_loops = 0.0, ppe_assembly = 0.0, ppe_transfer = 0.0,
         amg_setup = 0.0, krylov = 0.0;
  long amg_rebuilds = 0;

  void add(const StepReport &r) {
    neighbours += r.t_neighbours;
    porous_state += r.t_porous;
    pair_loops += r.t_pairs - r.t_porous;
    ppe_assembly += r.t_assembly;
    ppe_transfer += r.t_ppe_transfer;
    amg_setup += r.t_ppe_setup;
    krylov += r.t_ppe_solve;
    amg_rebuilds += r.ppe.preconditioner_rebuilt;
  }
  double total() const {
    double t = 0.0;
    visit(*this, [&](const char *, double seconds) { t += seconds; });
    return t;
  }
  /// f(name, seconds) for each stage, in the order of isph_bench's columns (S: [const] StageSeconds).
  template <typename S, typename F>
  static void visit(S &s, F &&f) {
    f("neighbours", s.neighbours);
    f("porous_state", s.porous_state);
    f("pair_loops", s.pair_loops);
    f("ppe_assembly", s.ppe_assembly);
    f("ppe_transfer", s.ppe_transfer);
    f("amg_setup", s.amg_setup);
    f("krylov", s.krylov);
  }
};

}  // namespace isph
