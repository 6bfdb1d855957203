#include "isph/operators/kernel_sums.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "isph/boundaries/wall_mirror.hpp"
#include "isph/neighbours/pair_loop.hpp"
#include "isph/operators/velocity_divergence.hpp"
#include "isph/operators/viscous_term.hpp"

namespace isph {

namespace {

/// One pair's contribution to B_i: V_j F r e ⊗ e = V_j (F/r) r ⊗ r.
template <int dim>
inline Tensor<dim> gc_term(double Vj, double F_over_r, const Vec<dim> &r) {
  return (Vj * F_over_r) * r * r.transpose();
}

/// One pair's displacement, its square and length, and the kernel's W and F/r there.
template <int dim>
struct PairGeometry {
  Vec<dim> r;
  double d2, d, W, F_over_r;
};

/// What one fluid particle's pairs sum to (formed by sum_pairs).
template <int dim>
struct PairSums {
  double gamma;
  Tensor<dim> B;
  Vec<dim> inward;
  double div;
  Vec<dim> viscous;
  int count;
  double nearest_wall;
  std::uint32_t wall;
};

/// Particle i's pair sums, one kernel evaluation a pair (kept out of line, as measured at stop 29 of
/// docs/performance.md). Without the geometry, B, the normal's pull and the count stay zero.
template <int dim, bool with_divergence, bool with_viscous, bool with_geometry>
[[gnu::noinline]] PairSums<dim> sum_pairs(std::size_t i, const StepContext<dim> &context,
                                          const NeighbourList<dim> &neighbours, const ParticleSet<dim> &p,
                                          const StateVelocity<dim> *velocity) {
  const auto &kernel = context.kernel;
  // Raw pointers: through the vectors every pair reloaded each array's address.
  const ParticleKind *kind = p.kind.data();
  const double *V = p.volume.data();
  const double *phi = p.volume_fraction.data();
  const Vec<dim> *u = velocity ? velocity->u.data() : nullptr;
  const WallState<dim> *walls = velocity ? &velocity->walls : nullptr;
  const bool weighted = with_viscous && velocity->phi_weighted;
  const Vec<dim> u_i = velocity ? u[i] : Vec<dim>::Zero();
  double gamma = V[i] * kernel.W(0.0);
  Tensor<dim> B = Tensor<dim>::Zero();
  Vec<dim> inward = Vec<dim>::Zero();
  double div = 0.0;
  Vec<dim> viscous = Vec<dim>::Zero();
  int count = 0;
  double nearest_wall = std::numeric_limits<double>::infinity();
  std::uint32_t wall = 0;
  // First the pairs' geometry and kernel values, a loop whose iterations do not wait for each
  // other; then the sums over the pairs within the support, in the list's order.
  thread_local std::vector<PairGeometry<dim>> pairs;
  const std::uint32_t *list = neighbours.begin(i);
  const std::size_t m = static_cast<std::size_t>(neighbours.end(i) - list);
  if (pairs.size() < m) pairs.resize(m);
  const Vec<dim> *x = p.position.data();
  const Vec<dim> x_i = x[i];
  const double s2 = kernel.support() * kernel.support();
  for (std::size_t k = 0; k < m; ++k) {
    PairGeometry<dim> &g = pairs[k];
    g.r = context.grid.displacement(x_i, x[list[k]]);
    g.d2 = g.r.squaredNorm();
    g.d = std::sqrt(g.d2);
    const auto both = kernel.W_and_F_over_r(g.d);
    g.W = both.W;
    g.F_over_r = both.F_over_r;
  }
  for (std::size_t k = 0; k < m; ++k) {
    const PairGeometry<dim> &g = pairs[k];
    if (g.d2 >= s2) continue;
    const std::uint32_t j = list[k];
    const Vec<dim> &r = g.r;
    const double d = g.d, W = g.W, F_over_r = g.F_over_r;
    const ParticleKind kind_j = kind[j];
    if (kind_j == ParticleKind::skeleton) continue;
    if constexpr (with_geometry) ++count;
    const double Vj = V[j];
    gamma += Vj * W;
    if constexpr (with_geometry) B += gc_term<dim>(Vj, F_over_r, r);
    if (kind_j == ParticleKind::fluid) {
      if constexpr (with_geometry) inward += Vj * F_over_r * r;
      if constexpr (with_divergence) div += divergence_term<dim>(Vj, F_over_r, r, u[j] - u_i);
      if constexpr (with_viscous) {
        const double mean_phi = weighted ? 0.5 * (phi[i] + phi[j]) / phi[i] : 1.0;
        viscous += viscous_term<dim>(Vj, mean_phi, F_over_r, u[j] - u_i);
      }
    } else if (is_boundary(kind_j)) {
      if constexpr (with_geometry)
        if (d < nearest_wall && p.wall_normal[j].squaredNorm() > 0.0) nearest_wall = d, wall = j;
      if constexpr (with_divergence)
        div += divergence_term<dim>(Vj, F_over_r, r, walls->u_source[j] - u_i);
      if constexpr (with_viscous)
        viscous += viscous_term<dim>(Vj, 1.0, F_over_r, walls->u_ghost[j] - u_i);
    }
  }
  return {gamma, B, inward, div, viscous, count, nearest_wall, wall};
}

template <int dim, bool with_divergence, bool with_viscous, bool with_geometry>
void kernel_sum_pass(const StepContext<dim> &context, const NeighbourList<dim> &neighbours, const ParticleSet<dim> &p,
                     const GradientCorrection<dim> &gradient_correction, KernelSums<dim> &sums,
                     const StateVelocity<dim> *velocity) {
  const std::size_t n = p.size();
  // Every entry is written in the loop (the defaults for particles other than fluid): filled
  // beforehand, on one thread, the arrays cost as much as a tenth of the pass.
  sums.shepard.resize(n);
  if constexpr (with_geometry) {
    sums.correction.resize(n);
    sums.lambda_min.resize(n);
    sums.normal.resize(n);
    sums.neighbour_count.resize(n);
  }
  if constexpr (with_divergence) sums.divergence.resize(n);
  else sums.divergence.clear();
  if constexpr (with_viscous) sums.viscous.resize(n);
  else sums.viscous.clear();
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) {
      sums.shepard[i] = 0.0;
      if constexpr (with_geometry) {
        sums.correction[i] = Tensor<dim>::Identity();
        sums.lambda_min[i] = 1.0;
        sums.normal[i] = Vec<dim>::Zero();
        sums.neighbour_count[i] = 0;
      }
      if constexpr (with_divergence) sums.divergence[i] = 0.0;
      if constexpr (with_viscous) sums.viscous[i] = Vec<dim>::Zero();
      continue;
    }
    PairSums<dim> pair =
        sum_pairs<dim, with_divergence, with_viscous, with_geometry>(i, context, neighbours, p, velocity);
    sums.shepard[i] = pair.gamma;
    if constexpr (with_geometry) {
      Vec<dim> &inward = pair.inward;
      if (std::isfinite(pair.nearest_wall)) add_mirror_images(context, neighbours, p, i, pair.wall, inward);
      sums.neighbour_count[i] = pair.count;
      sums.lambda_min[i] = smallest_eigenvalue<dim>(pair.B);
      sums.correction[i] = gradient_correction(pair.B, sums.lambda_min[i]);
      const double norm = inward.norm();
      sums.normal[i] = norm > 0.0 ? Vec<dim>(-inward / norm) : Vec<dim>::Zero();
    }
    if constexpr (with_divergence) sums.divergence[i] = pair.div;
    if constexpr (with_viscous) sums.viscous[i] = pair.viscous;
  }
}

/// kernel_sum_pass with the geometry chosen at run time.
template <int dim, bool with_divergence, bool with_viscous>
void kernel_sum_pass(bool with_geometry, const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                     const ParticleSet<dim> &p, const GradientCorrection<dim> &correction, KernelSums<dim> &sums,
                     const StateVelocity<dim> *velocity) {
  if (with_geometry)
    kernel_sum_pass<dim, with_divergence, with_viscous, true>(context, neighbours, p, correction, sums, velocity);
  else
    kernel_sum_pass<dim, with_divergence, with_viscous, false>(context, neighbours, p, correction, sums, velocity);
}

}  // namespace

template <int dim>
void compute_kernel_sums(const StepContext<dim> &context, const NeighbourList<dim> &neighbours,
                         const ParticleSet<dim> &p, const GradientCorrection<dim> &gradient_correction,
                         KernelSums<dim> &sums, const StateVelocity<dim> *velocity, bool with_geometry) {
  const bool divergence = velocity && velocity->with_divergence, viscous = velocity && velocity->with_viscous;
  const auto &c = gradient_correction;
  if (divergence && viscous)
    kernel_sum_pass<dim, true, true>(with_geometry, context, neighbours, p, c, sums, velocity);
  else if (divergence)
    kernel_sum_pass<dim, true, false>(with_geometry, context, neighbours, p, c, sums, velocity);
  else if (viscous)
    kernel_sum_pass<dim, false, true>(with_geometry, context, neighbours, p, c, sums, velocity);
  else
    kernel_sum_pass<dim, false, false>(with_geometry, context, neighbours, p, c, sums, nullptr);
}

template <int dim>
void density_deviation(const KernelSums<dim> &sums, const ParticleSet<dim> &p, const LatticeTable &lattice,
                       std::vector<double> &deviation) {
  deviation.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) deviation[i] = sums.shepard[i] / lattice.shepard(p.volume_fraction[i]) - 1.0;
}

template void compute_kernel_sums(const StepContext<2> &, const NeighbourList<2> &, const ParticleSet<2> &,
                                  const GradientCorrection<2> &, KernelSums<2> &, const StateVelocity<2> *, bool);
template void density_deviation(const KernelSums<2> &, const ParticleSet<2> &, const LatticeTable &,
                                std::vector<double> &);

}  // namespace isph
