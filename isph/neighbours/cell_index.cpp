#include "isph/neighbours/cell_index.hpp"

namespace isph {

template <int dim>
void CellIndex<dim>::build(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
                           const std::vector<std::uint8_t> *member) {
  const std::size_t n = position.size();
  const std::uint64_t keys = grid.key_count(), buckets = member ? 2 * keys : keys;
  key_.resize(n);
  cell_.resize(n);
#pragma omp parallel for schedule(static, particle_chunk) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = grid.cell_of(position[i]);
    key_[i] = grid.key_of_cell(cell_[i]) + (member && !(*member)[i] ? keys : 0);
  }
  cell_begin_.assign(buckets + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_begin_[key_[i] + 1];
  for (std::size_t k = 0; k < buckets; ++k) cell_begin_[k + 1] += cell_begin_[k];
  order_.resize(n);
  fill_.assign(cell_begin_.begin(), cell_begin_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill_[key_[i]]++] = static_cast<std::uint32_t>(i);
}

template class CellIndex<2>;
template class CellIndex<3>;

}  // namespace isph
