#pragma once
// Sums over a perfect square (cubic) lattice of spacing d with volumes d^D, self included
// (formulation §6.4): the reference values ECS, free-surface detection and the HL calibration
// compare particle sums against.
#include "isph/kernel/wendland.hpp"

namespace isph {

struct LatticeSums {
  double shepard;      ///< Γ = Σ V W
  double gc_diagonal;  ///< B_xx = Σ V F r e_x²
  double hl_x2;        ///< Σ V f (x_j² − x_i²) at x_i = 0: the uncorrected HL Laplacian of x² (exact 2)
  double morris_x2;    ///< Σ V (2F/r) x_j²: the Morris Laplacian of x² (exact 2)
  double neighbours;   ///< lattice points within the support, self excluded
  /// C_HL calibrated so that the HL Laplacian of |x|² is exactly 2D (formulation §9.2.2).
  double hl_calibration() const;
};

template <int dim>
LatticeSums lattice_sums(const WendlandQuintic<dim> &kernel, double spacing);

}  // namespace isph
