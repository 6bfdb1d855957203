#pragma once
// The particle state, stored as structure of arrays (one contiguous array per field) so pair loops
// stream through memory and fields can be written or exchanged one at a time.
//
// Every particle has a global id that never changes (particles are re-sorted in memory, and later
// distributed over processes); `kind` says which set it belongs to (formulation §1.3).
//
// The field table (`for_each_field`) is the one list of the fields: resizing, the re-sort by cell
// key, snapshots, checkpoints and restarts all iterate it, so a field added to the table is
// carried everywhere. Checkpoints hold every field; snapshots those marked for them.
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "coupling/discretisation/particle_kind.hpp"
#include "coupling/geometry/vec.hpp"

namespace isph {

/// One row of the field table.
struct FieldInfo {
  const char *name;   ///< dataset name in snapshots and checkpoints
  bool in_snapshot;   ///< written to OUT/snapshots (checkpoints hold every field)
};

/// The zero of a field's element type (Eigen vectors are not zeroed by their default constructor).
template <typename T>
T zero_value() {
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>)
    return T{};
  else
    return T::Zero();
}

/// The spacing V^(1/D) of a particle of volume V.
template <int dim>
inline double spacing_of_volume(double V) {
  return dim == 2 ? std::sqrt(V) : std::cbrt(V);
}

/// Applies `order` (new index k takes old index order[k]) to a per-particle array; indices not in
/// `order` are dropped.
template <typename T>
void permute(std::vector<T> &values, const std::vector<std::uint32_t> &order) {
  std::vector<T> sorted(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = values[order[k]];
  values.swap(sorted);
}

template <int dim>
struct ParticleSet {
  std::vector<std::uint64_t> id;
  std::vector<ParticleKind> kind;
  std::vector<Vec<dim>> position;  ///< [m]
  std::vector<Vec<dim>> velocity;  ///< intrinsic (pore) velocity u [m/s] (formulation §1.2)
  std::vector<double> pressure;    ///< gauge pressure p [Pa]
  std::vector<double> volume;      ///< V_i [m^D] (V_0/φ_i for fluid)
  std::vector<double> mass;        ///< real mass m_i [kg] (m_0/φ_i for fluid)
  std::vector<double> volume_fraction;  ///< fluid fraction φ_i; skeleton: n_w of its material
  /// Skeleton: its material. Fluid: the material whose skeleton dominates the particle's kernel
  /// support, i.e. whose closure sets most of its drag (−1 where φ = 1). Others: −1.
  std::vector<int> material;
  std::vector<std::uint8_t> free_surface;  ///< fluid: 0 interior, 1 free surface, 2 isolated, 3 surface band
  std::vector<Vec<dim>> wall_normal;       ///< wall, dummy, buffer: unit normal into the fluid
  std::vector<std::uint8_t> free_slip;     ///< wall, dummy: 1 for a free-slip wall
  std::vector<Vec<dim>> resistance;        ///< fluid: porous drag acceleration −c u^k of the last step [m/s²]
  std::vector<Vec<dim>> acceleration;      ///< fluid: (u^{k+1} − u^k)/Δt of the last step [m/s²]

  /// Calls visit(FieldInfo, field array) for every field, in table order.
  template <typename Visitor>
  void for_each_field(Visitor &&visit) { visit_fields(*this, visit); }
  template <typename Visitor>
  void for_each_field(Visitor &&visit) const { visit_fields(*this, visit); }

  std::size_t size() const { return id.size(); }

  /// Every field to n entries; new entries are zero.
  void resize(std::size_t n) {
    for_each_field([n](const FieldInfo &, auto &field) {
      using T = typename std::decay_t<decltype(field)>::value_type;
      field.resize(n, zero_value<T>());
    });
  }

  /// Re-sorts every field: new index k takes old index order[k]; particles not in `order` are removed.
  void permute(const std::vector<std::uint32_t> &order) {
    for_each_field([&order](const FieldInfo &, auto &field) { isph::permute(field, order); });
  }

  /// Appends a copy of particle i (every field) and returns the new index.
  std::size_t append_copy(std::size_t i) {
    for_each_field([i](const FieldInfo &, auto &field) {
      const auto value = field[i];
      field.push_back(value);
    });
    return size() - 1;
  }

  std::size_t count(ParticleKind k) const {
    std::size_t n = 0;
    for (ParticleKind x : kind) n += (x == k);
    return n;
  }

 private:
  template <typename Set, typename Visitor>
  static void visit_fields(Set &p, Visitor &visit) {
    visit(FieldInfo{"id", true}, p.id);
    visit(FieldInfo{"kind", true}, p.kind);
    visit(FieldInfo{"position", true}, p.position);
    visit(FieldInfo{"velocity", true}, p.velocity);
    visit(FieldInfo{"pressure", true}, p.pressure);
    visit(FieldInfo{"volume", true}, p.volume);
    visit(FieldInfo{"mass", true}, p.mass);
    visit(FieldInfo{"volume_fraction", true}, p.volume_fraction);
    visit(FieldInfo{"material", true}, p.material);
    visit(FieldInfo{"free_surface", true}, p.free_surface);
    visit(FieldInfo{"wall_normal", false}, p.wall_normal);
    visit(FieldInfo{"free_slip", false}, p.free_slip);
    visit(FieldInfo{"resistance", true}, p.resistance);
    visit(FieldInfo{"acceleration", false}, p.acceleration);
  }
};

}  // namespace isph
