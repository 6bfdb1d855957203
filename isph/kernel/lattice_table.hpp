#pragma once
// Lattice references as functions of the fluid fraction φ (formulation §8.4): a particle at fraction
// φ sits on a lattice of spacing d_0 φ^(−1/D) (d_0 without volume variation), and its Shepard sum
// and neighbour count are compared with that lattice's — Γ_lat(φ) for the density deviation
// ε = Γ/Γ_lat − 1 (ECS, free surface, density relaxation), the neighbour count for the free surface.
// Tabulated once on [φ_floor, 1] and interpolated linearly, with a node at each material's n_w so
// the interior of every porous zone is referenced exactly.
#include <vector>

#include "isph/kernel/wendland.hpp"

namespace isph {

class LatticeTable {
 public:
  /// Equal intervals on [φ_floor, 1], 65 nodes (formulation §8.4 suggests about 64 points on
  /// [min n_w, 1]). Between nodes the linear interpolation is off the local lattice's Γ by up to
  /// 4.2e-4 (Larese set-up; LatticeTable.InterpolatesTheShepardSumOfTheLocalLattice prints it and
  /// bounds it by 1e-3) — only particles in the 2h band of a porous face sit there; at every node,
  /// every material's n_w among them, it is exact.
  static constexpr int intervals = 64;

  template <int dim>
  LatticeTable(const WendlandQuintic<dim> &kernel, double d0, double phi_floor, const std::vector<double> &porosities,
               bool volume_variation);

  double shepard(double phi) const { return lookup(shepard_, phi); }
  double neighbours(double phi) const { return lookup(neighbours_, phi); }

 private:
  double lookup(const std::vector<double> &values, double phi) const;

  std::vector<double> phi_, shepard_, neighbours_;
};

}  // namespace isph
