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

  // Two passes: count, then fill at the prefix-summed offsets.
  offsets_.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!wanted[i]) continue;
    std::uint64_t c = 0;
    visit(i, [&](std::uint32_t) { ++c; });
    offsets_[i + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  indices_.resize(offsets_[n]);
#pragma omp parallel for schedule(dynamic, 256) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!wanted[i]) continue;
    std::uint64_t at = offsets_[i];
    visit(i, [&](std::uint32_t j) { indices_[at++] = j; });
    // Ascending j: pair sums then do not depend on when the list was built (pairs beyond the
    // support add nothing), which keeps restarts bit-identical.
    std::sort(indices_.begin() + offsets_[i], indices_.begin() + offsets_[i + 1]);
  }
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
