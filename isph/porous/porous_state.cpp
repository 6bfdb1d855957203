#include "isph/porous/porous_state.hpp"

#include <algorithm>
#include <array>

#include "isph/neighbours/pair_loop.hpp"
#include "isph/porous/skeleton_table.hpp"

namespace isph {

namespace {

/// The material with the largest skeleton share (−1 if none).
int dominant_material(const std::array<double, Case::max_materials> &share, std::size_t materials) {
  int best = -1;
  for (std::size_t m = 0; m < materials; ++m)
    if (share[m] > 0.0 && (best < 0 || share[m] > share[best])) best = static_cast<int>(m);
  return best;
}

}  // namespace

PorousSample porous_sample(const PorousMedium &medium, const SkeletonSum &sum, double nu, double g) {
  PorousSample s;
  s.phi = fluid_fraction(medium, sum.solid);
  if (!(sum.solid > 0.0 && s.phi < 1.0)) return s;
  s.material = dominant_material(sum.share, medium.materials.size());
  const double d_c = sum.grain / sum.solid;
  Resistance &blend = s.resistance;
  for (std::size_t m = 0; m < medium.materials.size(); ++m) {
    if (sum.share[m] <= 0.0) continue;
    const PorousMedium::MaterialData &data = medium.materials[m];
    const Resistance r = evaluate_resistance(*data.closure, data.parameters, s.phi, d_c, nu, g);
    const double weight = sum.share[m] / sum.solid;
    blend.c1 += weight * r.c1;
    blend.c2 += weight * r.c2;
    blend.head.a += weight * r.head.a;
    blend.head.b += weight * r.head.b;
  }
  return s;
}

namespace {

/// The state of fluid particle i from its skeleton sums and −Σ φ_p,j V_s,j (F/r) r_ij·u_i = −∇S·u_i.
template <int dim>
void store_porous_state(const StepContext<dim> &context, double g, std::size_t i, const SkeletonSum &sum, double rate,
                        ParticleSet<dim> &p, PorousRates &rates) {
  const PorousSample s = porous_sample(context.medium, sum, context.nu, g);
  p.volume_fraction[i] = s.phi;
  p.volume[i] = context.volume_variation() ? context.V0 / s.phi : context.V0;
  p.mass[i] = context.rho0 * p.volume[i];
  rates.phi_rate[i] = rate / context.medium.skeleton_shepard;
  p.material[i] = s.material;
  rates.drag_c1[i] = s.resistance.c1;
  rates.drag_c2[i] = s.resistance.c2;
}

/// Sizes `rates`; false in clear water (φ = 1, V = V_0 as laid out).
template <int dim>
bool start_porous_state(const StepContext<dim> &context, std::size_t n, PorousRates &rates) {
  rates.phi_rate.assign(n, 0.0);
  rates.drag_c1.assign(n, 0.0);
  rates.drag_c2.assign(n, 0.0);
  return !context.medium.empty();
}

}  // namespace

template <int dim>
void evaluate_porous_state(const StepContext<dim> &context, const SkeletonTable<dim> &table,
                           const std::vector<Vec<dim>> &u, ParticleSet<dim> &p, PorousRates &rates) {
  const std::size_t n = p.size();
  if (!start_porous_state(context, n, rates)) return;
  const double g = context.gravity.norm();
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    SkeletonSum sum;
    Vec<dim> grad_solid;
    table.sample(p.position[i], sum, grad_solid);
    store_porous_state(context, g, i, sum, -grad_solid.dot(u[i]), p, rates);
  }
}

template <int dim>
void evaluate_porous_state(const StepContext<dim> &context, const NeighbourList<dim> &skeleton,
                           const std::vector<Vec<dim>> &u, ParticleSet<dim> &p, PorousRates &rates) {
  const std::size_t n = p.size();
  if (!start_porous_state(context, n, rates)) return;
  const double g = context.gravity.norm();
  const PorousMedium &medium = context.medium;
  const auto &kernel = context.kernel;
  const auto &x = p.position;
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    SkeletonSum sum;
    double rate = 0.0;
    for_each_pair(i, skeleton, context.grid, x, kernel.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
      sum.add(medium, p.material[j], p.volume[j], kernel.W(d));
      rate -= medium.materials[p.material[j]].solid_fraction * p.volume[j] * kernel.F_over_r(d) * r.dot(u[i]);
    });
    store_porous_state(context, g, i, sum, rate, p, rates);
  }
}

template void evaluate_porous_state(const StepContext<2> &, const SkeletonTable<2> &, const std::vector<Vec<2>> &,
                                    ParticleSet<2> &, PorousRates &);
template void evaluate_porous_state(const StepContext<2> &, const NeighbourList<2> &, const std::vector<Vec<2>> &,
                                    ParticleSet<2> &, PorousRates &);

}  // namespace isph
