#pragma once
// Neighbour upkeep (formulation §11 steps 1 and 5): the Verlet lists of a step — fluid, wall, dummy
// and buffer particles among themselves, and, with `isph.skeleton_sums: direct`, fluid particles to
// the skeleton points separately (only the fluid fraction needs them, and there are many of them;
// by default the skeleton table replaces them). They are rebuilt when some
// particle has moved more than half the skin, or when forced (start, restart). `reorder_interval`
// steps after the last re-sort (the solver's schedule, checkpointed so that restarts stay
// bit-identical) the particles are physically re-sorted by cell key, which keeps pair loops
// streaming through memory.
#include "isph/neighbours/neighbour_list.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

template <int dim>
class NeighbourSearch {
 public:
  struct Update {
    bool rebuilt = false;
    bool resorted = false;  ///< the particle order changed (the PPE rows with it)
  };

  /// Rebuilds if needed; with `resort_due` re-sorts the particles by cell key first.
  Update update(const StepContext<dim> &context, ParticleSet<dim> &particles, bool resort_due);
  /// The next update rebuilds (after a restart).
  void force_rebuild() { force_rebuild_ = true; }

  const NeighbourList<dim> &all() const { return all_; }
  const NeighbourList<dim> &skeleton() const { return skeleton_; }

 private:
  void build(const StepContext<dim> &context, const ParticleSet<dim> &particles);
  /// The fluid–wall list's particles (fluid, wall, dummy, buffer): those it lists and finds.
  const std::vector<std::uint8_t> &wanted(const ParticleSet<dim> &particles);

  NeighbourList<dim> all_, skeleton_;
  CellIndex<dim> order_;  ///< the cell order of a re-sort (kept: no reallocation per re-sort)
  std::vector<std::uint8_t> wanted_;
  bool force_rebuild_ = true;
};

}  // namespace isph
