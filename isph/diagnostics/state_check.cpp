#include "isph/diagnostics/state_check.hpp"

#include <sstream>

#include "isph/step/step_failure.hpp"

namespace isph {

template <int dim>
void check_particles(const StepContext<dim> &context, const ParticleSet<dim> &p, long step, double time) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool fluid = p.kind[i] == ParticleKind::fluid;
    if (!fluid && p.kind[i] != ParticleKind::buffer) continue;
    const bool bad_velocity = fluid && !p.velocity[i].allFinite();
    const bool bad_pressure = fluid && !std::isfinite(p.pressure[i]);
    const bool outside = !p.position[i].allFinite() || !context.domain.contains(p.position[i]);
    if (!bad_velocity && !bad_pressure && !outside) continue;
    // The message only for a failing particle: a std::ostringstream per particle is costly (locale set-up).
    std::ostringstream s;
    if (bad_velocity)
      s << "velocity is not finite";
    else if (bad_pressure)
      s << "pressure is not finite";
    else {
      s << (fluid ? "" : "buffer particle ") << "left the domain at (";
      for (int d = 0; d < dim; ++d) s << (d ? ", " : "") << p.position[i][d];
      s << ")";
    }
    throw StepFailure(step, time, p.id[i], s.str());
  }
}

template void check_particles(const StepContext<2> &, const ParticleSet<2> &, long, double);

}  // namespace isph
