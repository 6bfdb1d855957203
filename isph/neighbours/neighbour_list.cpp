#include "isph/neighbours/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isph {

namespace {

/// Offsets of the 3^dim neighbouring cells.
template <int dim>
std::vector<std::array<long, dim>> stencil() {
  std::vector<std::array<long, dim>> s;
  if constexpr (dim == 2) {
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx) s.push_back({dx, dy});
  } else {
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) s.push_back({dx, dy, dz});
  }
  return s;
}

}  // namespace

template <int dim>
void NeighbourList<dim>::build(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
                               const std::vector<std::uint8_t> &wanted, double radius,
                               const std::vector<std::uint8_t> *candidate) {
  const std::size_t n = position.size();
  cells_.build(grid, position, candidate);  // the cells hold the candidates only
  const auto cells_around = stencil<dim>();
  const double r2 = radius * radius;
  auto visit = [&](std::size_t i, auto &&emit) {
    for (const auto &offset : cells_around) {
      std::array<long, dim> c = cells_.cell(i);
      for (int d = 0; d < dim; ++d) c[d] += offset[d];
      cells_.for_each_in_cell(grid, c, [&](std::uint32_t j) {
        if (j == i) return;
        if (grid.displacement(position[i], position[j]).squaredNorm() < r2) emit(j);
      });
    }
  };

  // One distance pass: each block of particles collects its lists in its own buffer (kept between
  // builds), then the blocks are copied in order to the prefix-summed offsets. Counting first and
  // filling in a second pass measured every distance twice.
  constexpr std::size_t block = 256;
  const std::size_t blocks = (n + block - 1) / block;
  if (block_lists_.size() < blocks) block_lists_.resize(blocks);
  offsets_.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 1) if (n >= parallel_threshold)
  for (std::size_t b = 0; b < blocks; ++b) {
    std::vector<std::uint32_t> list;  // a local header: the blocks' headers share cache lines
    list.swap(block_lists_[b]);
    list.clear();
    for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i) {
      if (!wanted[i]) continue;
      const std::size_t first = list.size();
      visit(i, [&](std::uint32_t j) { list.push_back(j); });
      // Ascending j: pair sums then do not depend on when the list was built (pairs beyond the
      // support add nothing), which keeps restarts bit-identical.
      std::sort(list.begin() + static_cast<std::ptrdiff_t>(first), list.end());
      offsets_[i + 1] = list.size() - first;
    }
    block_lists_[b].swap(list);
  }
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  indices_.resize(offsets_[n]);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t b = 0; b < blocks; ++b)
    std::copy(block_lists_[b].begin(), block_lists_[b].end(), indices_.begin() + static_cast<std::ptrdiff_t>(offsets_[b * block]));
  built_at_ = position;
}

template <int dim>
double NeighbourList<dim>::max_displacement(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position) const {
  if (built_at_.size() != position.size()) return std::numeric_limits<double>::infinity();
  double m2 = 0.0;
#pragma omp parallel for reduction(max : m2) schedule(static) if (position.size() >= parallel_threshold)
  for (std::size_t i = 0; i < position.size(); ++i)
    m2 = std::max(m2, grid.displacement(built_at_[i], position[i]).squaredNorm());
  return std::sqrt(m2);
}

template class NeighbourList<2>;
template class NeighbourList<3>;

}  // namespace isph
