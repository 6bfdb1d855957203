#pragma once
// What a case will ask of the machine, estimated from its geometry and settings alone — before any
// particle or cell exists — so that a case the machine cannot hold is refused in a second with the
// estimate in the message rather than found by the allocator after minutes (docs/hostile-input.md
// gives the per-item sizes and how they were calibrated against measured peak memory).
#include <cstdint>
#include <ostream>
#include <string>

#include "coupling/case/case.hpp"

namespace isph {

struct ResourceEstimate {
  // The particle solver. Fluid: the initial water, or for an inflow the whole domain it may fill.
  double fluid = 0, skeleton = 0, boundary = 0;  ///< particles (boundary: wall, dummy, buffer)
  double neighbours_per_particle = 0;            ///< within the Verlet radius 2h + skin, in the pores
  double neighbour_pairs = 0;
  double particle_bytes = 0;  ///< field table, neighbour lists, PPE matrix and its AMG hierarchy
  // The FE reference.
  double fe_cells = 0, fe_dofs = 0;
  double fe_bytes = 0;
};

/// Which solvers a command will run (their peaks do not overlap: the FE state is released before
/// the particles step).
enum class SolverUse { particles, reference, both };

ResourceEstimate estimate_resources(const Case &c);

/// A fraction (0.8) of the machine's physical memory: the default of --max-memory.
std::uint64_t default_memory_budget();

/// Refuses the case (CaseError at the key that drives the larger part, exit 2) when the estimate
/// of what `use` runs exceeds `budget_bytes` (0: default_memory_budget()).
void require_within_memory_budget(const Case &c, const ResourceEstimate &e, SolverUse use, std::uint64_t budget_bytes);

/// "12 345 fluid, 6 789 skeleton, 1 234 boundary particles, 1.2e6 neighbour pairs, 0.35 GB; FE …"
void print_resource_estimate(std::ostream &out, const ResourceEstimate &e);

/// A byte count as "1.5 GB" / "820 MB".
std::string format_bytes(double bytes);

}  // namespace isph
