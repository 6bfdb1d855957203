#pragma once
// `isph.initial_state: seepage`: a run that starts from the continuum steady state instead of an
// empty reservoir (docs/open-boundaries.md). The deal.II reference (`isph seepage`) solves the case;
// the water then fills
//   - the reservoir: clear water downstream of the inlet and upstream of the porous body's upstream
//     face, up to the FE upstream level H1, with the hydrostatic pressure ρ_0 |g| (H1 − y);
//   - the porous body where the FE pressure head ψ ≥ 0 (below the phreatic line), with p = ρ_0 |g| ψ;
// at rest, on the lattices of formulation §5.5. The spin-up the particle run then still needs is the
// acceleration of the water to the seepage velocity and the outflow sheet downstream of the dam.
#include <iosfwd>

#include "coupling/case/case.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

struct SeepageStart {
  ParticleSet<2> particles;
  double upstream_level;  ///< the FE H1 [m]
};

/// Solves the reference and lays out the water. Throws CaseError at `isph.initial_state` when the
/// reference refuses the case or does not converge. `progress` (may be null) gets the FE's lines.
SeepageStart make_seepage_start(const Case &c, std::ostream *progress);

/// Checks, without solving, that the reference accepts the case (`isph check`).
void check_seepage_start(const Case &c);

}  // namespace isph
