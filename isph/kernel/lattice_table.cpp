#include "isph/kernel/lattice_table.hpp"

#include <algorithm>
#include <cmath>

#include "isph/kernel/lattice_sums.hpp"

namespace isph {

template <int dim>
LatticeTable::LatticeTable(const WendlandQuintic<dim> &kernel, double d0, double phi_floor,
                           const std::vector<double> &porosities, bool volume_variation) {
  std::vector<double> nodes;
  for (int k = 0; k <= intervals; ++k) nodes.push_back(phi_floor + (1.0 - phi_floor) * k / double(intervals));
  nodes.insert(nodes.end(), porosities.begin(), porosities.end());
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  for (double phi : nodes) {
    const double spacing = volume_variation ? d0 * std::pow(phi, -1.0 / dim) : d0;
    const LatticeSums local = lattice_sums(kernel, spacing);
    phi_.push_back(phi);
    shepard_.push_back(local.shepard);
    neighbours_.push_back(local.neighbours);
  }
}

double LatticeTable::lookup(const std::vector<double> &values, double phi) const {
  if (phi <= phi_.front()) return values.front();
  if (phi >= phi_.back()) return values.back();
  const std::size_t k = std::upper_bound(phi_.begin(), phi_.end(), phi) - phi_.begin();
  const double t = (phi - phi_[k - 1]) / (phi_[k] - phi_[k - 1]);
  return (1.0 - t) * values[k - 1] + t * values[k];
}

template LatticeTable::LatticeTable(const WendlandQuintic<2> &, double, double, const std::vector<double> &, bool);
template LatticeTable::LatticeTable(const WendlandQuintic<3> &, double, double, const std::vector<double> &, bool);

}  // namespace isph
