#include "isph/diagnostics/volumes.hpp"

namespace isph {

template <int dim>
double fluid_volume(const ParticleSet<dim> &p) {
  double v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) v += p.volume_fraction[i] * p.volume[i];
  return v;
}

template <int dim>
double fluid_volume_by_density(const ParticleSet<dim> &p, const KernelSums<dim> &sums, const LatticeTable &lattice) {
  double v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    // Only a full support measures compression; near the surface the Shepard sum is truncated.
    const bool complete = i < sums.lambda_min.size() && sums.lambda_min[i] >= full_support_eigenvalue && sums.shepard[i] > 0.0;
    v += p.volume_fraction[i] * p.volume[i] * (complete ? lattice.shepard(p.volume_fraction[i]) / sums.shepard[i] : 1.0);
  }
  return v;
}

template double fluid_volume(const ParticleSet<2> &);
template double fluid_volume_by_density(const ParticleSet<2> &, const KernelSums<2> &, const LatticeTable &);

}  // namespace isph
