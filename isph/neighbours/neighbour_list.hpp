#pragma once
// The neighbour list: built from the cell grid by a counting sort of the particles by cell key,
// stored in CSR form (offsets + indices) and reused by every pair loop of a step. The search radius
// is the kernel support plus a skin, so the list stays valid until some particle has moved half the
// skin (Verlet list); pair loops skip pairs beyond the support through the kernel itself.
//
// Neighbours of i are listed in ascending index order, whatever the thread count and whenever the
// list was built, so every pair sum is reproducible bit for bit.
#include <cstdint>
#include <vector>

#include "isph/neighbours/cell_index.hpp"

namespace isph {

template <int dim>
class NeighbourList {
 public:
  /// Lists, for every particle with `wanted[i]`, all particles within `radius` (self excluded) —
  /// only those with `candidate[j]` if a candidate mask is given.
  void build(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position, const std::vector<std::uint8_t> &wanted,
             double radius, const std::vector<std::uint8_t> *candidate = nullptr);

  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t pairs() const { return indices_.size(); }
  const std::uint32_t *begin(std::size_t i) const { return indices_.data() + offsets_[i]; }
  const std::uint32_t *end(std::size_t i) const { return indices_.data() + offsets_[i + 1]; }
  std::size_t count(std::size_t i) const { return offsets_[i + 1] - offsets_[i]; }

  /// The particle order by cell key (stable), the candidates first: the permutation a physical
  /// re-sort applies (it moves particles that are no one's neighbour, the skeleton, to the end).
  const std::vector<std::uint32_t> &cell_order() const { return cells_.order(); }

  /// Largest displacement since the build, for the skin test.
  double max_displacement(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position) const;

 private:
  std::vector<std::uint64_t> offsets_;
  std::vector<std::uint32_t> indices_;
  std::vector<Vec<dim>> built_at_;
  CellIndex<dim> cells_;  ///< kept between builds (no reallocation, no page faults per step)
  std::vector<std::vector<std::uint32_t>> block_lists_;  ///< each block's lists during a build, kept too
};

}  // namespace isph
