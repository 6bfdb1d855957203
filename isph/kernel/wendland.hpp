#pragma once
// The quintic Wendland kernel (C², no pairing instability), support radius 2h
// (formulation §6; form as in pypr/pysph `WendlandQuintic`):
//
//     W(q) = α_D (1 − q/2)⁴ (2q + 1),  q = r/h ∈ [0, 2],  α_2 = 7/(4π h²),  α_3 = 21/(16π h³).
//
// Every pair loop needs the same few functions of r, all polynomial in q (no pow, no division
// by r): W, F = −dW/dr ≥ 0 (so ∇_i W_ij = F e_ij, formulation §1.1), F/r (finite at r = 0) and the
// HL factor f = W'' + (D − 3) W'/r (formulation §6.3).
#include <algorithm>
#include <cmath>

namespace isph {

template <int dim>
class WendlandQuintic {
  static_assert(dim == 2 || dim == 3, "the kernel is defined for 2-D and 3-D");

 public:
  explicit WendlandQuintic(double h)
      : h_(h),
        alpha_(dim == 2 ? 7.0 / (4.0 * M_PI * h * h) : 21.0 / (16.0 * M_PI * h * h * h)),
        alpha_h2_(alpha_ / (h_ * h_)),
        inv_h_(1.0 / h_),
        support_(2.0 * h_),
        F_scale_(alpha_ / h_ * 5.0),
        F_over_r_scale_(alpha_h2_ * 5.0),
        hl_scale_(alpha_h2_ * 7.5) {}

  double h() const { return h_; }
  double support() const { return support_; }

  double W(double r) const { return W_and_F_over_r(r).W; }

  /// dW/dr = (α/h)(−5q)(1 − q/2)³ (formulation §6.2).
  double dW(double r) const { return -F(r); }

  /// F = −dW/dr ≥ 0.
  double F(double r) const {
    if (r >= support_) return 0.0;
    const auto [q, s] = q_and_s(r);
    return F_scale_ * q * s * s * s;
  }

  /// F/r = −(1/r) dW/dr = (α/h²) 5 (1 − q/2)³, finite at r = 0.
  double F_over_r(double r) const { return W_and_F_over_r(r).F_over_r; }

  /// W and F/r from one q (a pair loop needs both; formed apart, q and the support test were
  /// repeated for each).
  struct WAndFOverR {
    double W, F_over_r;
  };
  WAndFOverR W_and_F_over_r(double r) const {
    if (r >= support_) return {0.0, 0.0};
    const auto [q, s] = q_and_s(r);
    return {alpha_ * s * s * s * s * (2.0 * q + 1.0), F_over_r_scale_ * s * s * s};
  }

  /// d²W/dr² = (α/h²)(1 − q/2)²(10q − 5).
  double d2W(double r) const {
    if (r >= support_) return 0.0;
    const auto [q, s] = q_and_s(r);
    return alpha_h2_ * s * s * (10.0 * q - 5.0);
  }

  /// HL factor f = W'' + (D − 3) W'/r: 2-D (α/h²) 7.5 q (1 − q/2)² ≥ 0; 3-D W'' (negative for q < ½).
  double hl_factor(double r) const {
    if constexpr (dim == 2) {
      if (r >= support_) return 0.0;
      const auto [q, s] = q_and_s(r);
      return hl_scale_ * q * s * s;
    } else {
      return d2W(r);
    }
  }

 private:
  struct Scaled {
    double q, s;  ///< q = r/h and 1 − q/2 (≥ 0)
  };
  /// For r < 2h. q is r (1/h), rounded, so it can exceed 2 by an ulp: s is clamped at 0.
  Scaled q_and_s(double r) const {
    const double q = r * inv_h_;
    return {q, std::max(0.0, 1.0 - 0.5 * q)};
  }

  double h_;
  double alpha_;
  // The coefficients of F, F/r, W'' and the HL factor, each as its formula would form it, and 1/h:
  // a pair loop would otherwise divide for them per pair. The support is tested on r itself, so
  // every function is exactly 0 from r = 2h on whatever the rounding of q.
  double alpha_h2_, inv_h_, support_, F_scale_, F_over_r_scale_, hl_scale_;
};

}  // namespace isph
