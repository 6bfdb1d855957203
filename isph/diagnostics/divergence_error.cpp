#include "isph/diagnostics/divergence_error.hpp"

#include <algorithm>
#include <cmath>

#include "isph/operators/velocity_divergence.hpp"

namespace isph {

template <int dim>
double max_divergence_error(const StepView<dim> &v, std::vector<double> &divergence) {
  const ParticleSet<dim> &p = v.particles;
  velocity_divergence(v.context, v.neighbours.all(), p, v.state.walls, p.velocity, divergence);
  const bool variable = v.context.volume_variation();
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid && v.state.surface.has_equation(i)) {
      const double residual = divergence[i] + (variable ? v.state.porous.phi_rate[i] / p.volume_fraction[i] : 0.0);
      worst = std::max(worst, std::abs(residual) * v.state.dt);
    }
  return worst;
}

template double max_divergence_error(const StepView<2> &, std::vector<double> &);

}  // namespace isph
