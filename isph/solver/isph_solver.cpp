#include "isph/solver/isph_solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Dense>

#include "isph/schemes/error_compensating_source.hpp"
#include "isph/schemes/higher_order_source.hpp"
#include "isph/schemes/laplacian.hpp"
#include "isph/schemes/pair_loop.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace isph {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <int dim>
Box<dim> domain_of(const Case &c) {
  Box<dim> b;
  for (int d = 0; d < dim; ++d) {
    b.min[d] = d < 2 ? c.domain.min[d] : 0.0;
    b.max[d] = d < 2 ? c.domain.max[d] : 1.0;
  }
  return b;
}

template <int dim>
std::array<bool, dim> periodicity(const Case &c) {
  std::array<bool, dim> p{};
  p[0] = c.periodic_x;
  p[1] = c.periodic_y;
  return p;
}

template <int dim>
Vec<dim> gravity_of(const Case &c) {
  Vec<dim> g = Vec<dim>::Zero();
  for (int d = 0; d < std::min(dim, 2); ++d) g[d] = c.gravity[d];
  return g;
}

double hl_factor_of(const Case &c, const LatticeSums &clear_water) {
  switch (c.isph.hl_normalisation) {
    case HlNormalisation::continuum: return 0.5;
    case HlNormalisation::lattice: return clear_water.hl_calibration();
    case HlNormalisation::mps: return 1.0;
  }
  return 0.5;
}

}  // namespace

StepFailure::StepFailure(long s, double t, std::uint64_t p, const std::string &what)
    : std::runtime_error(what), step(s), time(t), particle(p) {}

template <int dim>
IsphSolver<dim>::IsphSolver(const Case &c, ParticleSet<dim> particles)
    : case_(c),
      kernel_(c.smoothing_length()),
      grid_(domain_of<dim>(c), kernel_.support() * (1.0 + 0.5 * c.isph.neighbour_skin), periodicity<dim>(c)),
      lattice_(lattice_sums(kernel_, c.isph.particle_spacing)),
      rho0_(c.fluid.density),
      nu_(c.fluid.kinematic_viscosity),
      d0_(c.isph.particle_spacing),
      hl_factor_(hl_factor_of(c, lattice_)),
      viscous_factor_(2.0 / lattice_.morris_x2),
      gravity_(gravity_of<dim>(c)),
      particles_(std::move(particles)),
      search_radius_(kernel_.support() + c.isph.neighbour_skin * kernel_.h()) {
  LinearSolverSettings s;
  s.method = c.isph.ppe.solver;
  s.preconditioner = c.isph.ppe.preconditioner;
  s.tolerance = c.isph.ppe.tolerance;
  s.max_iterations = c.isph.ppe.max_iterations;
  s.amg_rebuild_factor = c.isph.ppe.amg_rebuild_factor;
  linear_solver_ = make_linear_solver(s);
  acceleration_.assign(particles_.size(), Vec<dim>::Zero());
  // Identity rows (Dirichlet particles) get a diagonal like an interior row's: V_0² Σ_lattice c_ij/V_j.
  const LaplacianCoefficient<dim> lap(kernel_, c.isph.schemes.HL, hl_factor_);
  const double V0 = c.reference_volume();
  const long reach = static_cast<long>(std::ceil(kernel_.support() / d0_));
  double sum = 0.0;
  for (long a = -reach; a <= reach; ++a)
    for (long b = -reach; b <= reach; ++b) {
      const double r = d0_ * std::sqrt(double(a * a + b * b));
      if (r > 0.0 && r < kernel_.support()) sum += lap(r);  // 2-D lattice: the scale only needs the order
    }
  identity_scale_ = V0 * V0 * sum;

  // Porous medium: material data, the skeleton lattice sum and the φ-dependent lattice references.
  for (const Material &m : c.materials) materials_.push_back({1.0 - m.porosity, m.d50, m.closure, m.parameters});
  skeleton_shepard_ = lattice_sums(kernel_, c.isph.skeleton_spacing).shepard;
  const double min_porosity = c.min_porosity();
  phi_floor_ = 0.5 * min_porosity;
  std::vector<double> nodes;
  for (int k = 0; k <= 64; ++k) nodes.push_back(phi_floor_ + (1.0 - phi_floor_) * k / 64.0);
  for (const Material &m : c.materials) nodes.push_back(m.porosity);  // exact at every material's n_w
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  for (double phi : nodes) {
    // With variable volume a particle at fraction φ sits at spacing d_0 φ^(−1/D); without it at d_0.
    const double spacing = c.isph.volume_variation ? d0_ * std::pow(phi, -1.0 / dim) : d0_;
    const LatticeSums local = lattice_sums(kernel_, spacing);
    table_phi_.push_back(phi);
    table_shepard_.push_back(local.shepard);
    table_neighbours_.push_back(local.neighbours);
  }
}

template <int dim>
double IsphSolver<dim>::table_lookup(const std::vector<double> &values, double phi) const {
  if (phi <= table_phi_.front()) return values.front();
  if (phi >= table_phi_.back()) return values.back();
  const std::size_t k = std::upper_bound(table_phi_.begin(), table_phi_.end(), phi) - table_phi_.begin();
  const double t = (phi - table_phi_[k - 1]) / (table_phi_[k] - table_phi_[k - 1]);
  return (1.0 - t) * values[k - 1] + t * values[k];
}

template <int dim>
double IsphSolver<dim>::lattice_shepard(double phi) const {
  return table_lookup(table_shepard_, phi);
}

template <int dim>
double IsphSolver<dim>::lattice_neighbours(double phi) const {
  return table_lookup(table_neighbours_, phi);
}

// ---------------------------------------------------------------------------------------------
// Porous state at the current positions (formulation §4, §5, §3.2, §3.6, §10.1). For each fluid
// particle, by summation over the fixed skeleton points j (solid fraction φ_p,j, volume V_s,j):
//   φ_i     = 1 − (1/Γ_s) Σ_j φ_p,j V_s,j W_ij                     (Eq. 7, lattice-normalised)
//   Dφ/Dt_i = (1/Γ_s) Σ_j φ_p,j V_s,j W'(r_ij) (r_ij·u_i)/r_ij      (Eq. 17; the skeleton is at rest)
//   V_i = V_0/φ_i,  m_i = ρ_0 V_i = m_0/φ_i                        (Eq. 8; V_0 without volume variation)
// and the drag coefficients c1, c2 of formulation §3.2 at the local φ_i, with the grain size and the
// closure of each material weighted by its skeleton share in the kernel (formulation §3.6).
// ---------------------------------------------------------------------------------------------
template <int dim>
void IsphSolver<dim>::porous_state(const std::vector<Vec<dim>> &u) {
  const std::size_t n = particles_.size();
  phi_rate_.assign(n, 0.0);
  drag_c1_.assign(n, 0.0);
  drag_c2_.assign(n, 0.0);
  if (materials_.empty()) return;  // clear water: φ = 1, V = V_0 as laid out
  const double V0 = case_.reference_volume(), g = gravity_.norm();
  const bool variable = case_.isph.volume_variation;
  const auto &x = particles_.position;
  auto &p = particles_;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(i)) continue;
    double solid = 0.0, rate = 0.0, weight = 0.0, grain = 0.0;
    std::array<double, 8> share{};  // per material, for the closure blend (up to 8 materials here)
    for_each_pair(i, skeleton_neighbours_, grid_, x, kernel_.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
      const MaterialData &m = materials_[p.material[j]];
      const double w = m.solid_fraction * p.volume[j] * kernel_.W(d);
      solid += w;
      rate -= m.solid_fraction * p.volume[j] * kernel_.F_over_r(d) * r.dot(u[i]);
      weight += w;
      grain += w * m.d50;
      if (p.material[j] < 8) share[p.material[j]] += w;
    });
    const double phi = std::clamp(1.0 - solid / skeleton_shepard_, phi_floor_, 1.0);
    p.volume_fraction[i] = phi;
    p.volume[i] = variable ? V0 / phi : V0;
    p.mass[i] = rho0_ * p.volume[i];
    phi_rate_[i] = rate / skeleton_shepard_;
    if (weight > 0.0 && phi < 1.0) {
      const double d_c = grain / weight;
      for (std::size_t m = 0; m < materials_.size() && m < 8; ++m) {
        if (share[m] <= 0.0) continue;
        const Resistance r = evaluate_resistance(*materials_[m].closure, materials_[m].parameters, phi, d_c, nu_, g);
        drag_c1_[i] += share[m] / weight * r.c1;
        drag_c2_[i] += share[m] / weight * r.c2;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Neighbours. The Verlet list (radius 2h + skin) is rebuilt when some particle has moved more than
// half the skin, or when forced (start, restart). Every `reorder_interval` steps the particles are
// physically re-sorted by cell key, which keeps pair loops streaming through memory; tying the
// re-sort to the step count (not to the list history) keeps restarts bit-identical.
// ---------------------------------------------------------------------------------------------
template <int dim>
void IsphSolver<dim>::update_neighbours(bool at_step_start, StepReport &report) {
  const auto t0 = Clock::now();
  const double skin = search_radius_ - kernel_.support();
  const bool reorder = at_step_start && step_ % case_.isph.reorder_interval == 0;
  if (!reorder && !force_rebuild_ && neighbours_.max_displacement(grid_, particles_.position) < 0.5 * skin) {
    report.t_neighbours += seconds_since(t0);
    return;
  }
  const std::size_t n = particles_.size();
  std::vector<std::uint8_t> wanted(n), fluid(n), skeleton(n);
  auto build = [&] {
    for (std::size_t i = 0; i < n; ++i) {
      wanted[i] = is_fluid(i) || is_boundary(i);
      fluid[i] = is_fluid(i);
      skeleton[i] = particles_.kind[i] == ParticleKind::skeleton;
    }
    neighbours_.build(grid_, particles_.position, wanted, search_radius_, &wanted);
    if (!materials_.empty()) skeleton_neighbours_.build(grid_, particles_.position, fluid, search_radius_, &skeleton);
  };
  build();
  if (reorder) {
    reorder_particles();
    build();
    linear_solver_->invalidate();  // the row order changed
  }
  force_rebuild_ = false;
  report.neighbours_rebuilt = true;
  report.t_neighbours += seconds_since(t0);
}

template <int dim>
void IsphSolver<dim>::reorder_particles() {
  const std::vector<std::uint32_t> &order = neighbours_.cell_order();
  ParticleSet<dim> &p = particles_;
  permute(p.id, order);
  permute(p.kind, order);
  permute(p.position, order);
  permute(p.velocity, order);
  permute(p.pressure, order);
  permute(p.volume, order);
  permute(p.mass, order);
  permute(p.volume_fraction, order);
  permute(p.material, order);
  permute(p.free_surface, order);
  permute(p.wall_normal, order);
  permute(p.free_slip, order);
  permute(p.resistance, order);
  permute(acceleration_, order);
}

// ---------------------------------------------------------------------------------------------
// Boundary state (formulation §13, option B). For each wall, dummy or buffer particle b with fluid
// neighbours f: Shepard weights ω_bf = W_bf V_f / Σ W V, the hydrostatic offset of its
// extrapolated pressure p_b = Σ ω_bf p_f + β_b, β_b = ρ_0 (g − a_b)·Σ ω_bf (x_b − x_f), and the
// velocities it shows the fluid: in the HS source the extrapolated velocity with the normal part of
// the extrapolated *velocity* (not acceleration) replaced by the wall's; in the viscous term the
// no-slip ghost 2 u_b − ũ (free-slip: the mirrored normal part only; formulation §13.4).
// ---------------------------------------------------------------------------------------------
template <int dim>
void IsphSolver<dim>::boundary_state(const std::vector<Vec<dim>> &u_source, const std::vector<Vec<dim>> &u_kinematic,
                                     bool with_ghosts) {
  const std::size_t n = particles_.size();
  const auto &x = particles_.position;
  ex_offsets_.assign(n + 1, 0);
  for (std::size_t b = 0; b < n; ++b)
    if (is_boundary(b))
      for (const std::uint32_t *q = neighbours_.begin(b); q != neighbours_.end(b); ++q) ex_offsets_[b + 1] += is_fluid(*q);
  for (std::size_t b = 0; b < n; ++b) ex_offsets_[b + 1] += ex_offsets_[b];
  ex_fluid_.assign(ex_offsets_[n], 0);
  ex_weight_.assign(ex_offsets_[n], 0.0);
  ex_hydrostatic_.assign(n, 0.0);
  u_boundary_source_.assign(n, Vec<dim>::Zero());
  if (with_ghosts) u_boundary_ghost_.assign(n, Vec<dim>::Zero());
  const double support = kernel_.support();

#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t b = 0; b < n; ++b) {
    if (!is_boundary(b)) continue;
    std::uint64_t k = ex_offsets_[b];
    double total = 0.0;
    Vec<dim> offset = Vec<dim>::Zero(), u_extrapolated = Vec<dim>::Zero(), u_kin = Vec<dim>::Zero();
    for (const std::uint32_t *q = neighbours_.begin(b); q != neighbours_.end(b); ++q) {
      const std::uint32_t f = *q;
      if (!is_fluid(f)) continue;
      const Vec<dim> r = grid_.displacement(x[b], x[f]);
      const double d = r.norm();
      const double w = d < support ? kernel_.W(d) * particles_.volume[f] : 0.0;
      ex_fluid_[k] = f;
      ex_weight_[k] = w;
      ++k;
      total += w;
      offset -= w * r;  // Σ w (x_b − x_f)
      u_extrapolated += w * u_source[f];
      u_kin += w * u_kinematic[f];
    }
    const Vec<dim> u_wall = particles_.kind[b] == ParticleKind::buffer ? particles_.velocity[b] : Vec<dim>::Zero();
    if (total <= 0.0) {
      u_boundary_source_[b] = u_wall;
      if (with_ghosts) u_boundary_ghost_[b] = u_wall;
      continue;
    }
    for (std::uint64_t m = ex_offsets_[b]; m < ex_offsets_[b + 1]; ++m) ex_weight_[m] /= total;
    offset /= total;
    u_extrapolated /= total;
    u_kin /= total;
    // Static walls (a_b = 0): ρ_0 g, also next to porous fluid — the drag-consistent projection
    // (predict/correct) makes ρ_0 g the discrete pressure gradient of a porous medium at rest. Not
    // the steady seepage gradient ρ_0 (g − c u): it assumes the drag is balanced by pressure, which
    // is false in a transient (water falling onto the floor of a dry layer got a wall suction and
    // blew up at t = 0.15 s).
    ex_hydrostatic_[b] = rho0_ * gravity_.dot(offset);
    const Vec<dim> &n_b = particles_.wall_normal[b];
    u_boundary_source_[b] = u_extrapolated - (u_kin - u_wall).dot(n_b) * n_b;
    if (with_ghosts) {
      if (particles_.free_slip[b])
        u_boundary_ghost_[b] = u_kin - 2.0 * (u_kin - u_wall).dot(n_b) * n_b;
      else
        u_boundary_ghost_[b] = 2.0 * u_wall - u_kin;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Shepard sum Γ_i = Σ_j V_j W_ij (self included, skeleton excluded) and the GC matrix B_i with its
// smallest eigenvalue, its inverse L_i and the outward normal −Σ V F e/|·| (formulation §9.4, §12).
// ---------------------------------------------------------------------------------------------
template <int dim>
void IsphSolver<dim>::shepard_and_gc() {
  const std::size_t n = particles_.size();
  const auto &x = particles_.position;
  const auto &V = particles_.volume;
  shepard_.assign(n, 0.0);
  correction_.assign(n, Tensor<dim>::Identity());
  lambda_min_.assign(n, 1.0);
  normal_.assign(n, Vec<dim>::Zero());
  neighbour_count_.assign(n, 0);
  const bool gc = case_.isph.schemes.GC;
  const double threshold = case_.isph.gc_min_eigenvalue;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(i)) continue;
    double gamma = V[i] * kernel_.W(0.0);
    Tensor<dim> B = Tensor<dim>::Zero();
    Vec<dim> inward = Vec<dim>::Zero();
    int count = 0;
    double nearest_wall = std::numeric_limits<double>::infinity();
    std::uint32_t wall = 0;
    for_each_pair(i, neighbours_, grid_, x, kernel_.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
      if (particles_.kind[j] == ParticleKind::skeleton) return;
      ++count;
      gamma += V[j] * kernel_.W(d);
      B += gc_term<dim>(V[j], kernel_.F_over_r(d), r);
      if (is_fluid(j))
        inward += V[j] * kernel_.F_over_r(d) * r;
      else if (is_boundary(j) && d < nearest_wall && particles_.wall_normal[j].squaredNorm() > 0.0)
        nearest_wall = d, wall = j;
    });
    // The wall acts on the surface normal as a mirror [derived]: the fluid's pull plus that of its
    // mirror image across the nearest wall surface (x_s = x_b + ½ V_b^(1/D) n_b). Wall particles
    // themselves do not pull: above a contact line they are dry, and counting them (even along the
    // wall normal only) tilted the normal of the corner particle by 25° away from the wall, lowered
    // its offset Dirichlet pressure by 10 % and lifted it along the wall, launching the standing
    // waves that made max |u| ≈ 4e-3 m/s in still water at h/d_0 = 1.874.
    if (std::isfinite(nearest_wall)) {
      const Vec<dim> &n_w = particles_.wall_normal[wall];
      const double half = 0.5 * (dim == 2 ? std::sqrt(V[wall]) : std::cbrt(V[wall]));
      const Vec<dim> surface = x[wall] + half * n_w;
      auto add_image = [&](std::uint32_t j) {
        const Vec<dim> xj = x[i] + grid_.displacement(x[i], x[j]);  // j's minimum image next to i
        const Vec<dim> r = xj + 2.0 * (surface - xj).dot(n_w) * n_w - x[i];  // to j's mirror image
        const double d = r.norm();
        if (d < kernel_.support()) inward += V[j] * kernel_.F_over_r(d) * r;
      };
      add_image(static_cast<std::uint32_t>(i));
      for (const std::uint32_t *q = neighbours_.begin(i); q != neighbours_.end(i); ++q)
        if (is_fluid(*q)) add_image(*q);
    }
    shepard_[i] = gamma;
    neighbour_count_[i] = count;
    lambda_min_[i] = smallest_eigenvalue<dim>(B);
    correction_[i] = correction_matrix<dim>(B, lambda_min_[i], gc, threshold);
    const double norm = inward.norm();
    normal_[i] = norm > 0.0 ? Vec<dim>(-inward / norm) : Vec<dim>::Zero();
  }
}

// HS divergence Σ_j V_j F_ij e_ij·(u_j − u_i) at fluid particles; boundary particles contribute
// with their source velocity (formulation §9.1).
template <int dim>
void IsphSolver<dim>::velocity_divergence(const std::vector<Vec<dim>> &u, std::vector<double> &divergence) const {
  const std::size_t n = particles_.size();
  const auto &x = particles_.position;
  const auto &V = particles_.volume;
  divergence.assign(n, 0.0);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(i)) continue;
    double div = 0.0;
    for_each_pair(i, neighbours_, grid_, x, kernel_.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
      if (is_fluid(j))
        div += divergence_term<dim>(V[j], kernel_.F(d), r, d, u[j] - u[i]);
      else if (is_boundary(j))
        div += divergence_term<dim>(V[j], kernel_.F(d), r, d, u_boundary_source_[j] - u[i]);
    });
    divergence[i] = div;
  }
}

// Δt = min(C_r d_0 / max|u|, Δt_max, 0.125 h²/ν, 0.25 √(h/|g|)) (formulation §15).
template <int dim>
double IsphSolver<dim>::choose_time_step() const {
  double umax = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (is_fluid(i)) umax = std::max(umax, particles_.velocity[i].norm());
  const double h = kernel_.h();
  double dt = case_.isph.dt_max;
  if (umax > 0.0) dt = std::min(dt, case_.isph.cfl * d0_ / umax);
  if (nu_ > 0.0) dt = std::min(dt, 0.125 * h * h / nu_);
  if (gravity_.norm() > 0.0) dt = std::min(dt, 0.25 * std::sqrt(h / gravity_.norm()));
  return dt;
}

// Predictor: u* = u^k + Δt (ν ∇²u + g), r* = r^k + Δt u* (formulation §11 step 4). The viscous
// term is Morris's (formulation §10.2 with uniform φ), calibrated on the clear-water lattice like
// C_HL: at h/d = 1.2 the raw form gives 1.928 for ∇²x² = 2 (formulation §6.4), a 3.6 % low
// viscosity that the Poiseuille start-up shows [derived]. Walls show their ghost velocity.
template <int dim>
void IsphSolver<dim>::predict(double dt) {
  const std::size_t n = particles_.size();
  auto &x = particles_.position;
  const auto &u = particles_.velocity;
  const auto &V = particles_.volume;
  const auto &phi = particles_.volume_fraction;
  const bool weighted = case_.isph.phi_weighted_viscosity;
  u_star_ = u;
  implicit_.assign(n, 1.0);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(i)) continue;
    // (ν/φ_i) Σ_j V_j (φ_i + φ_j)(F/r) u_ij (formulation §10.2), or the plain ν Σ_j V_j (2F/r) u_ij.
    Vec<dim> laplacian = Vec<dim>::Zero();
    for_each_pair(i, neighbours_, grid_, x, kernel_.support(), [&](std::uint32_t j, const Vec<dim> &, double d) {
      const bool fluid = is_fluid(j);
      if (!fluid && !is_boundary(j)) return;
      const double mean_phi = weighted && fluid ? 0.5 * (phi[i] + phi[j]) / phi[i] : 1.0;
      laplacian += (V[j] * 2.0 * mean_phi * kernel_.F_over_r(d)) * ((fluid ? u[j] : u_boundary_ghost_[j]) - u[i]);
    });
    const Vec<dim> other = viscous_factor_ * nu_ * laplacian + gravity_;
    // Point-implicit drag (formulation §3.5) in a drag-consistent projection [derived]: the step is
    // u^{k+1} = (u^k + Δt (a_other − ∇p/ρ_0)) / (1 + Δt c), c = c1 + c2 |u^k|, i.e. u* as below and
    // the corrector divides the pressure acceleration by the same 1 + Δt c (and the PPE source is
    // multiplied by it). Applying the factor to u* alone made the discrete gradient of a medium at
    // rest ρ_0 g/(1 + Δt c) — not what walls and surfaces impose — and a side-wall mode in a still
    // layer grew past 1e-3 √(gH) within 6 s; with it max |u| stays at 6e-6 m/s to 10 s.
    // `resistance` is the drag acceleration −c u^k: g + resistance is the steady pressure gradient.
    const double c = drag_c1_.empty() ? 0.0 : drag_c1_[i] + drag_c2_[i] * u[i].norm();
    u_star_[i] = (u[i] + dt * other) / (1.0 + dt * c);
    implicit_[i] = 1.0 + dt * c;
    particles_.resistance[i] = -c * u[i];
  }
  x_old_ = x;
  u_old_ = u;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i)
    if (is_fluid(i) || particles_.kind[i] == ParticleKind::buffer) x[i] = grid_.wrap(x_old_[i] + dt * u_star_[i]);
}

// ---------------------------------------------------------------------------------------------
// Free surface (formulation §12.4): a candidate if λ_min(B_i) < eigenvalue_threshold and
// Γ_i/Γ_lat(φ_i) < shepard_threshold, or if it has fewer than half the lattice neighbours, and a
// surface particle if the scan region above it is empty; isolated if λ_min ≤ isolated_threshold. Surface particles get a Dirichlet pressure: 0, or (default) the
// pressure half a spacing below the surface, p = ρ_0 (a_i − g)·n_i d_i/2 ≥ 0, which puts p = 0 on
// the surface itself rather than on the outermost particle centres [derived; verified by the
// hydrostatic test].
// ---------------------------------------------------------------------------------------------
// Marrone et al. (2010) scan region, for candidates: with τ the particle's own spacing and n its
// outward normal, the particle is on the surface only if no neighbour lies both within √2 τ of it
// and within τ of T = x_i + τ n. The kernel-sum criteria alone also flag the second and third rows
// when the support spans several spacings (h/d = 1.874 in clear water over a 0.41 medium).
template <int dim>
bool IsphSolver<dim>::scan_region_is_empty(std::size_t i) const {
  const double tau = dim == 2 ? std::sqrt(particles_.volume[i]) : std::cbrt(particles_.volume[i]);
  const Vec<dim> &x = particles_.position[i];
  const Vec<dim> target = x + tau * normal_[i];
  for (const std::uint32_t *q = neighbours_.begin(i); q != neighbours_.end(i); ++q) {
    const std::uint32_t j = *q;
    if (!is_fluid(j) && !is_boundary(j)) continue;
    const Vec<dim> r = grid_.displacement(x, particles_.position[j]);
    if (r.squaredNorm() < 2.0 * tau * tau && grid_.displacement(target, particles_.position[j]).squaredNorm() < tau * tau)
      return false;
  }
  return true;
}

template <int dim>
void IsphSolver<dim>::detect_free_surface() {
  const std::size_t n = particles_.size();
  const auto &fs = case_.isph.free_surface;
  surface_.assign(n, SurfaceState::interior);
  surface_pressure_.assign(n, 0.0);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(i)) continue;
    const int count = neighbour_count_[i];
    const double phi = particles_.volume_fraction[i];
    const double ratio = shepard_[i] / lattice_shepard(phi);
    if (lambda_min_[i] <= fs.isolated_threshold) {
      surface_[i] = SurfaceState::isolated;
    } else if (((lambda_min_[i] < fs.eigenvalue_threshold && ratio < fs.shepard_threshold) ||
                count < 0.5 * lattice_neighbours(phi)) &&
               scan_region_is_empty(i)) {
      surface_[i] = SurfaceState::surface;
      if (fs.offset_dirichlet) {
        const double half_spacing = 0.5 * (dim == 2 ? std::sqrt(particles_.volume[i]) : std::cbrt(particles_.volume[i]));
        const Vec<dim> pressure_gradient = rho0_ * (gravity_ + particles_.resistance[i] - acceleration_[i]);
        surface_pressure_[i] = std::max(0.0, -pressure_gradient.dot(normal_[i]) * half_spacing);
      }
    }
    particles_.free_surface[i] = static_cast<std::uint8_t>(surface_[i]);
  }
  // The surface band [derived]: interior particles whose stencil the surface still truncates
  // (λ_min(B) below band_eigenvalue) take the pressure extrapolated from the surface particles
  // next to them, p = Σ_s w_s [p_s + ∇p·(x_i − x_s)] / Σ w_s with ∇p = ρ_0 (g + a_drag − a_i), instead
  // of an equation: with a support of several spacings (h/d = 1.874) their one-sided PPE rows
  // admit a growing odd-even mode (measured in a still tank: 1e-14 → 1e-1 m/s within 3 s).
  const double band = fs.band_eigenvalue;
  if (band <= 0.0) return;
  std::vector<double> band_pressure(n, -1.0);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(i) || surface_[i] != SurfaceState::interior || lambda_min_[i] >= band) continue;
    const Vec<dim> gradient = rho0_ * (gravity_ + particles_.resistance[i] - acceleration_[i]);
    double weight = 0.0, sum = 0.0;
    for_each_pair(i, neighbours_, grid_, particles_.position, kernel_.support(), [&](std::uint32_t s, const Vec<dim> &r, double d) {
      if (!is_fluid(s) || surface_[s] != SurfaceState::surface) return;
      const double w = kernel_.W(d);
      weight += w;
      sum += w * (surface_pressure_[s] - gradient.dot(r));  // r = x_s − x_i
    });
    if (weight > 0.0) band_pressure[i] = std::max(0.0, sum / weight);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (band_pressure[i] >= 0.0) {
      surface_[i] = SurfaceState::band;
      surface_pressure_[i] = band_pressure[i];
      particles_.free_surface[i] = static_cast<std::uint8_t>(SurfaceState::band);
    }
}

// ---------------------------------------------------------------------------------------------
// The PPE (formulation §8.2, §8.5), one row per fluid particle, assembled row by row into CSR:
//
//     Σ_j c_ij (p_i − p_j) = −V_i (ρ_0/Δt) RHS_i ,   c_ij = V_i V_j C_HL f_ij   (HL; Morris: 2F/r),
//     RHS_i = ⟨∇·u*⟩_i + (1/φ_i)⟨Dφ/Dt⟩_i + S^ECS_i ,
//
// i.e. the Laplacian equation multiplied by −V_i (symmetric in the fluid–fluid part). Neighbours
// with known pressure move to the right-hand side: surface particles (p_s) and the hydrostatic
// offsets β_b of boundary particles, whose unknown part Σ ω_bf p_f is substituted into the row
// (so rows near walls reach one support further and the matrix is not symmetric). Surface and
// isolated particles keep identity rows, so the dimension does not change with the surface.
// ---------------------------------------------------------------------------------------------
template <int dim>
void IsphSolver<dim>::assemble_pressure_equation(double dt) {
  const std::size_t n = particles_.size();
  const auto &x = particles_.position;
  const auto &V = particles_.volume;
  row_of_.assign(n, -1);
  particle_of_row_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (is_fluid(i)) {
      row_of_[i] = static_cast<int>(particle_of_row_.size());
      particle_of_row_.push_back(static_cast<std::uint32_t>(i));
    }
  const int rows = static_cast<int>(particle_of_row_.size());

  const LaplacianCoefficient<dim> lap(kernel_, case_.isph.schemes.HL, hl_factor_);
  ppe_rhs_.assign(rows, 0.0);
  ppe_solution_.assign(rows, 0.0);
  std::vector<std::uint8_t> anchored(rows, 0);  // the row sees a known pressure (directly or via a wall)

  // Each thread assembles a contiguous block of rows into its own buffer; the blocks are then
  // copied in order into the CSR arrays, so the matrix does not depend on the thread count.
  std::vector<int> block_first;
  matrix_.rows = rows;
  matrix_.row_offsets.assign(rows + 1, 0);
#pragma omp parallel if (rows >= static_cast<int>(parallel_threshold))
  {
#pragma omp single
    {
      int threads = 1;
#ifdef _OPENMP
      threads = omp_get_num_threads();
#endif
      if (assembly_buffers_.size() < static_cast<std::size_t>(threads)) assembly_buffers_.resize(threads);
      block_first.resize(threads + 1);
      for (int t = 0; t <= threads; ++t) block_first[t] = static_cast<int>(static_cast<long>(rows) * t / threads);
    }
    int thread = 0;
#ifdef _OPENMP
    thread = omp_get_thread_num();
#endif
    AssemblyBuffer &buffer = assembly_buffers_[thread];
    std::vector<int> &slot = buffer.slot, &touched = buffer.touched;
    std::vector<double> &value = buffer.value;
    std::vector<std::pair<int, double>> &entries = buffer.entries;
    if (slot.size() < static_cast<std::size_t>(rows)) slot.resize(rows, -1);  // entries are reset to −1 after each row
    auto &columns_out = buffer.columns;
    auto &values_out = buffer.values;
    auto &lengths_out = buffer.lengths;
    columns_out.clear();
    values_out.clear();
    lengths_out.clear();
    for (int row = block_first[thread]; row < block_first[thread + 1]; ++row) {
      const std::uint32_t i = particle_of_row_[row];
      touched.clear();
      value.clear();
      auto add = [&](int column, double v) {
        if (slot[column] < 0) {
          slot[column] = static_cast<int>(touched.size());
          touched.push_back(column);
          value.push_back(0.0);
        }
        value[slot[column]] += v;
      };
      if (surface_[i] != SurfaceState::interior) {
        add(row, identity_scale_);
        ppe_rhs_[row] = identity_scale_ * surface_pressure_[i];
        ppe_solution_[row] = surface_pressure_[i];
        anchored[row] = 1;
      } else {
        // ∇·((1/(1 + Δt c)) ∇p) ≈ ∇²p/(1 + Δt c_i) with c locally uniform: the source carries the
        // drag factor of the drag-consistent projection (predict).
        double b = -V[i] * (rho0_ / dt) * rhs_[i] * implicit_[i];
        double diagonal = 0.0;
        Vec<dim> moment = Vec<dim>::Zero();  // m_i = Σ_j V_j c_ij r_ij
        for_each_pair(i, neighbours_, grid_, x, kernel_.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
          if (!is_fluid(j) && !is_boundary(j)) return;
          const double c = V[i] * V[j] * lap(d);
          diagonal += c;
          moment += (V[j] * lap(d)) * r;
          if (is_fluid(j)) {
            if (surface_[j] != SurfaceState::interior) {
              b += c * surface_pressure_[j];
              anchored[row] = 1;
            } else {
              add(row_of_[j], -c);
            }
          } else {
            b += c * ex_hydrostatic_[j];
            for (std::uint64_t m = ex_offsets_[j]; m < ex_offsets_[j + 1]; ++m) {
              const std::uint32_t f = ex_fluid_[m];
              if (surface_[f] != SurfaceState::interior) {
                b += c * ex_weight_[m] * surface_pressure_[f];
                anchored[row] = 1;
              } else {
                add(row_of_[f], -c * ex_weight_[m]);
              }
            }
          }
        });
        // First-moment consistency [derived]: where the stencil is one-sided (under the free
        // surface, at irregular particles and interfaces) Σ_j c_ij (p_j − p_i) of a linear field is
        // m_i·∇p, not 0. Subtracting m_i·∇p with the steady-state gradient of the momentum
        // equation, ρ_0 (g + a_drag), makes hydrostatic pressure (and the pressure of uniform
        // seepage) an exact discrete solution. The particle's own acceleration is not used: fed
        // back through this term, a spurious acceleration at an interface amplifies itself.
        if (case_.isph.ppe.consistency_correction)
          b -= V[i] * moment.dot(rho0_ * (gravity_ + particles_.resistance[i]));
        add(row, diagonal);
        ppe_rhs_[row] = b;
        ppe_solution_[row] = particles_.pressure[i];  // warm start from p^k
        // A particle whose only pressure neighbours are walls extrapolating from itself (one that
        // slipped into a wall, or a lone particle on it) has no equation: p = 0, like a splash.
        const double net = value[slot[row]];
        if (!(net > 1e-12 * diagonal)) {
          for (double &v : value) v = 0.0;
          value[slot[row]] = identity_scale_;
          ppe_rhs_[row] = 0.0;
          ppe_solution_[row] = 0.0;
          anchored[row] = 1;
        }
      }
      // Sorted columns: a canonical row, as Eigen and hypre prefer.
      entries.resize(touched.size());
      for (std::size_t k = 0; k < touched.size(); ++k) entries[k] = {touched[k], value[k]};
      std::sort(entries.begin(), entries.end());
      for (const auto &[column, v] : entries) {
        columns_out.push_back(column);
        values_out.push_back(v);
        slot[column] = -1;
      }
      lengths_out.push_back(static_cast<int>(entries.size()));
    }
    // Row offsets of this block, then (once every block knows where it starts) its entries.
    for (int r = block_first[thread]; r < block_first[thread + 1]; ++r)
      matrix_.row_offsets[r + 1] = lengths_out[r - block_first[thread]];
#pragma omp barrier
#pragma omp single
    {
      for (int r = 0; r < rows; ++r) matrix_.row_offsets[r + 1] += matrix_.row_offsets[r];
      matrix_.columns.resize(matrix_.row_offsets[rows]);
      matrix_.values.resize(matrix_.row_offsets[rows]);
    }
    const int start = matrix_.row_offsets[block_first[thread]];
    std::copy(columns_out.begin(), columns_out.end(), matrix_.columns.begin() + start);
    std::copy(values_out.begin(), values_out.end(), matrix_.values.begin() + start);
  }
  pin_floating_components(anchored, dt);
}

// A group of interior particles that never sees a known pressure — the whole fluid of a closed or
// periodic box, or a pocket the surface detection missed — has a pure-Neumann block: singular.
// Each such group gets its pressure level fixed at its first particle (p = 0 there, identity row).
template <int dim>
void IsphSolver<dim>::pin_floating_components(const std::vector<std::uint8_t> &anchored, double dt) {
  const int rows = matrix_.rows;
  std::vector<std::uint8_t> reached(anchored);
  std::vector<int> queue;
  for (int r = 0; r < rows; ++r)
    if (reached[r]) queue.push_back(r);
  // The pattern is structurally symmetric (a wall links i to f and f back to i), so following
  // columns from the anchored rows finds everything they determine.
  auto flood = [&] {
    while (!queue.empty()) {
      const int r = queue.back();
      queue.pop_back();
      for (int k = matrix_.row_offsets[r]; k < matrix_.row_offsets[r + 1]; ++k) {
        const int c = matrix_.columns[k];
        if (!reached[c]) {
          reached[c] = 1;
          queue.push_back(c);
        }
      }
    }
  };
  flood();
  // Rows no known pressure reaches form closed bodies of water: no density relaxation there.
  for (int r = 0; r < rows; ++r)
    if (!reached[r]) {
      const std::uint32_t i = particle_of_row_[r];
      if (i < relaxation_.size()) ppe_rhs_[r] += particles_.volume[i] * (rho0_ / dt) * relaxation_[i];
    }
  for (int r = 0; r < rows; ++r) {
    if (reached[r]) continue;
    for (int k = matrix_.row_offsets[r]; k < matrix_.row_offsets[r + 1]; ++k)
      matrix_.values[k] = matrix_.columns[k] == r ? identity_scale_ : 0.0;
    ppe_rhs_[r] = 0.0;
    ppe_solution_[r] = 0.0;
    reached[r] = 1;
    queue.push_back(r);
    flood();
  }
}

template <int dim>
void IsphSolver<dim>::solve_pressure(double dt, StepReport &report) {
  const auto t0 = Clock::now();
  assemble_pressure_equation(dt);
  report.t_assembly = seconds_since(t0);
  report.ppe = linear_solver_->solve(matrix_, ppe_rhs_, ppe_solution_);
  report.t_ppe_transfer = report.ppe.transfer_seconds;
  report.t_ppe_setup = report.ppe.setup_seconds;
  report.t_ppe_solve = report.ppe.solve_seconds;
  if (!report.ppe.converged) {
    std::ostringstream s;
    s << "the pressure Poisson equation did not converge: relative residual " << report.ppe.relative_residual
      << " after " << report.ppe.iterations << " iterations (tolerance " << case_.isph.ppe.tolerance << ")";
    throw StepFailure(step_ + 1, time_ + dt, std::numeric_limits<std::uint64_t>::max(), s.str());
  }
  auto &p = particles_.pressure;
  for (std::size_t r = 0; r < particle_of_row_.size(); ++r) p[particle_of_row_[r]] = ppe_solution_[r];
  // Boundary pressures from the solved fluid pressures (formulation §13.2).
  const std::size_t n = particles_.size();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t b = 0; b < n; ++b) {
    if (!is_boundary(b)) continue;
    double value = ex_hydrostatic_[b];
    for (std::uint64_t m = ex_offsets_[b]; m < ex_offsets_[b + 1]; ++m) value += ex_weight_[m] * p[ex_fluid_[m]];
    p[b] = ex_offsets_[b] == ex_offsets_[b + 1] ? 0.0 : value;
  }
}

// Corrector: u^{k+1} = u* − (Δt/ρ_0) L_i Σ_j V_j (p_j − p_i) F_ij e_ij (formulation §10.3).
template <int dim>
void IsphSolver<dim>::correct(double dt) {
  const std::size_t n = particles_.size();
  const auto &x = particles_.position;
  const auto &V = particles_.volume;
  const auto &p = particles_.pressure;
  auto &u = particles_.velocity;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(i)) continue;
    Vec<dim> sum = Vec<dim>::Zero();
    for_each_pair(i, neighbours_, grid_, x, kernel_.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
      if (!is_fluid(j) && !is_boundary(j)) return;
      sum += (V[j] * (p[j] - p[i]) * kernel_.F_over_r(d)) * r;
    });
    u[i] = u_star_[i] - (dt / rho0_) * (correction_[i] * sum) / implicit_[i];  // drag-consistent (predict)
  }
}

// ---------------------------------------------------------------------------------------------
// DS — dynamic stabilisation, the reconstruction of formulation §9.5 [derived]: for every pair
// whose end-of-step distance r̂ = r^k + Δt u^{k+1} would fall below α_DS d_ij, restore that distance
// along the current pair direction within one step (τ = Δt), momentum-conserving with the partial
// masses: each fluid particle of a fluid pair takes half, a fluid particle facing a wall all of it.
// ---------------------------------------------------------------------------------------------
template <int dim>
void IsphSolver<dim>::stabilise(double dt) {
  const std::size_t n = particles_.size();
  const auto &V = particles_.volume;
  auto &u = particles_.velocity;
  const double alpha = case_.isph.ds_alpha, omega = case_.isph.ds_relaxation;
  std::vector<Vec<dim>> delta(n, Vec<dim>::Zero());
  std::vector<double> size(n);  // V^(1/D)
  for (std::size_t i = 0; i < n; ++i) size[i] = dim == 2 ? std::sqrt(V[i]) : std::cbrt(V[i]);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid(i)) continue;
    const Vec<dim> hat_i = x_old_[i] + dt * u[i];
    const double size_i = size[i];
    for (const std::uint32_t *q = neighbours_.begin(i); q != neighbours_.end(i); ++q) {
      const std::uint32_t j = *q;
      if (!is_fluid(j) && !is_boundary(j)) continue;
      const Vec<dim> hat_j = is_fluid(j) ? Vec<dim>(x_old_[j] + dt * u[j]) : x_old_[j];
      const Vec<dim> hat = grid_.displacement(hat_i, hat_j);
      const double limit = alpha * 0.5 * (size_i + size[j]);
      if (hat.squaredNorm() >= limit * limit) continue;
      const Vec<dim> now = grid_.displacement(x_old_[i], x_old_[j]);
      const double now_norm = now.norm();
      if (now_norm == 0.0) continue;
      const Vec<dim> e = now / now_norm;
      const double along = hat.dot(e);
      const double across2 = std::max(0.0, hat.squaredNorm() - along * along);
      const double gap = std::sqrt(std::max(0.0, limit * limit - across2)) - along;
      if (gap <= 0.0) continue;
      const double share = is_fluid(j) ? 0.5 : 1.0;
      delta[i] -= (share * gap / dt) * e;
    }
  }
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i)
    if (is_fluid(i)) u[i] += omega * delta[i];
}

template <int dim>
void IsphSolver<dim>::move(double dt, StepReport &report) {
  const std::size_t n = particles_.size();
  auto &x = particles_.position;
  const auto &u = particles_.velocity;
  double umax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : umax) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (is_fluid(i)) {
      x[i] = grid_.wrap(x_old_[i] + dt * u[i]);
      acceleration_[i] = (u[i] - u_old_[i]) / dt;
      umax = std::max(umax, u[i].norm());
    } else if (particles_.kind[i] == ParticleKind::buffer) {
      x[i] = grid_.wrap(x_old_[i] + dt * u[i]);
    }
  }
  report.max_speed = umax;
}

template <int dim>
void IsphSolver<dim>::check_state() const {
  const auto &p = particles_;
  const Box<dim> box = domain_of<dim>(case_);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(i)) continue;
    std::ostringstream s;
    if (!p.velocity[i].allFinite())
      s << "velocity is not finite";
    else if (!std::isfinite(p.pressure[i]))
      s << "pressure is not finite";
    else if (!p.position[i].allFinite() || !box.contains(p.position[i])) {
      s << "left the domain at (";
      for (int d = 0; d < dim; ++d) s << (d ? ", " : "") << p.position[i][d];
      s << ")";
    } else
      continue;
    throw StepFailure(step_, time_, p.id[i], s.str());
  }
}

// ---------------------------------------------------------------------------------------------
// One step k → k+1 (formulation §11).
// ---------------------------------------------------------------------------------------------
template <int dim>
StepReport IsphSolver<dim>::advance() {
  StepReport report;
  update_neighbours(true, report);

  // State k: porous state, ECS inputs ε^k and (∇·u)^k, the wall ghost velocities for the viscous term.
  auto t = Clock::now();
  porous_state(particles_.velocity);
  boundary_state(particles_.velocity, particles_.velocity, true);
  shepard_and_gc();
  velocity_divergence(particles_.velocity, divergence_old_);
  epsilon_old_.assign(particles_.size(), 0.0);
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (is_fluid(i)) epsilon_old_[i] = shepard_[i] / lattice_shepard(particles_.volume_fraction[i]) - 1.0;
  const double dt = choose_time_step();
  report.dt = dt;
  predict(dt);
  report.t_pairs += seconds_since(t);

  // State *: neighbours, boundary state, GC, free surface, PPE source.
  update_neighbours(false, report);
  t = Clock::now();
  // The porosity rate at the predicted positions with the velocity of the particles' motion,
  // u^k, not u* [derived]: u* − u^k = Δt a* is the part the pressure is about to cancel (gravity
  // at rest), and counting it as motion into the medium makes the source demand an expansion at
  // every porosity interface of a fluid at rest (measured: a 50 % pressure spike above a porous
  // layer at the first step; a (1/φ)∇·(φ∇p) Laplacian fixes the statics but grows unstable at the
  // interface within 2 s). The same split as at walls (boundary_state).
  porous_state(u_old_);
  boundary_state(u_star_, u_old_, false);
  shepard_and_gc();
  detect_free_surface();
  rhs_.assign(particles_.size(), 0.0);
  if (case_.isph.schemes.HS) {
    velocity_divergence(u_star_, divergence_);
    for (std::size_t i = 0; i < particles_.size(); ++i) rhs_[i] = divergence_[i];
  } else {
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (is_fluid(i))
        rhs_[i] = density_invariance_source(shepard_[i], lattice_shepard(particles_.volume_fraction[i]), dt);
  }
  // The modified PPE (formulation §8.2, Eq. 12): ∇·u^{k+1} = −(1/φ) Dφ/Dt, so (1/φ) Dφ/Dt joins
  // the source; a particle entering the medium (Dφ/Dt < 0) is made to expand to V_0/φ.
  if (case_.isph.volume_variation)
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (is_fluid(i)) rhs_[i] += phi_rate_[i] / particles_.volume_fraction[i];
  if (case_.isph.schemes.ECS)
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (is_fluid(i)) rhs_[i] += error_compensating_source(epsilon_old_[i], divergence_old_[i]);
  // Density-invariance relaxation (Asai et al. 2012) [derived for porous media]: ECS is dynamic —
  // it vanishes once the particles stop — so a volume error left by the flow is never removed.
  // Water entering a porous zone must expand to V_0/φ within the few steps it takes to cross the
  // 2h band, and the rate source (1/φ)Dφ/Dt does that with a first-order time error: after a
  // filling the layer stood 7 % compressed (Γ/Γ_lat = 1.07) and the level 0.6 d_0 low. The static
  // term −γ ε/Δt relaxes ε over ~1/γ steps; only at particles whose full support measures ε
  // (λ_min ≥ 0.9, as in fluid_volume_by_density). A body of water without a free surface cannot
  // change its volume, so there the term is dropped (pin_floating_components): a uniform ε (the
  // kernel sum of a slightly non-square lattice) would otherwise be an incompatible source.
  const double gamma = case_.isph.schemes.density_relaxation;
  relaxation_.assign(particles_.size(), 0.0);
  if (gamma > 0.0)
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (is_fluid(i) && surface_[i] == SurfaceState::interior && lambda_min_[i] >= 0.9) {
        relaxation_[i] = -gamma * epsilon_old_[i] / dt;
        rhs_[i] += relaxation_[i];
      }
  report.t_pairs += seconds_since(t);

  solve_pressure(dt, report);

  t = Clock::now();
  correct(dt);
  if (case_.isph.schemes.DS) stabilise(dt);
  // What is left of the constraint ∇·u = −(1/φ) Dφ/Dt after the projection, at interior particles
  // (a diagnostic: the relative volume error per step).
  velocity_divergence(particles_.velocity, divergence_);
  const bool variable = case_.isph.volume_variation;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (is_fluid(i) && surface_[i] == SurfaceState::interior) {
      const double residual = divergence_[i] + (variable ? phi_rate_[i] / particles_.volume_fraction[i] : 0.0);
      report.max_divergence_error = std::max(report.max_divergence_error, std::abs(residual) * dt);
    }
  move(dt, report);
  report.t_pairs += seconds_since(t);
  for (std::size_t i = 0; i < particles_.size(); ++i) report.surface_particles += surface_[i] != SurfaceState::interior;

  time_ += dt;
  ++step_;
  check_state();
  return report;
}

template <int dim>
typename IsphSolver<dim>::Checkpoint IsphSolver<dim>::checkpoint() const {
  return {time_, step_, acceleration_, linear_solver_->state()};
}

template <int dim>
void IsphSolver<dim>::restore(const Checkpoint &c) {
  time_ = c.time;
  step_ = c.step;
  acceleration_ = c.acceleration;
  force_rebuild_ = true;
  linear_solver_->restore(c.linear_solver);
}

template <int dim>
double IsphSolver<dim>::fluid_volume_by_density() const {
  double v = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (!is_fluid(i)) continue;
    // Only a full support measures compression; near the surface the Shepard sum is truncated.
    const bool interior = i < lambda_min_.size() && lambda_min_[i] >= 0.9 && shepard_[i] > 0.0;
    v += particles_.volume_fraction[i] * particles_.volume[i] *
         (interior ? lattice_shepard(particles_.volume_fraction[i]) / shepard_[i] : 1.0);
  }
  return v;
}

template <int dim>
double IsphSolver<dim>::pressure_head_at(const Vec<dim> &point) const {
  // Linear moving least squares with the Shepard weights V_j W_j: p(x) = a_0 of the fit
  // p_j ≈ a_0 + a·(x_j − x), exact for a linear field. Plain Shepard is not: where the particle
  // volumes jump (a fluid–porous face, V_0 → V_0/n) its first moment is not zero, and the head of
  // a hydrostatic layer read 2 mm (0.1 d_0) low at the face while the particle pressures were
  // exact to 0.03 mm (docs/validation.md §4). Shepard is the fallback where the fit is degenerate
  // (a probe at the surface or in a splash).
  using Matrix = Eigen::Matrix<double, dim + 1, dim + 1>;
  using Vector = Eigen::Matrix<double, dim + 1, 1>;
  Matrix moments = Matrix::Zero();
  Vector rhs = Vector::Zero();
  double fluid_weight = 0.0;
  const double s2 = kernel_.support() * kernel_.support(), h = kernel_.h();
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (!is_fluid(i) && !is_boundary(i)) continue;
    const Vec<dim> r = grid_.displacement(point, particles_.position[i]);  // x_i − x
    const double d2 = r.squaredNorm();
    if (d2 >= s2) continue;
    const double w = particles_.volume[i] * kernel_.W(std::sqrt(d2));
    Vector basis;
    basis << 1.0, r / h;  // scaled so that the moments are O(1)
    moments += w * basis * basis.transpose();
    rhs += w * particles_.pressure[i] * basis;
    if (is_fluid(i)) fluid_weight += w;
  }
  if (fluid_weight <= 0.0 || moments(0, 0) <= 0.0) return 0.0;
  const double shepard = rhs(0) / moments(0, 0);
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(moments / moments(0, 0), Eigen::EigenvaluesOnly);
  const double p = eigen.eigenvalues()(0) > 1e-3 ? moments.ldlt().solve(rhs)(0) : shepard;
  return p / (rho0_ * gravity_.norm());
}

template <int dim>
double IsphSolver<dim>::surface_elevation_at(double x) const {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    if (!is_fluid(i)) continue;
    const Vec<dim> &p = particles_.position[i];
    Vec<dim> probe = p;
    probe[0] = x;
    if (std::abs(grid_.displacement(probe, p)[0]) > d0_) continue;
    top = std::max(top, p[dim - 1] + 0.5 * std::pow(particles_.volume[i], 1.0 / dim));
  }
  return std::isfinite(top) ? top : std::numeric_limits<double>::quiet_NaN();
}

template class IsphSolver<2>;

}  // namespace isph
