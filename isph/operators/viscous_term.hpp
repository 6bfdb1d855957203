#pragma once
// The pair term of the predictor's viscous sum (formulation §10.2; projection/predictor.hpp):
//
//     Σ_j V_j 2 φ̄_ij (F/r)_ij (u_j − u_i),   φ̄_ij = (φ_i + φ_j)/(2 φ_i) between fluid particles in
//     the φ-weighted form, 1 in the plain form and for walls (which show their ghost velocity).
//
// The kernel-sum pass of state k forms the sum (operators/kernel_sums.hpp).
#include "coupling/geometry/vec.hpp"

namespace isph {

template <int dim>
inline Vec<dim> viscous_term(double Vj, double mean_phi, double F_over_r, const Vec<dim> &uij) {
  return (Vj * 2.0 * mean_phi * F_over_r) * uij;
}

}  // namespace isph
