#pragma once
// Neighbour upkeep (formulation §11 steps 1 and 5): the Verlet lists of a step — fluid, wall, dummy
// and buffer particles among themselves, and, with `isph.skeleton_sums: direct`, fluid particles to
// the skeleton points separately (only the fluid fraction needs them, and there are many of them;
// by default the skeleton table replaces them). They are built when forced (start, restart) and
// at a re-sort: `reorder_interval` steps after the last re-sort (the solver's schedule,
// checkpointed so that restarts stay bit-identical) the particles are physically re-sorted by cell
// key, which keeps pair loops streaming through memory. In between, once some particle has moved
// half the skin from where the lists were built, only the lists near the particles that did are
// renewed — until that would renew a large part of them, when all are built again (a free
// overfall's few fast particles used to force a full build on nearly every update;
// docs/performance.md, "Partial refreshes of the lists").
#include "isph/neighbours/neighbour_list.hpp"
#include "isph/particles/particle_set.hpp"
#include "isph/step/step_context.hpp"

namespace isph {

template <int dim>
class NeighbourSearch {
 public:
  struct Update {
    bool rebuilt = false;    ///< some lists changed
    bool refreshed = false;  ///< only those near particles that moved (no full build)
    bool resorted = false;   ///< the particle order changed (the PPE rows with it)
  };

  /// Builds or renews the lists if needed; with `resort_due` re-sorts the particles by cell key first.
  Update update(const StepContext<dim> &context, ParticleSet<dim> &particles, bool resort_due);
  /// The next update builds all lists (after a restart).
  void force_rebuild() { force_rebuild_ = true; }

  const NeighbourList<dim> &all() const { return all_; }
  const NeighbourList<dim> &skeleton() const { return skeleton_; }

  /// A refresh that would renew more than this fraction of the lists builds them all instead (which
  /// also clears the marks of the moved particles): docs/performance.md measures 0.1–0.5
  /// ("Partial refreshes of the lists").
  static constexpr double refresh_fraction = 0.1;

 private:
  void build(const StepContext<dim> &context, const ParticleSet<dim> &particles);
  /// Renews the lists near the particles marked in moved_; false if a full build should be done.
  bool refresh(const StepContext<dim> &context, const ParticleSet<dim> &particles, double skin);
  /// The particle masks of the lists: those the fluid–wall list lists and finds (fluid, wall,
  /// dummy, buffer), and the fluid and the skeleton points of the skeleton list.
  void classify(const ParticleSet<dim> &particles);
  bool direct_skeleton(const StepContext<dim> &context) const;
  std::size_t refresh_limit() const {
    return static_cast<std::size_t>(refresh_fraction * static_cast<double>(wanted_count_));
  }

  NeighbourList<dim> all_, skeleton_;
  CellIndex<dim> order_;  ///< the cell order of a re-sort (kept: no reallocation per re-sort)
  std::vector<std::uint8_t> wanted_, fluid_, skeleton_points_;
  std::vector<std::uint8_t> moved_;  ///< moved half the skin from the last build (since then)
  std::size_t wanted_count_ = 0;
  bool force_rebuild_ = true;
};

}  // namespace isph
