#pragma once
// Open boundaries with a prescribed discharge (formulation §14): the inflow buffer and the outflow
// sink. They act once per step, after the particles have moved:
//
//  - inlet (§14.2): a buffer particle that has crossed the inlet plane becomes fluid with its
//    velocity U_in, and a copy of it is spawned one buffer depth (columns · d_0) upstream, so the
//    buffer keeps its columns exactly d_0 apart and a new column appears each time the upstream-most
//    one has advanced by d_0. Each converted particle carries V_0: the fluid volume entering is
//    m V_0 U_in / d_0 = q per unit time (Case::inflow_speed).
//  - outlet (§14.3): fluid particles downstream of `boundaries.outflow.x`, or below the domain
//    (the free overfall), are removed; each carried φV = V_0 out.
//
// In the PPE the buffer is a moving wall (formulation §14.2, option of §13.2 as implemented in
// boundaries/wall_extrapolation.hpp): no rows of its own, pressures extrapolated from the fluid with
// the hydrostatic offset, and U_in as the wall velocity in the source, so the inlet prescribes the
// normal velocity (the discharge) and lets the pressure follow the reservoir.
//
// New particles take global ids from a counter that only grows (ids are never reused); removal
// keeps the order of the rest; the caller re-sorts by cell key and rebuilds the neighbour lists
// whenever the set changed.
#include <cstdint>
#include <optional>

#include "coupling/case/case.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

/// Particles that crossed the open boundaries, counted since the start of the run.
struct OpenBoundaryCounts {
  std::int64_t entered = 0;  ///< buffer particles that became fluid
  std::int64_t left = 0;     ///< fluid particles removed by the sink
};

template <int dim>
class OpenBoundaries {
 public:
  explicit OpenBoundaries(const Case &c);

  bool active() const { return inlet_.has_value() || outlet_x_.has_value(); }

  /// Converts, spawns and removes particles; returns whether the set changed. New particles take
  /// ids from `next_id` (advanced).
  bool exchange(const StepContext<dim> &context, ParticleSet<dim> &particles, OpenBoundaryCounts &counts,
                std::uint64_t &next_id) const;

 private:
  struct Inlet {
    Vec<dim> point;   ///< on the inlet plane
    Vec<dim> normal;  ///< unit normal into the fluid
    double depth;     ///< columns · d_0: how far upstream a replacement buffer particle starts
  };
  std::optional<Inlet> inlet_;
  std::optional<double> outlet_x_;
  double floor_y_;  ///< the domain's lower bound: fluid falling below it has left (the overfall)
};

}  // namespace isph
