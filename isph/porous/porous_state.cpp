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
  const std::size_t materials = medium.materials.size();
  const auto &x = p.position;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    double solid = 0.0, rate = 0.0, grain = 0.0;
    std::array<double, Case::max_materials> share{};  // per material, for the closure blend
    for_each_pair(i, skeleton, context.grid, x, kernel.support(), [&](std::uint32_t j, const Vec<dim> &r, double d) {
      const PorousMedium::MaterialData &m = medium.materials[p.material[j]];
      const double w = m.solid_fraction * p.volume[j] * kernel.W(d);
      solid += w;
      rate -= m.solid_fraction * p.volume[j] * kernel.F_over_r(d) * r.dot(u[i]);
      grain += w * m.d50;
      share[p.material[j]] += w;
    });
    const double phi = std::clamp(1.0 - solid / gamma_s, medium.phi_floor, 1.0);
    p.volume_fraction[i] = phi;
    p.volume[i] = variable ? V0 / phi : V0;
    p.mass[i] = context.rho0 * p.volume[i];
    rates.phi_rate[i] = rate / gamma_s;
    p.material[i] = -1;
    if (solid > 0.0 && phi < 1.0) {
      p.material[i] = dominant_material(share, materials);
      const double d_c = grain / solid;
      for (std::size_t m = 0; m < materials; ++m) {
        if (share[m] <= 0.0) continue;
        const PorousMedium::MaterialData &data = medium.materials[m];
        const Resistance r = evaluate_resistance(*data.closure, data.parameters, phi, d_c, context.nu, g);
        rates.drag_c1[i] += share[m] / solid * r.c1;
        rates.drag_c2[i] += share[m] / solid * r.c2;
      }
    }
  }
}

template void evaluate_porous_state(const StepContext<2> &, const NeighbourList<2> &, const std::vector<Vec<2>> &,
                                    ParticleSet<2> &, PorousRates &);

}  // namespace isph
