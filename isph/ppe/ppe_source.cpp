#include "isph/ppe/ppe_source.hpp"

#include "isph/schemes/registry.hpp"

namespace isph {

template <int dim>
void build_ppe_source(const StepView<dim> &v, const SchemeSet<dim> &schemes, PpeSource &source) {
  const ParticleSet<dim> &p = v.particles;
  const std::size_t n = p.size();
  source.rhs.assign(n, 0.0);
  source.open_only.assign(n, 0.0);
  if (const Scheme<dim> *estimate = schemes.only(SchemeRole::divergence_estimate)) {
    estimate->estimate_divergence(v, source.rhs);
  } else {
    // Shao & Lo (2003): the relative compression −ε* of the predicted positions per time step.
    density_deviation(v.state.sums, p, v.context.lattice, source.rhs);
    for (std::size_t i = 0; i < n; ++i)
      if (p.kind[i] == ParticleKind::fluid) source.rhs[i] = -source.rhs[i] / v.state.dt;
  }
  if (v.context.volume_variation())
    for (std::size_t i = 0; i < n; ++i)
      if (p.kind[i] == ParticleKind::fluid) source.rhs[i] += v.state.porous.phi_rate[i] / p.volume_fraction[i];
  schemes.for_each(SchemeRole::ppe_source, [&](const Scheme<dim> &s) { s.add_source(v, source); });
}

template void build_ppe_source(const StepView<2> &, const SchemeSet<2> &, PpeSource &);

}  // namespace isph
