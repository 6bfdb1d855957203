#pragma once
// The sets a particle can belong to (formulation §1.3). Shared by the layout generator, which
// decides where each kind of particle starts, and the particle solver, which treats each kind.
#include <cstdint>

namespace isph {

enum class ParticleKind : std::uint8_t { fluid = 0, wall = 1, dummy = 2, skeleton = 3, buffer = 4 };
constexpr int particle_kind_count = 5;

/// Wall, dummy and buffer particles: what the fluid's pair sums treat as boundary (formulation §13, §14).
inline bool is_boundary(ParticleKind k) {
  return k == ParticleKind::wall || k == ParticleKind::dummy || k == ParticleKind::buffer;
}

inline const char *to_string(ParticleKind kind) {
  switch (kind) {
    case ParticleKind::fluid: return "fluid";
    case ParticleKind::wall: return "wall";
    case ParticleKind::dummy: return "dummy";
    case ParticleKind::skeleton: return "skeleton";
    case ParticleKind::buffer: return "buffer";
  }
  return "?";
}

}  // namespace isph
