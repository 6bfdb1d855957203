#include "isph/neighbours/cell_index.hpp"

namespace isph {

template <int dim>
void CellIndex<dim>::build(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
                           const std::vector<std::uint8_t> *member, bool others_follow) {
  const std::size_t n = position.size();
  const std::uint64_t keys = grid.key_count(), buckets = member && others_follow ? 2 * keys : keys;
  constexpr std::uint64_t left_out = ~std::uint64_t(0);
  key_.resize(n);
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    const bool in = !member || (*member)[i];
    key_[i] = in ? grid.key(position[i]) : others_follow ? grid.key(position[i]) + keys : left_out;
  }
  cell_begin_.assign(buckets + 1, 0);
  std::size_t listed = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (key_[i] != left_out) ++cell_begin_[key_[i] + 1], ++listed;
  for (std::size_t k = 0; k < buckets; ++k) cell_begin_[k + 1] += cell_begin_[k];
  order_.resize(listed);
  fill_.assign(cell_begin_.begin(), cell_begin_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    if (key_[i] != left_out) order_[fill_[key_[i]]++] = static_cast<std::uint32_t>(i);
}

template class CellIndex<2>;
template class CellIndex<3>;

}  // namespace isph
