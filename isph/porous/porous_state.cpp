#include "isph/porous/porous_state.hpp"

#include <algorithm>
#include <array>

#include "isph/neighbours/pair_loop.hpp"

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
  s.phi = std::clamp(1.0 - sum.solid / medium.skeleton_shepard, medium.phi_floor, 1.0);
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

template <int dim>
void evaluate_porous_state(const StepContext<dim> &context, const NeighbourList<dim> &skeleton,
                           const std::vector<Vec<dim>> &u, ParticleSet<dim> &p, PorousRates &rates) {
  const std::size_t n = p.size();
  rates.phi_rate.assign(n, 0.0);
  rates.drag_c1.assign(n, 0.0);
  rates.drag_c2.assign(n, 0.0);
  const PorousMedium &medium = context.medium;
  if (medium.empty()) return;  // clear water: φ = 1, V = V_0 as laid out
  const auto &kernel = context.kernel;
  const double V0 = context.V0, g = context.gravity.norm(), gamma_s = medium.skeleton_shepard;
  const bool variable = context.volume_variation();
  const auto &x = p.position;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    SkeletonSum sum;
    double rate = 0.0;
    for_each_pair(i, skeleton, context.grid, x, kernel.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
      sum.add(medium, p.material[j], p.volume[j], kernel.W(d));
      rate -= medium.materials[p.material[j]].solid_fraction * p.volume[j] * kernel.F_over_r(d) * r.dot(u[i]);
    });
    const PorousSample s = porous_sample(medium, sum, context.nu, g);
    p.volume_fraction[i] = s.phi;
    p.volume[i] = variable ? V0 / s.phi : V0;
    p.mass[i] = context.rho0 * p.volume[i];
    rates.phi_rate[i] = rate / gamma_s;
    p.material[i] = s.material;
    rates.drag_c1[i] = s.resistance.c1;
    rates.drag_c2[i] = s.resistance.c2;
  }
}

template void evaluate_porous_state(const StepContext<2> &, const NeighbourList<2> &, const std::vector<Vec<2>> &,
                                    ParticleSet<2> &, PorousRates &);

}  // namespace isph
