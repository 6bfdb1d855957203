#pragma once
// The neighbour list: built from the cell grid by a counting sort of the particles by cell key,
// stored in CSR form (offsets + indices) and reused by every pair loop of a step. The search radius
// is the kernel support plus a skin, so the list stays valid until some particle has moved half the
// skin (Verlet list); pair loops skip pairs beyond the support through the kernel itself. Between
// builds, `refresh` renews only the lists near particles that moved that far (docs/performance.md,
// "Partial refreshes of the lists").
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
  /// only those with `candidate[j]` if a candidate mask is given. The positions are those the
  /// displacements are measured from until the next build.
  void build(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position, const std::vector<std::uint8_t> &wanted,
             double radius, const std::vector<std::uint8_t> *candidate = nullptr);

  /// Lists anew, at the current positions and within `radius`, the particles with `wanted[i]` that
  /// are `moved` or within `reach` of a moved candidate; the other lists are kept. The particles are
  /// those of the last build, whose positions stay the reference of the displacements. Changes
  /// nothing and returns false if more than `at_most` lists would be renewed.
  bool refresh(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position, const std::vector<std::uint8_t> &wanted,
               double radius, const std::vector<std::uint8_t> *candidate, const std::vector<std::uint8_t> &moved,
               double reach, std::size_t at_most);

  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t pairs() const { return indices_.size(); }
  const std::uint32_t *begin(std::size_t i) const { return indices_.data() + offsets_[i]; }
  const std::uint32_t *end(std::size_t i) const { return indices_.data() + offsets_[i + 1]; }
  std::size_t count(std::size_t i) const { return offsets_[i + 1] - offsets_[i]; }

  /// Sets moved[i] (never clears it) for every particle at least `limit` from its position at the
  /// build; returns how many are set. `moved` has one entry per particle.
  std::size_t mark_moved(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position, double limit,
                         std::vector<std::uint8_t> &moved) const;

 private:
  /// Writes each block's lists to its buffer — `renew(i)` says whose are searched anew, the others
  /// are copied — then joins the blocks in order.
  template <typename Renew>
  void assemble(const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position, const std::vector<std::uint8_t> &wanted,
                double radius, bool keep_blocks, Renew &&renew);

  /// The candidates of one search, ids and positions side by side (a thread's); with a
  /// radius within one cell, kept while the searches come from the same cell.
  struct alignas(64) Candidates {  // a cache line each: the threads write their headers at every candidate
    std::vector<std::uint32_t> id;
    std::vector<Vec<dim>> x;
    std::array<long, dim> cell{};
    bool valid = false;
    void gather(const CellIndex<dim> &cells, const CellGrid<dim> &grid, const std::vector<Vec<dim>> &position,
                const Vec<dim> &x, double radius, bool within_one_cell);
  };

  std::vector<std::uint64_t> offsets_, old_offsets_;
  std::vector<std::uint32_t> indices_, old_indices_;
  std::vector<Vec<dim>> built_at_;
  std::vector<std::uint8_t> renew_;
  CellIndex<dim> cells_;  ///< the candidates only; kept between builds (no reallocation, no page faults per step)
  std::vector<Candidates> candidates_;  ///< one per thread, kept too
  std::vector<std::vector<std::uint32_t>> block_lists_;  ///< each block's lists during a build, kept too
};

}  // namespace isph
