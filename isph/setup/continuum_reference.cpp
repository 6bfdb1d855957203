#include "isph/setup/continuum_reference.hpp"

#include "coupling/discretisation/particle_layout.hpp"
#include "isph/porous/skeleton_field.hpp"
#include "isph/setup/initial_particles.hpp"

namespace isph {

std::unique_ptr<reference::Seepage> make_continuum_reference(const Case &c, std::ostream *progress) {
  return make_continuum_reference(c, c.reference.porosity, progress);
}

std::unique_ptr<reference::Seepage> make_continuum_reference(const Case &c, ReferenceSettings::Porosity porosity,
                                                             std::ostream *progress) {
  auto fe = std::make_unique<reference::Seepage>(c, progress);
  if (porosity == ReferenceSettings::Porosity::particle_kernel) {
    // The skeleton the run would lay out, summed with the run's kernel and normalisation.
    const StepContext<2> context(c);
    const ParticleSet<2> particles = make_initial_particles(c, make_particle_layout(c));
    auto field = std::make_shared<const SkeletonField<2>>(context, particles);
    fe->set_resistance_field([field](const Vec2 &x) { return field->at(x).resistance.head; });
  }
  return fe;
}

}  // namespace isph
