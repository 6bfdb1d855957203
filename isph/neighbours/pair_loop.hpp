#pragma once
// The one way pair sums are written: over the neighbour list of i, minimum-image displacement
// r_ij = x_j − x_i (formulation §1.1), pairs beyond the kernel support skipped.
#include <cmath>

#include "isph/neighbours/neighbour_list.hpp"

namespace isph {

template <int dim, typename F>
inline void for_each_pair(std::size_t i, const NeighbourList<dim> &list, const CellGrid<dim> &grid,
                          const std::vector<Vec<dim>> &x, double support, F &&f) {
  const double s2 = support * support;
  const Vec<dim> *positions = x.data();
  const Vec<dim> xi = positions[i];
  for (const std::uint32_t *p = list.begin(i), *end = list.end(i); p != end; ++p) {
    const std::uint32_t j = *p;
    const Vec<dim> r = grid.displacement(xi, positions[j]);
    const double d2 = r.squaredNorm();
    if (d2 >= s2) continue;
    f(j, r, std::sqrt(d2));
  }
}

}  // namespace isph
