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
  // A counting sort with one array of the keys' size: the counts, summed up to each cell's end,
  // are counted down again as the cell's particles are placed from the last, which leaves each
  // cell's begin (the next cell's begin is this one's end) and the same stable order.
  cell_begin_.assign(buckets + 1, 0);
  std::uint32_t listed = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (key_[i] != left_out) ++cell_begin_[key_[i]], ++listed;
  for (std::size_t k = 1; k < buckets; ++k) cell_begin_[k] += cell_begin_[k - 1];
  cell_begin_[buckets] = listed;
  order_.resize(listed);
  for (std::size_t i = n; i-- > 0;)
    if (key_[i] != left_out) order_[--cell_begin_[key_[i]]] = static_cast<std::uint32_t>(i);
}

template class CellIndex<2>;
template class CellIndex<3>;

}  // namespace isph
