#pragma once
// The cell grid of the neighbour search: cubic cells of at least the search radius over the
// domain box, numbered by one key — the Morton (Z-order) code of the cell indices — so that sorting
// particles by key gives memory locality now and a space-filling-curve order for a later domain
// decomposition. Directions may be periodic (minimum-image displacements).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "coupling/geometry/vec.hpp"

namespace isph {

/// std::round without the call: the call, even on a path never taken, made every pair loop keep its
/// sums on the stack (all vector registers are the callee's to clobber).
inline double round_half_away(double t) {
  if (!(std::abs(t) < 0x1p52)) return t;  // an integer already, or not finite
  const double n = static_cast<double>(static_cast<std::int64_t>(t));  // towards zero
  const double f = t - n;                                                // exact
  return std::copysign(f >= 0.5 ? n + 1.0 : (f <= -0.5 ? n - 1.0 : n), t);
}

template <int dim>
class CellGrid {
 public:
  CellGrid(const Box<dim> &domain, double cell_size, const std::array<bool, dim> &periodic)
      : origin_(domain.min), periodic_(periodic), period_(domain.extent()) {
    for (int d = 0; d < dim; ++d) {
      cells_[d] = std::max(1L, static_cast<long>(std::floor(period_[d] / cell_size)));
      if (periodic_[d] && cells_[d] < 3)  // validated with the case (domain.max)
        throw std::logic_error("a periodic direction must be at least three search radii long");
      cell_size_[d] = period_[d] / static_cast<double>(cells_[d]);
    }
    // Morton codes of indices below 2^bits fill [0, 2^(bits·dim)).
    long largest = 0;
    for (int d = 0; d < dim; ++d) largest = std::max(largest, cells_[d] - 1);
    int bits = 0;
    while ((1L << bits) <= largest) ++bits;
    max_key_ = std::uint64_t(1) << (bits * dim);
  }

  const std::array<long, dim> &cells() const { return cells_; }
  double cell_size(int d) const { return cell_size_[d]; }
  double origin(int d) const { return origin_[d]; }
  bool periodic(int d) const { return periodic_[d]; }
  bool any_periodic() const { return std::find(periodic_.begin(), periodic_.end(), true) != periodic_.end(); }
  /// True if a ball of this radius around any point of a cell lies in the 3^D cells around it.
  bool within_one_cell(double radius) const {
    for (int d = 0; d < dim; ++d)
      if (radius > cell_size_[d]) return false;
    return true;
  }
  /// Number of distinct keys (keys are in [0, key_count)).
  std::uint64_t key_count() const { return max_key_; }

  /// Cell indices of a point, clamped into the grid: moving particles are kept inside the domain by
  /// the state check after every step (diagnostics/state_check.hpp).
  std::array<long, dim> cell_of(const Vec<dim> &x) const {
    std::array<long, dim> c;
    for (int d = 0; d < dim; ++d) {
      long i = static_cast<long>(std::floor((x[d] - origin_[d]) / cell_size_[d]));
      if (periodic_[d]) i = ((i % cells_[d]) + cells_[d]) % cells_[d];
      c[d] = std::clamp(i, 0L, cells_[d] - 1);
    }
    return c;
  }

  std::uint64_t key_of_cell(const std::array<long, dim> &c) const {
    if constexpr (dim == 2)
      return spread_by_one(static_cast<std::uint64_t>(c[0])) | (spread_by_one(static_cast<std::uint64_t>(c[1])) << 1);
    else
      return spread_by_two(static_cast<std::uint64_t>(c[0])) | (spread_by_two(static_cast<std::uint64_t>(c[1])) << 1) |
             (spread_by_two(static_cast<std::uint64_t>(c[2])) << 2);
  }

  std::uint64_t key(const Vec<dim> &x) const { return key_of_cell(cell_of(x)); }

  /// x_j − x_i, wrapped to the nearest periodic image.
  Vec<dim> displacement(const Vec<dim> &xi, const Vec<dim> &xj) const {
    Vec<dim> r = xj - xi;
    for (int d = 0; d < dim; ++d)
      if (periodic_[d]) r[d] -= period_[d] * round_half_away(r[d] / period_[d]);
    return r;
  }

  /// Maps a point back into the periodic box.
  Vec<dim> wrap(Vec<dim> x) const {
    for (int d = 0; d < dim; ++d)
      if (periodic_[d]) x[d] = origin_[d] + std::fmod(std::fmod(x[d] - origin_[d], period_[d]) + period_[d], period_[d]);
    return x;
  }

 private:
  /// Bit i of x moved to bit 2i (x < 2^32): the 2-D Morton interleave.
  static std::uint64_t spread_by_one(std::uint64_t x) {
    x &= 0xffffffffULL;
    x = (x | (x << 16)) & 0x0000ffff0000ffffULL;
    x = (x | (x << 8)) & 0x00ff00ff00ff00ffULL;
    x = (x | (x << 4)) & 0x0f0f0f0f0f0f0f0fULL;
    x = (x | (x << 2)) & 0x3333333333333333ULL;
    x = (x | (x << 1)) & 0x5555555555555555ULL;
    return x;
  }
  /// Bit i of x moved to bit 3i (x < 2^21): the 3-D Morton interleave.
  static std::uint64_t spread_by_two(std::uint64_t x) {
    x &= 0x1fffffULL;
    x = (x | (x << 32)) & 0x1f00000000ffffULL;
    x = (x | (x << 16)) & 0x1f0000ff0000ffULL;
    x = (x | (x << 8)) & 0x100f00f00f00f00fULL;
    x = (x | (x << 4)) & 0x10c30c30c30c30c3ULL;
    x = (x | (x << 2)) & 0x1249249249249249ULL;
    return x;
  }

  Vec<dim> origin_;
  std::array<bool, dim> periodic_;
  Vec<dim> period_;
  std::array<long, dim> cells_;
  Vec<dim> cell_size_;
  std::uint64_t max_key_;
};

}  // namespace isph
