#include "isph/kernel/lattice_sums.hpp"

#include <cmath>

namespace isph {

double LatticeSums::hl_calibration() const {
  // Σ V f |r|² = D · hl_x2 on a lattice (each axis contributes hl_x2).
  return 2.0 / hl_x2;
}

template <int dim>
LatticeSums lattice_sums(const WendlandQuintic<dim> &kernel, double d) {
  const long reach = static_cast<long>(std::ceil(kernel.support() / d)) + 1;
  const double volume = std::pow(d, dim);
  LatticeSums s{0, 0, 0, 0, 0};
  auto add = [&](double x, double r2) {
    const double r = std::sqrt(r2);
    s.shepard += volume * kernel.W(r);
    if (r == 0.0 || r >= kernel.support()) return;
    s.gc_diagonal += volume * kernel.F(r) * x * x / r;
    s.hl_x2 += volume * kernel.hl_factor(r) * x * x;
    s.morris_x2 += volume * 2.0 * kernel.F_over_r(r) * x * x;
    s.neighbours += 1.0;
  };
  if constexpr (dim == 2) {
    for (long i = -reach; i <= reach; ++i)
      for (long j = -reach; j <= reach; ++j) add(i * d, (i * i + j * j) * d * d);
  } else {
    for (long i = -reach; i <= reach; ++i)
      for (long j = -reach; j <= reach; ++j)
        for (long k = -reach; k <= reach; ++k) add(i * d, (i * i + j * j + k * k) * d * d);
  }
  return s;
}

template LatticeSums lattice_sums<2>(const WendlandQuintic<2> &, double);
template LatticeSums lattice_sums<3>(const WendlandQuintic<3> &, double);

}  // namespace isph
