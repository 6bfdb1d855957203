#pragma once
// The fixed porous skeleton as the particle solver sees it (formulation §3–§4): per material the
// solid fraction φ_p = 1 − n_w, the grain size and the resistance closure, and the constants of the
// fluid-fraction sum.
#include <vector>

#include "coupling/case/case.hpp"
#include "coupling/materials/resistance.hpp"

namespace isph {

struct PorousMedium {
  /// φ is clipped to [φ_floor, 1] with φ_floor = this fraction of min n_w, a guard only
  /// (formulation §4.2): the normalised sum never goes below n_w by more than the lattice ripple.
  static constexpr double porosity_floor_fraction = 0.5;

  struct MaterialData {
    double solid_fraction;  ///< φ_p = 1 − n_w
    double d50;             ///< [m]
    const ResistanceClosure *closure;
    ClosureParameters parameters;
  };

  /// `skeleton_shepard` is Γ_s, the Shepard sum of the skeleton lattice (formulation §4.2).
  PorousMedium(const Case &c, double skeleton_shepard);

  bool empty() const { return materials.empty(); }

  std::vector<MaterialData> materials;  ///< indexed like Case::materials (at most Case::max_materials)
  double skeleton_shepard;
  double phi_floor;
};

inline PorousMedium::PorousMedium(const Case &c, double shepard)
    : skeleton_shepard(shepard), phi_floor(porosity_floor_fraction * c.min_porosity()) {
  for (const Material &m : c.materials) materials.push_back({1.0 - m.porosity, m.d50, m.closure, m.parameters});
}

}  // namespace isph
