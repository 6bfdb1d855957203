#include "coupling/discretisation/resource_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace isph {

namespace {
// Bytes per item, from measured peak resident memory (docs/hostile-input.md, "Resource
// estimate"); each rounded up so that the estimate stays above what a run takes.
constexpr double bytes_per_particle = 1500;  // field table, sort keys, cell lists, step scratch
constexpr double bytes_per_pair = 44;        // neighbour index and its build buffer, kernel value and gradient
constexpr double bytes_per_ppe_entry = 60;   // CSR + hypre IJ + ParCSR copies + AMG levels
constexpr double bytes_per_dof = 4000;       // sparsity, matrix, UMFPACK factors, vectors
constexpr double fixed_bytes = 200e6;        // the program and its libraries (deal.II, MPI, hypre)
constexpr double cells_per_target_cell = 1.45;  // the zone mesher's cells per (mesh_size)² of area
constexpr double dofs_per_cell_and_k2 = 1.1;    // Q_k DoFs per cell over k² (boundary DoFs)

double polygon_area(const Polygon &p) { return std::abs(p.area()); }
}  // namespace

ResourceEstimate estimate_resources(const Case &c) {
  ResourceEstimate e;
  const double d0 = c.isph.particle_spacing, ds = c.isph.skeleton_spacing;
  double fluid_area = 0, porous_area = 0, wall_area = 0;
  for (const Region &r : c.regions) {
    const double a = polygon_area(r.polygon);
    if (r.kind == RegionKind::fluid) fluid_area += a;
    if (r.kind == RegionKind::porous) porous_area += a;
    if (r.kind == RegionKind::wall) wall_area += a;
  }
  const double domain_area = (c.domain.max.x() - c.domain.min.x()) * (c.domain.max.y() - c.domain.min.y());
  const bool fills = c.boundaries.inflow || c.isph.initial_state == InitialState::seepage;
  e.fluid = (fills ? domain_area : fluid_area) / (d0 * d0);
  e.skeleton = porous_area / (ds * ds);
  double boundary_length = 0;
  for (const Wall &w : c.walls) boundary_length += w.polyline.length() * c.layers_or_auto(w.layers);
  e.boundary = boundary_length / d0 + wall_area / (d0 * d0);
  if (c.boundaries.inflow) e.boundary += static_cast<double>(c.inlet_particles()) * c.inlet_columns();

  // Fluid and boundary particles hold neighbour lists (the skeleton does not move); within the
  // porous body a fluid particle also sees the skeleton points at their spacing d_s.
  const double disc = M_PI * c.neighbour_cell_size() * c.neighbour_cell_size();
  const double in_pores = std::min(e.fluid, porous_area / (d0 * d0));
  e.neighbours_per_particle = disc / (d0 * d0) + (porous_area > 0 ? disc / (ds * ds) : 0.0);
  e.neighbour_pairs = (e.fluid + e.boundary) * disc / (d0 * d0) + in_pores * disc / (ds * ds);
  const double particles = e.fluid + e.skeleton + e.boundary;
  const double ppe_entries = e.fluid * disc / (d0 * d0);
  e.particle_bytes = fixed_bytes + particles * bytes_per_particle + e.neighbour_pairs * bytes_per_pair +
                     ppe_entries * bytes_per_ppe_entry;
  // The skeleton table (isph/porous/skeleton_table.hpp): nodes at h/16 over the skeleton's box grown
  // by the support, 16 bytes per node and material; twice the porous area bounds the box.
  if (porous_area > 0 && c.isph.skeleton_sums == SkeletonSums::table) {
    const double node_spacing = c.smoothing_length() / 16.0;
    e.particle_bytes += 2.0 * porous_area / (node_spacing * node_spacing) * 16.0 * static_cast<double>(c.materials.size());
  }

  // Zone mesh cells at the target size, then global refinement (×4 each) and the adaptive cycles
  // (each refines a fraction of the cells into 4); Q_k has about k² DoFs per cell.
  const ReferenceSettings &r = c.reference;
  e.fe_cells = cells_per_target_cell * porous_area / (r.mesh_size * r.mesh_size) * std::pow(4.0, r.global_refinements) *
               std::pow(1.0 + 3.0 * r.refine_fraction, r.adaptive_cycles);
  e.fe_dofs = dofs_per_cell_and_k2 * e.fe_cells * r.degree * r.degree;
  e.fe_bytes = fixed_bytes + e.fe_dofs * bytes_per_dof;
  return e;
}

std::uint64_t default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t(8) << 30;
  return static_cast<std::uint64_t>(0.8 * static_cast<double>(pages) * static_cast<double>(page));
}

std::string format_bytes(double bytes) {
  char s[32];
  if (bytes >= 1e9) std::snprintf(s, sizeof s, "%.3g GB", bytes / 1e9);
  else std::snprintf(s, sizeof s, "%.3g MB", bytes / 1e6);
  return s;
}

void require_within_memory_budget(const Case &c, const ResourceEstimate &e, SolverUse use, std::uint64_t budget_bytes) {
  const double budget = static_cast<double>(budget_bytes ? budget_bytes : default_memory_budget());
  const std::string limit = " exceeds the memory limit of " + format_bytes(budget) + " (--max-memory; default 80 % of this machine's)";
  if (use != SolverUse::reference && e.particle_bytes > budget) {
    char s[200];
    std::snprintf(s, sizeof s, "the particle solver needs about %s (%.3g fluid, %.3g skeleton, %.3g boundary particles, %.3g neighbour pairs);",
                  format_bytes(e.particle_bytes).c_str(), e.fluid, e.skeleton, e.boundary, e.neighbour_pairs);
    const bool skeleton_drives = e.skeleton > e.fluid + e.boundary;
    c.fail(skeleton_drives ? "isph.skeleton_spacing" : "isph.particle_spacing",
           std::string(s) + limit + (skeleton_drives ? "; coarsen isph.skeleton_spacing" : "; coarsen isph.particle_spacing"));
  }
  if (use != SolverUse::particles && e.fe_bytes > budget) {
    char s[160];
    std::snprintf(s, sizeof s, "the FE reference needs about %s (%.3g cells, %.3g DoFs);", format_bytes(e.fe_bytes).c_str(),
                  e.fe_cells, e.fe_dofs);
    c.fail(c.reference.global_refinements > 0 ? "reference.global_refinements" : "reference.mesh_size", std::string(s) + limit);
  }
}

void print_resource_estimate(std::ostream &out, const ResourceEstimate &e) {
  char s[240];
  std::snprintf(s, sizeof s,
                "estimate   particles: %.3g fluid (at most), %.3g skeleton, %.3g boundary; up to %.0f neighbours each, "
                "%.3g pairs; %s\n",
                e.fluid, e.skeleton, e.boundary, e.neighbours_per_particle, e.neighbour_pairs,
                format_bytes(e.particle_bytes).c_str());
  out << s;
  std::snprintf(s, sizeof s, "           FE reference: %.3g cells, %.3g DoFs; %s\n", e.fe_cells, e.fe_dofs,
                format_bytes(e.fe_bytes).c_str());
  out << s;
}

}  // namespace isph
