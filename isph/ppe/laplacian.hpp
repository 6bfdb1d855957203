#pragma once
// The PPE Laplacian ⟨∇²p⟩_i = Σ_j c_ij (p_j − p_i) with one pair coefficient c_ij = V_j · g(r_ij):
//
//   Morris, Fox & Zhu (1997) / Brookshaw (formulation §9.2.4), the default: g = 2F/r;
//   HL (Khayyer & Gotoh 2010, schemes/khayyer_gotoh_2010_hl.cpp): g = C_HL f, f = W'' + (D − 3) W'/r.
#include "isph/kernel/wendland.hpp"

namespace isph {

template <int dim>
class LaplacianCoefficient {
 public:
  static LaplacianCoefficient morris(const WendlandQuintic<dim> &kernel) { return {kernel, false, 0.0}; }
  static LaplacianCoefficient higher_order(const WendlandQuintic<dim> &kernel, double c_hl) { return {kernel, true, c_hl}; }

  /// c_ij / V_j at pair distance r.
  double operator()(double r) const {
    return higher_order_ ? factor_ * kernel_.hl_factor(r) : 2.0 * kernel_.F_over_r(r);
  }

 private:
  LaplacianCoefficient(const WendlandQuintic<dim> &kernel, bool higher_order, double factor)
      : kernel_(kernel), higher_order_(higher_order), factor_(factor) {}

  WendlandQuintic<dim> kernel_;
  bool higher_order_;
  double factor_;
};

}  // namespace isph
