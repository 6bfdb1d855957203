#pragma once
// The continuum reference of a case as the particle side uses it (`isph seepage`, `isph compare`,
// `isph.initial_state: seepage`): the deal.II solver with the porosity `reference.porosity` asks
// for — the zones' sharp n_w, or the kernel-smoothed φ(x) of the particles' skeleton
// (isph/porous/skeleton_field.hpp), which the reference library cannot build itself.
#include <iosfwd>
#include <memory>

#include "coupling/case/case.hpp"
#include "reference/seepage.hpp"

namespace isph {

/// Throws CaseError when the reference refuses the case. `progress` may be null.
std::unique_ptr<reference::Seepage> make_continuum_reference(const Case &c, std::ostream *progress);
/// The same with the porosity given (isph compare runs the sharp and the particles' field).
std::unique_ptr<reference::Seepage> make_continuum_reference(const Case &c, ReferenceSettings::Porosity porosity,
                                                             std::ostream *progress);

}  // namespace isph
