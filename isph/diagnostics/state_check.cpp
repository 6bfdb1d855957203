#include "isph/diagnostics/state_check.hpp"

#include <sstream>

#include "isph/step/step_failure.hpp"

namespace isph {

template <int dim>
void check_particles(const StepContext<dim> &context, const ParticleSet<dim> &p, long step, double time) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool fluid = p.kind[i] == ParticleKind::fluid;
    if (!fluid && p.kind[i] != ParticleKind::buffer) continue;
    std::ostringstream s;
    if (fluid && !p.velocity[i].allFinite())
      s << "velocity is not finite";
    else if (fluid && !std::isfinite(p.pressure[i]))
      s << "pressure is not finite";
    else if (!p.position[i].allFinite() || !context.domain.contains(p.position[i])) {
      s << (fluid ? "" : "buffer particle ") << "left the domain at (";
      for (int d = 0; d < dim; ++d) s << (d ? ", " : "") << p.position[i][d];
      s << ")";
    } else
      continue;
    throw StepFailure(step, time, p.id[i], s.str());
  }
}

template void check_particles(const StepContext<2> &, const ParticleSet<2> &, long, double);

}  // namespace isph
