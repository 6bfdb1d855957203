#pragma once
// Particles bucketed by the cell grid: a stable counting sort of the particles by cell key, so the
// particles of one cell are a contiguous range of `order()`. The neighbour list is built from it,
// and probes use one built at the current positions to find the particles near a point.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "isph/neighbours/cell_grid.hpp"

namespace isph {

/// Particle loops run in parallel only above this size: below it the fork/join of an OpenMP
/// region costs more than the loop (and much more when a core is shared).
constexpr std::size_t parallel_threshold = 4096;
/// The chunk a per-particle loop over n particles hands to whichever thread is free
/// (schedule(dynamic, particle_chunk(n))): the work per particle is far from uniform along the
/// arrays (the skeleton, which no loop works on, sits at their end after a re-sort). A sixteenth
/// of the arrays, within 256–2048: long enough that a thread reads its neighbours from its own
/// cache (chunks of 256 handed out in turn did not), short enough that the particles the loops
/// work on still make several chunks a thread (docs/performance.md, "Stop 32"). Each such loop
/// writes per-particle results, a maximum, or marks that only go from 0 to 1 (the lists' refresh),
/// so which thread takes a chunk changes no result.
inline int particle_chunk(std::size_t n) { return static_cast<int>(std::clamp<std::size_t>(n / 16, 256, 2048)); }

template <int dim>
class CellIndex {
 public:
  /// With `member`, only the particles it marks are found by the queries; the others follow them in
  /// `order()` (by cell key too), so a re-sort groups them at the end and no query steps over them —
  /// or, without `others_follow`, are left out of `order()` (an index for queries only).
  void build(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
             const std::vector<std::uint8_t> *member = nullptr, bool others_follow = true);

  /// The particle order by cell key (stable): the permutation a physical re-sort applies.
  const std::vector<std::uint32_t> &order() const { return order_; }
  /// Calls f(j) for every particle j in the cell with the given indices (none if outside a
  /// non-periodic grid; wrapped in periodic directions), in ascending position of `order()`.
  template <typename F>
  void for_each_in_cell(const CellGrid<dim> &grid, std::array<long, dim> c, F &&f) const {
    if (into_grid(grid, c)) for_each_in_key(grid.key_of_cell(c), f);
  }
  /// Calls f(j) for every particle in the cells that overlap the box x ± radius (each cell once, also
  /// where a periodic direction has fewer cells than the box spans): a superset of the particles
  /// within `radius` of x, whatever the radius against the cell size. The cells come in ascending
  /// key order (up to 64 of them), so after a re-sort by key the particles come nearly in ascending
  /// index.
  template <typename F>
  void for_each_within(const CellGrid<dim> &grid, const Vec<dim> &x, double radius, F &&f) const {
    std::array<long, dim> lo, count, c;
    const std::array<long, dim> centre = grid.cell_of(x);
    long cells = 1;
    const bool within_one_cell = grid.within_one_cell(radius);  // then the 3^D cells around x's own
    for (int d = 0; d < dim && within_one_cell; ++d) {
      lo[d] = centre[d] - 1;
      count[d] = grid.periodic(d) ? std::min(3L, grid.cells()[d]) : 3;
      cells *= count[d];
    }
    for (int d = 0; d < dim && !within_one_cell; ++d) {
      // from the cell of x, as many cells either way as the radius reaches past its faces
      double offset = x[d] - grid.origin(d) - static_cast<double>(centre[d]) * grid.cell_size(d);
      if (grid.periodic(d) && (offset < 0.0 || offset > grid.cell_size(d)))  // x is an image of the box's point
        offset = grid.wrap(x)[d] - grid.origin(d) - static_cast<double>(centre[d]) * grid.cell_size(d);
      const long below = static_cast<long>(std::ceil((radius - offset) / grid.cell_size(d)));
      const long above = static_cast<long>(std::ceil((radius - (grid.cell_size(d) - offset)) / grid.cell_size(d)));
      lo[d] = centre[d] - std::max(0L, below);
      count[d] = std::max(0L, below) + std::max(0L, above) + 1;
      if (grid.periodic(d)) count[d] = std::min(count[d], grid.cells()[d]);
      cells *= count[d];
    }
    constexpr long most = 64;
    std::array<std::uint64_t, most> keys;
    int listed = 0;
    auto visit = [&](std::array<long, dim> cell) {
      if (!into_grid(grid, cell)) return;
      if (cells > most) return for_each_in_key(grid.key_of_cell(cell), f);
      const std::uint64_t k = grid.key_of_cell(cell);
      int m = listed++;
      for (; m > 0 && keys[m - 1] > k; --m) keys[m] = keys[m - 1];
      keys[m] = k;
    };
    if constexpr (dim == 2) {
      for (c[1] = lo[1]; c[1] < lo[1] + count[1]; ++c[1])
        for (c[0] = lo[0]; c[0] < lo[0] + count[0]; ++c[0]) visit(c);
    } else {
      for (c[2] = lo[2]; c[2] < lo[2] + count[2]; ++c[2])
        for (c[1] = lo[1]; c[1] < lo[1] + count[1]; ++c[1])
          for (c[0] = lo[0]; c[0] < lo[0] + count[0]; ++c[0]) visit(c);
    }
    for (int m = 0; m < listed; ++m) for_each_in_key(keys[m], f);
  }
  /// Calls f(j) for every particle in the 3^D cells around the cell of x: with cells at least the
  /// kernel support wide, a superset of the particles within the support of x.
  template <typename F>
  void for_each_near(const CellGrid<dim> &grid, const Vec<dim> &x, F &&f) const {
    const std::array<long, dim> centre = grid.cell_of(x);
    std::array<long, dim> c;
    for (int k = 0; k < (dim == 2 ? 9 : 27); ++k) {
      for (int d = 0, rest = k; d < dim; ++d, rest /= 3) c[d] = centre[d] + rest % 3 - 1;
      for_each_in_cell(grid, c, f);
    }
  }

 private:
  /// Wraps c in periodic directions; false if it lies outside the grid in another.
  static bool into_grid(const CellGrid<dim> &grid, std::array<long, dim> &c) {
    for (int d = 0; d < dim; ++d) {
      if (grid.periodic(d))
        c[d] = ((c[d] % grid.cells()[d]) + grid.cells()[d]) % grid.cells()[d];
      else if (c[d] < 0 || c[d] >= grid.cells()[d])
        return false;
    }
    return true;
  }
  template <typename F>
  void for_each_in_key(std::uint64_t k, F &&f) const {
    for (std::uint32_t s = cell_begin_[k]; s < cell_begin_[k + 1]; ++s) f(order_[s]);
  }

  std::vector<std::uint64_t> key_;
  std::vector<std::uint32_t> cell_begin_;  ///< per key (and one past the last), into order()
  std::vector<std::uint32_t> order_;
};

}  // namespace isph
