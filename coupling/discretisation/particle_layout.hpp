#pragma once
// The initial particle layout of a case: where every fluid, wall, dummy, porous-skeleton and inflow
// buffer particle starts. Pure geometry (no kernel, no solver state); the ISPH set-up turns it
// into a particle set.
//
// All lattices are cell-centred, x = origin + (k + ½) d, so a wall surface on a lattice line sits
// exactly half a spacing from the first fluid row and the first wall row, and a filled polygon whose
// edges lie on lattice lines holds exactly area/d² particles.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "coupling/case/case.hpp"
#include "coupling/discretisation/particle_kind.hpp"

namespace isph {

struct ParticleLayout {
  std::vector<Vec2> position;
  std::vector<ParticleKind> kind;
  /// Fluid: material of the porous zone it starts in (−1 in clear water). Skeleton: its material.
  /// Walls, buffer: −1.
  std::vector<int> material;
  /// Lattice spacing the particle was placed at; its volume is spacing^D. Fluid particles inside a
  /// porous zone sit at d_0 n_w^(−1/D) (formulation §5.5), skeleton points at d_s.
  std::vector<double> spacing;
  /// Walls and buffer: 0 for the first layer, counting away from the fluid. Others: 0.
  std::vector<int> layer;
  /// Walls and buffer: unit normal of the wall surface (the inlet) pointing into the fluid. Others: 0.
  std::vector<Vec2> normal;
  /// Walls: 1 where the wall is free-slip.
  std::vector<std::uint8_t> free_slip;
  /// Fluid entering through the inlet: buffer particles move with this velocity.
  Vec2 inflow_velocity = Vec2::Zero();

  std::size_t size() const { return position.size(); }
  std::size_t count(ParticleKind k) const;
};

/// Builds the layout. Throws CaseError (at the offending key) if a fluid region or the inflow
/// buffer reaches into a wall.
ParticleLayout make_particle_layout(const Case &c);

/// Where the water starts when it is not the case's fluid regions (isph.initial_state: seepage).
using WaterPredicate = std::function<bool(const Vec2 &)>;

/// The layout with water wherever `water` holds: on the d_0 lattice in clear water and on each porous
/// zone's fitted lattice (formulation §5.5) inside it, outside solids and the buffer.
ParticleLayout make_particle_layout(const Case &c, const WaterPredicate &water);

/// Whether a point lies inside a solid: inside a wall region, or behind a wall polyline within its
/// layer thickness.
class SolidMap {
 public:
  explicit SolidMap(const Case &c);

  struct Hit {
    int wall = -1;    ///< index into Case::walls, or −1
    int region = -1;  ///< index into Case::regions (a wall region), or −1
    double depth = 0; ///< distance from the wall surface
    Vec2 surface;     ///< closest point on the wall surface
    Vec2 into_fluid;  ///< unit normal at `surface`, pointing to the fluid side
  };
  /// The solid containing p (the shallowest if several do).
  std::optional<Hit> find(const Vec2 &p) const;
  /// Thickness of wall polyline w: layers × d_0.
  double wall_thickness(std::size_t w) const { return wall_thickness_[w]; }

 private:
  const Case &case_;
  std::vector<Polyline> region_boundaries_;  // closed, per region (empty for non-wall regions)
  std::vector<double> wall_thickness_;
};

}  // namespace isph
