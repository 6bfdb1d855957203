#include "coupling/case/schema.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace isph {

const CaseSchema &shared_case_schema() {
  // clang-format off
  static const CaseSchema schema({
    {"name", "string", "-", "required", "case identifier, used in outputs"},
    {"description", "string", "-", "\"\"", "one line shown by `isph check`"},
    {"dimension", "integer", "-", "2", "space dimension D (2; 3-D cases are not supported yet)"},

    {"fluid.density", "number", "kg/m³", "1000", "fluid density ρ_0"},
    {"fluid.kinematic_viscosity", "number", "m²/s", "1.0e-6", "kinematic viscosity ν"},
    {"gravity", "vector", "m/s²", "[0, -9.81]", "gravitational acceleration g"},

    {"domain.min", "point", "m", "required", "lower-left corner of the bounding box; particles leaving it stop the run"},
    {"domain.max", "point", "m", "required", "upper-right corner of the bounding box"},
    {"domain.periodic_x", "boolean", "-", "false", "periodic in x with period max.x − min.x (channel flows)"},
    {"domain.periodic_y", "boolean", "-", "false", "periodic in y with period max.y − min.y"},

    {"materials.<name>.porosity", "number", "-", "required", "porosity n_w ∈ (0, 1]"},
    {"materials.<name>.d50", "number", "m", "required", "characteristic grain size D (d50)"},
    {"materials.<name>.resistance.closure", "choice", "-", "ergun", "resistance closure: ergun, kozeny_carman, engelund or van_gent"},
    {"materials.<name>.resistance.alpha", "number", "-", "closure default", "linear (Darcy) coefficient α (150 ergun, 780 engelund, 1000 van_gent)"},
    {"materials.<name>.resistance.beta", "number", "-", "closure default", "quadratic (Forchheimer) coefficient β (1.75 ergun, 1.8 engelund, 1.1 van_gent)"},

    {"regions.<name>.kind", "choice", "-", "required", "fluid (initial water), porous (skeleton of a material) or wall (solid)"},
    {"regions.<name>.polygon", "polygon", "m", "required", "simple polygon [[x, y], ...], either orientation"},
    {"regions.<name>.material", "string", "-", "none", "material of a porous region (required for kind porous only)"},
    {"regions.<name>.layers", "integer", "-", "auto", "wall regions: particle layers inside the boundary (auto: ⌈2h/d_0⌉)"},
    {"regions.<name>.slip", "choice", "-", "no_slip", "wall regions: no_slip or free_slip"},

    {"walls.<name>.polyline", "polyline", "m", "required", "wall surface [[x, y], ...]"},
    {"walls.<name>.layers", "integer", "-", "auto", "particle layers behind the surface (auto: ⌈2h/d_0⌉; must reach 2h)"},
    {"walls.<name>.fluid_side", "choice", "-", "left", "side of the fluid, looking along the polyline: left or right"},
    {"walls.<name>.slip", "choice", "-", "no_slip", "no_slip or free_slip"},

    {"boundaries.inflow.segment", "segment", "m", "required", "inlet segment [[x, y], [x, y]]; fluid enters to its left"},
    {"boundaries.inflow.unit_discharge", "number", "m²/s", "required", "unit discharge q = Q/B through the inlet"},
    {"boundaries.inflow.max_velocity", "number", "m/s", "0.5", "largest inlet velocity U_in = q/L accepted (formulation §14.2: keep U_in < 0.5 m/s; lengthen the segment rather than raise this)"},
    {"boundaries.inflow.layers", "integer", "-", "auto", "buffer particle columns behind the inlet (auto: ⌈2h/d_0⌉)"},
    {"boundaries.outflow.x", "number", "m", "required", "fluid particles with x beyond this plane leave the domain"},
    {"boundaries.reservoir_level", "number", "m", "none", "upstream level H1 for the reference (none: found from the inflow q)"},
    {"boundaries.tailwater_level", "number", "m", "0", "downstream level H2 for the reference (0: free outfall)"},

    {"probes.points.<name>", "point", "m", "none", "point where the pressure head p/(ρg) is recorded"},
    {"probes.stations.<name>", "number", "m", "none", "abscissa x where the free-surface elevation is recorded"},

    {"measured.profiles.<name>.time", "number", "s", "required", "time of a measured free-surface profile η(x) (benchmarks.md §3.3)"},
    {"measured.profiles.<name>.file", "string", "-", "required", "its data file, relative to the case file: '#' comment lines, then one \"x eta\" pair [m] per line, x ascending"},
    {"measured.gauge", "string", "-", "none", "a probes.stations name: its time series is plotted against the profiles' η at its x (benchmarks.md §3.5)"},
    {"measured.score_from", "number", "s", "0", "first data time pooled into the overall RMS (benchmarks.md §3.6)"},
    {"measured.score_to", "number", "s", "auto", "last data time pooled into the overall RMS (auto: the last profile)"},
    {"measured.rms_target", "number", "m", "0.01", "verdict of `isph compare`: the overall RMS at most this (benchmarks.md §3.6: 10 mm, the digitisation noise is ±5 mm)"},

    {"isph.particle_spacing", "number", "m", "required", "reference particle spacing d_0 (V_0 = d_0^D)"},
    {"isph.skeleton_spacing", "number", "m", "auto", "porous-skeleton lattice spacing d_s (auto: d_0/2, so φ has no lattice ripple)"},
    {"isph.smoothing_ratio", "number", "-", "1.2", "h = ratio · (V_0 / min n_w)^(1/D) (formulation §7)"},
    {"isph.lattice_origin", "point", "m", "[0, 0]", "particles sit at origin + (k + ½) d"},
    {"isph.neighbour_skin", "number", "-", "0.1", "Verlet skin of the neighbour list, as a fraction of h"},
    {"isph.reorder_interval", "integer", "-", "20", "steps from one physical re-sort of the particles by cell key to the next (an open boundary's exchange also re-sorts)"},
    {"isph.divergence_check_interval", "integer", "-", "10", "steps between evaluations of the post-projection divergence error (summary.json max_divergence_error; 1: every step)"},
    {"isph.cfl", "number", "-", "0.2", "Courant number C_r in Δt = C_r d_0 / (largest particle speed)"},
    {"isph.dt_max", "number", "s", "2.0e-3", "largest time step Δt_max"},
    {"isph.end_time", "number", "s", "required", "simulated time to reach"},
    {"isph.output_interval", "number", "s", "auto", "time between particle snapshots (auto: end_time/100)"},
    {"isph.checkpoint_interval", "number", "s", "auto", "time between checkpoints (auto: 10 output intervals)"},
    {"isph.probe_interval", "number", "s", "auto", "time between probe records (auto: min(0.1 s, output interval))"},
    {"isph.volume_variation", "boolean", "-", "true", "variable particle volume V_0/φ with the (1/φ)Dφ/Dt source (false: constant volume V_0, no porosity source)"},
    {"isph.viscous_form", "choice", "-", "phi_weighted", "viscous term (ν/φ)∇·(φ∇u) (phi_weighted) or ν∇²u (plain) (formulation §2.4)"},
    {"isph.free_surface.dirichlet", "choice", "-", "offset", "surface pressure: offset (ρ (a − g − a_drag)·n d_i/2, the surface half a spacing out) or zero"},
    {"isph.free_surface.eigenvalue_threshold", "number", "-", "0.75", "surface candidate if λ_min(B_i) is below this (formulation §12.4)"},
    {"isph.free_surface.shepard_threshold", "number", "-", "0.98", "… and Γ_i/Γ_lat below this"},
    {"isph.free_surface.isolated_threshold", "number", "-", "0.2", "isolated (splash) particle if λ_min(B_i) is at most this"},
    {"isph.free_surface.band_eigenvalue", "number", "-", "0.8", "interior particles next to the surface with λ_min(B_i) below this take the extrapolated surface pressure (0: no band)"},
    {"isph.skeleton_sums", "choice", "-", "table", "how fluid particles get the skeleton sums behind φ, Dφ/Dt and the closure blend: table (tabulated once on a background grid of spacing h/16, bicubic Hermite, checked at set-up to |Δφ| ≤ 1e-5 against direct sums; docs/performance.md) or direct (summed over each particle's skeleton points every step)"},
    {"isph.initial_state", "choice", "-", "regions", "water at t = 0: regions (the fluid regions; a dam with an inflow starts from an empty reservoir) or seepage (the FE steady state of `isph seepage`: reservoir to the FE upstream level, the dam below the phreatic line, at rest, FE pressure head; docs/open-boundaries.md)"},
    {"isph.steady_state.window", "number", "s", "50", "cases with an inflow: running means of every probe over this window (formulation §14.3)"},
    {"isph.steady_state.tolerance", "number", "m", "1.0e-3", "steady when every probe's running mean changes less than this from one window to the next ..."},
    {"isph.steady_state.discharge_tolerance", "number", "-", "0.01", "... and the mean outflow discharge over the last window is within this fraction of q"},
    {"isph.steady_state.stop", "boolean", "-", "true", "end the run when steady (false: report the steady window and run to end_time)"},
    {"isph.ppe.solver", "choice", "-", "gmres", "Krylov solver of the pressure Poisson equation: gmres (restarted every 30) or bicgstab (docs/performance.md compares them: GMRES reaches the tolerance in fewer V-cycles; cg is refused: the wall extrapolation and the pinned pressure levels make the matrix non-symmetric)"},
    {"isph.ppe.preconditioner", "choice", "-", "amg", "preconditioner: amg (hypre BoomerAMG) or jacobi"},
    {"isph.ppe.tolerance", "number", "-", "1.0e-8", "relative residual tolerance"},
    {"isph.ppe.max_iterations", "integer", "-", "1000", "iteration limit (not converging is an error; GMRES counts V-cycles, BiCGSTAB iterations of two)"},
    {"isph.ppe.consistency_correction", "boolean", "-", "true", "first-moment correction of the PPE Laplacian with the steady gradient ∇p = ρ (g + a_drag), exact for hydrostatic pressure and uniform seepage under one-sided stencils"},
    {"isph.ppe.amg_rebuild_factor", "number", "-", "1.5", "rebuild the AMG hierarchy when iterations exceed this times the count after the last rebuild"},

    {"reference.degree", "integer", "-", "2", "polynomial degree of the FE_Q head"},
    {"reference.mesh_size", "number", "m", "auto", "target cell size of the zone mesh (auto: porous extent/40)"},
    {"reference.global_refinements", "integer", "-", "0", "uniform refinements of the zone mesh"},
    {"reference.adaptive_cycles", "integer", "-", "2", "adaptive refinement cycles"},
    {"reference.tolerance", "number", "-", "1.0e-10", "relative residual tolerance of the nonlinear solve"},
    {"reference.max_iterations", "integer", "-", "100", "nonlinear iteration limit"},
    {"reference.epsilon_start", "number", "-", "1.0e-3", "residual conductivity ε of the dry zone, first continuation stage (seepage-reference §4.1)"},
    {"reference.epsilon_end", "number", "-", "1.0e-4", "residual conductivity ε, last stage and refined cycles"},
    {"reference.delta_start", "number", "m", "auto", "width δ of the k_r ramp, first continuation stage (auto: 4 cells of the initial mesh, 4 · mesh_size / 2^global_refinements)"},
    {"reference.delta_end", "number", "m", "auto", "ramp width δ at the last adaptive cycle (auto: one cell at the phreatic line then, mesh_size / 2^(global_refinements + adaptive_cycles)); earlier cycles use max(delta_end, their cell size)"},
    {"reference.ramp", "choice", "-", "centred", "k_r ramp: centred (log k_r smoothstep, centred on ψ = 0), linear_centred, or linear_below (seepage-reference §4.1 as written)"},
    {"reference.continuation_steps", "integer", "-", "4", "Forchheimer stages from the start to the end values of ε, δ, after a Darcy start (§3.4)"},
    {"reference.active_set_c0", "number", "-", "10", "seepage-face active set: c = c0 · A_ii in Λ + c (h − z) > 0 (§5.2)"},
    {"reference.max_active_set_iterations", "integer", "-", "50", "active-set iteration limit per solve"},
    {"reference.refine_fraction", "number", "-", "0.3", "fraction of cells refined by the Kelly indicator per adaptive cycle (phreatic line and exit point always)"},
    {"reference.porosity", "choice", "-", "sharp", "porosity behind the head-loss coefficients: sharp (each zone's n_w up to its faces) or particle_kernel (the kernel-smoothed φ(x) and grain-size blend the particle solver sees at isph.particle_spacing; seepage-reference §12.7)"},
    {"reference.discharge_tolerance", "number", "-", "1.0e-4", "upstream-level search (no reservoir_level): stop when Q_in is within tolerance · q of q (§7.2)"},
  });
  // clang-format on
  return schema;
}

std::string Range::interval() const {
  std::ostringstream s;
  s << (min_open ? "(" : "[") << min << ", " << max << (max_open ? ")" : "]");
  return s.str();
}

CaseSchema::CaseSchema(std::vector<KeySpec> keys) : keys_(std::move(keys)) {
  for (const KeySpec &k : keys_) {
    const std::string path(k.path);
    for (std::size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', dot + 1))
      prefixes_.insert(path.substr(0, dot));
    prefixes_.insert(path);
  }
}

CaseSchema CaseSchema::extended(const std::vector<KeySpec> &contributed) const {
  std::vector<KeySpec> all = keys_;
  for (const KeySpec &k : contributed) {
    if (find(k.path) || has_prefix(k.path)) throw std::logic_error("case key declared twice: " + std::string(k.path));
    all.push_back(k);
  }
  CaseSchema s(std::move(all));
  s.contributed_ = contributed_;
  s.contributed_.insert(s.contributed_.end(), contributed.begin(), contributed.end());
  return s;
}

const KeySpec *CaseSchema::find(std::string_view pattern) const {
  for (const KeySpec &k : keys_)
    if (k.path == pattern) return &k;
  return nullptr;
}

namespace {
std::string join(std::string_view parent, std::string_view key) {
  return parent.empty() ? std::string(key) : std::string(parent) + "." + std::string(key);
}
}  // namespace

std::string CaseSchema::child_pattern(std::string_view parent_pattern, std::string_view key) const {
  const std::string literal = join(parent_pattern, key);
  if (key != "<name>" && has_prefix(literal)) return literal;
  const std::string named = join(parent_pattern, "<name>");
  if (has_prefix(named)) return named;
  return {};
}

std::vector<std::string> CaseSchema::children(std::string_view parent_pattern) const {
  std::vector<std::string> children;
  const std::string head = parent_pattern.empty() ? "" : std::string(parent_pattern) + ".";
  for (const std::string &p : prefixes_) {
    if (p.size() <= head.size() || p.compare(0, head.size(), head) != 0) continue;
    const std::string rest = p.substr(head.size());
    if (rest.find('.') == std::string::npos && rest != "<name>") children.push_back(rest);
  }
  return children;
}

}  // namespace isph
