#include "isph/neighbours/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>
#include <stdexcept>

#include "isph/neighbours/nearly_sorted.hpp"

namespace isph {

namespace {
/// A list with more descents than this is sorted by std::sort (the PPE rows' bound).
constexpr int max_descents_for_insertion = 8;
}  // namespace

template <int dim>
void NeighbourList<dim>::Candidates::gather(const CellIndex<dim> &cells, const CellGrid<dim> &grid,
                                            const std::vector<Vec<dim>> &position, const Vec<dim> &x, double radius,
                                            bool within_one_cell) {
  if (within_one_cell) {
    const std::array<long, dim> c = grid.cell_of(x);
    if (valid && c == cell) return;
    cell = c;
    valid = true;
  }
  id.clear();
  this->x.clear();
  cells.for_each_within(grid, x, radius, [&](std::uint32_t j) {
    id.push_back(j);
    this->x.push_back(position[j]);
  });
}

template <int dim>
void NeighbourList<dim>::build(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
                               const std::vector<std::uint8_t> &wanted, double radius,
                               const std::vector<std::uint8_t> *candidate) {
  cells_.build(grid, position, candidate, false);
  assemble(grid, position, wanted, radius, false, [](std::size_t) { return true; });
  built_at_ = position;
}

template <int dim>
bool NeighbourList<dim>::refresh(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
                                 const std::vector<std::uint8_t> &wanted, double radius,
                                 const std::vector<std::uint8_t> *candidate, const std::vector<std::uint8_t> &moved,
                                 double reach, std::size_t at_most) {
  const std::size_t n = position.size();
  if (built_at_.size() != n) throw std::logic_error("NeighbourList::refresh: the particles changed since the build");
  renew_.assign(moved.begin(), moved.end());
  std::size_t renewed = 0;
  for (std::size_t i = 0; i < n; ++i) renewed += wanted[i] && renew_[i];
  if (renewed > at_most) return false;
  cells_.build(grid, position, candidate, false);
  const double reach2 = reach * reach;
  // The marks only ever go from 0 to 1, so racing threads agree (relaxed atomics); the count of
  // renewed lists only grows, so stopping once it passes `at_most` decides as the whole count would.
  bool too_many = false;
  if (reach > 0.0) {
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
    for (std::size_t j = 0; j < n; ++j) {
      if (!moved[j] || (candidate && !(*candidate)[j]) || __atomic_load_n(&too_many, __ATOMIC_RELAXED)) continue;
      cells_.for_each_within(grid, position[j], reach, [&](std::uint32_t k) {
        if (!wanted[k] || grid.displacement(position[j], position[k]).squaredNorm() >= reach2) return;
        if (!__atomic_exchange_n(&renew_[k], 1, __ATOMIC_RELAXED) && __atomic_add_fetch(&renewed, 1, __ATOMIC_RELAXED) > at_most)
          __atomic_store_n(&too_many, true, __ATOMIC_RELAXED);
      });
    }
  }
  if (too_many || renewed > at_most) return false;
  assemble(grid, position, wanted, radius, true, [&](std::size_t i) { return renew_[i] != 0; });
  return true;
}

template <int dim>
template <typename Renew>
void NeighbourList<dim>::assemble(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
                                  const std::vector<std::uint8_t> &wanted, double radius, bool keep_blocks,
                                  Renew &&renew) {
  const std::size_t n = position.size();
  const double r2 = radius * radius;
  // One distance pass: each block of particles collects its lists in its own buffer (kept between
  // builds), then the blocks are copied in order to the prefix-summed offsets. Counting first and
  // filling in a second pass measured every distance twice. With `keep_blocks` (the same particles
  // as the last build) a block with no list to renew keeps its buffer as it is.
  constexpr std::size_t block = 256;
  const std::size_t blocks = (n + block - 1) / block;
  if (block_lists_.size() < blocks) block_lists_.resize(blocks);
  offsets_.swap(old_offsets_);  // the kept lists are read from the old arrays
  indices_.swap(old_indices_);
  offsets_.assign(n + 1, 0);
  // Where the radius is within one cell (a full build), the cells searched are those around the
  // particle's own, so consecutive particles of one cell share the gathered candidates.
  const bool within_one_cell = grid.within_one_cell(radius), periodic = grid.any_periodic();
  if (candidates_.size() < static_cast<std::size_t>(omp_get_max_threads())) candidates_.resize(omp_get_max_threads());
  for (auto &c : candidates_) c.valid = false;
#pragma omp parallel if (n >= parallel_threshold)
  {
    Candidates &candidates = candidates_[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 1)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first_i = b * block, last_i = std::min(n, (b + 1) * block);
      bool any = !keep_blocks;
      for (std::size_t i = first_i; i < last_i && !any; ++i) any = wanted[i] && renew(i);
      if (!any) {
        for (std::size_t i = first_i; i < last_i; ++i) offsets_[i + 1] = old_offsets_[i + 1] - old_offsets_[i];
        continue;
      }
      std::vector<std::uint32_t> list;  // a local header: the blocks' headers share cache lines
      list.swap(block_lists_[b]);
      list.clear();
      for (std::size_t i = first_i; i < last_i; ++i) {
        if (!wanted[i]) continue;
        const std::size_t first = list.size();
        if (renew(i)) {
          candidates.gather(cells_, grid, position, position[i], radius, within_one_cell);
          // Every candidate is written and the end advanced only for those within the radius: the
          // test is then no branch, which a third of the candidates passing would mispredict.
          const Vec<dim> xi = position[i];
          const std::size_t m = candidates.id.size();
          list.resize(first + m);
          std::uint32_t *out = list.data() + first;
          std::size_t kept = 0;
          const std::uint32_t *id = candidates.id.data();
          const Vec<dim> *xc = candidates.x.data();
          auto keep_within = [&](auto &&displacement) {
            for (std::size_t c = 0; c < m; ++c) {
              out[kept] = id[c];
              kept += (id[c] != i) & (displacement(xc[c]).squaredNorm() < r2);
            }
          };
          // Without the minimum image's code where nothing is periodic: the tighter loop.
          if (periodic)
            keep_within([&](const Vec<dim> &xj) { return grid.displacement(xi, xj); });
          else
            keep_within([&](const Vec<dim> &xj) -> Vec<dim> { return xj - xi; });
          list.resize(first + kept);
          // Ascending j: pair sums then do not depend on when the list was built (pairs beyond the
          // support add nothing), which keeps restarts bit-identical. The cells came in key order,
          // so the list is out of order only where particles changed cells since the last re-sort.
          sort_nearly_sorted(list.begin() + static_cast<std::ptrdiff_t>(first), list.end(), max_descents_for_insertion);
        } else {
          list.insert(list.end(), old_indices_.begin() + static_cast<std::ptrdiff_t>(old_offsets_[i]),
                      old_indices_.begin() + static_cast<std::ptrdiff_t>(old_offsets_[i + 1]));
        }
        offsets_[i + 1] = list.size() - first;
      }
      block_lists_[b].swap(list);
    }
  }
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  indices_.resize(offsets_[n]);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t b = 0; b < blocks; ++b)
    std::copy(block_lists_[b].begin(), block_lists_[b].end(), indices_.begin() + static_cast<std::ptrdiff_t>(offsets_[b * block]));
}

template <int dim>
std::size_t NeighbourList<dim>::mark_moved(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
                                           double limit, std::vector<std::uint8_t> &moved) const {
  const std::size_t n = position.size();
  const double limit2 = limit * limit;
  std::size_t count = 0;
#pragma omp parallel for reduction(+ : count) schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!moved[i] && grid.displacement(built_at_[i], position[i]).squaredNorm() >= limit2) moved[i] = 1;
    count += moved[i];
  }
  return count;
}

template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace isph
