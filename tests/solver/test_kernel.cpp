// The quintic Wendland kernel (formulation §6) and the lattice sums of formulation §6.4.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <cstdio>

#include <gtest/gtest.h>

#include "isph/kernel/wendland.hpp"
#include "isph/kernel/lattice_sums.hpp"
#include "isph/kernel/lattice_table.hpp"

namespace isph {
namespace {

/// ∫_0^{2h} g(r) dr by 20-interval composite 8-point Gauss–Legendre (exact for these polynomials).
template <typename G>
double integrate(G &&g, double b) {
  static const double x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                              0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static const double w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                              0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  double s = 0.0;
  const int m = 20;
  for (int k = 0; k < m; ++k) {
    const double a0 = b * k / m, a1 = b * (k + 1) / m;
    for (int q = 0; q < 8; ++q) s += 0.5 * (a1 - a0) * w[q] * g(0.5 * (a1 + a0) + 0.5 * (a1 - a0) * x[q]);
  }
  return s;
}

TEST(WendlandKernel, IsNormalisedIn2dAnd3d) {
  for (double h : {0.01, 0.037, 1.0}) {
    const WendlandQuintic<2> k2(h);
    const WendlandQuintic<3> k3(h);
    EXPECT_NEAR(integrate([&](double r) { return 2 * M_PI * r * k2.W(r); }, 2 * h), 1.0, 1e-10) << h;
    EXPECT_NEAR(integrate([&](double r) { return 4 * M_PI * r * r * k3.W(r); }, 2 * h), 1.0, 1e-10) << h;
  }
}

TEST(WendlandKernel, DerivativesMatchFiniteDifferences) {
  // Fourth-order central differences with step 1e-3 h: truncation ~1e-12, round-off ~1e-13 relative.
  const double h = 0.03, e = 1e-3 * h;
  const WendlandQuintic<2> k(h);
  auto derivative = [&](auto &&g, double r) {
    return (-g(r + 2 * e) + 8 * g(r + e) - 8 * g(r - e) + g(r - 2 * e)) / (12 * e);
  };
  for (double q : {0.3, 0.9, 1.5}) {
    const double r = q * h;
    const double fd1 = derivative([&](double s) { return k.W(s); }, r);
    const double fd2 = derivative([&](double s) { return k.dW(s); }, r);
    EXPECT_NEAR(k.dW(r), fd1, 1e-9 * std::abs(fd1)) << q;
    EXPECT_NEAR(k.d2W(r), fd2, 1e-9 * std::abs(fd2)) << q;
    EXPECT_NEAR(k.F(r), -k.dW(r), 1e-15 * k.F(r));
    EXPECT_NEAR(k.F_over_r(r) * r, k.F(r), 1e-12 * k.F(r));
    EXPECT_NEAR(k.hl_factor(r), k.d2W(r) - k.dW(r) / r, 1e-10 * std::abs(k.hl_factor(r)));
  }
}

TEST(WendlandKernel, VanishesWithItsDerivativesAtTheSupport) {
  const WendlandQuintic<2> k(0.5);
  EXPECT_EQ(k.W(1.0), 0.0);
  EXPECT_EQ(k.dW(1.0), 0.0);
  EXPECT_EQ(k.d2W(1.0), 0.0);
  EXPECT_EQ(k.W(1.2), 0.0);
  EXPECT_GT(k.W(0.999), 0.0);
}

// q is formed as r · (1/h), rounded: for h = 0.013 and 0.021, 2h · RN(1/h) is 2 − 2⁻⁵², which must
// not leave a non-zero kernel at the support, nor a negative one just inside it.
TEST(WendlandKernel, IsExactlyZeroAtTheSupportWhateverTheRoundingOfQ) {
  for (const double h : {0.013, 0.021, 0.026, 0.0173, 0.5}) {
    const WendlandQuintic<2> k(h);
    const double support = k.support(), inside = std::nextafter(support, 0.0);
    EXPECT_EQ(k.W(support), 0.0) << h;
    EXPECT_EQ(k.F(support), 0.0) << h;
    EXPECT_EQ(k.F_over_r(support), 0.0) << h;
    EXPECT_EQ(k.hl_factor(support), 0.0) << h;
    EXPECT_GE(k.W(inside), 0.0) << h;
    EXPECT_GE(k.F(inside), 0.0) << h;
    EXPECT_GE(k.F_over_r(inside), 0.0) << h;
  }
}

TEST(WendlandKernel, HlFactorSigns) {
  // formulation §6.3: 2-D f ≥ 0 everywhere; 3-D f < 0 for q < 1/2.
  const WendlandQuintic<2> k2(1.0);
  const WendlandQuintic<3> k3(1.0);
  for (double q = 0.01; q < 2.0; q += 0.01) EXPECT_GE(k2.hl_factor(q), 0.0) << q;
  EXPECT_LT(k3.hl_factor(0.3), 0.0);
  EXPECT_GT(k3.hl_factor(0.7), 0.0);
}

struct LatticeRow {
  int dim;
  double h_over_d, shepard, gc_diagonal, hl_x2, c_hl, morris_x2;
  double morris_tolerance = 5e-4;
};

TEST(LatticeSums, TableOfFormulation64) {
  // As printed in formulation §6.4 (5–4 significant digits); tolerance half a unit of the last one.
  const LatticeRow rows[] = {
      {2, 1.200, 1.01795, 0.9638, 3.842, 0.5206, 1.928}, {2, 1.714, 1.00290, 0.9939, 3.989, 0.5014, 1.988},
      // The table prints Morris(x²) = 1.971 for 3-D, h/d = 1.2; the lattice sum is 1.97046
      // (docs/validation.md §2): checked to 1e-3.
      {2, 1.874, 1.00165, 0.9967, 4.024, 0.4970, 1.993}, {3, 1.200, 1.01746, 0.9852, 3.762, 0.5316, 1.971, 1e-3},
  };
  for (const LatticeRow &row : rows) {
    const double d = 1.0;
    const LatticeSums s = row.dim == 2 ? lattice_sums(WendlandQuintic<2>(row.h_over_d * d), d)
                                       : lattice_sums(WendlandQuintic<3>(row.h_over_d * d), d);
    EXPECT_NEAR(s.shepard, row.shepard, 5e-6) << row.dim << "D h/d " << row.h_over_d;
    EXPECT_NEAR(s.gc_diagonal, row.gc_diagonal, 5e-5) << row.dim << "D h/d " << row.h_over_d;
    EXPECT_NEAR(s.hl_x2, row.hl_x2, 5e-4) << row.dim << "D h/d " << row.h_over_d;
    EXPECT_NEAR(s.hl_calibration(), row.c_hl, 5e-5) << row.dim << "D h/d " << row.h_over_d;
    EXPECT_NEAR(s.morris_x2, row.morris_x2, row.morris_tolerance) << row.dim << "D h/d " << row.h_over_d;
  }
}

TEST(LatticeSums, HlWithTheContinuumFactorIsTheLaplacianWithin5Percent) {
  // formulation §9.2.2 test (i): C_HL = 1/2 applied to x² gives 2 within 5 % (2-D, h/d ∈ {1.2, 1.874}),
  // within 7 % in 3-D at h/d = 1.2; the naive factor 1 doubles it.
  for (double hd : {1.2, 1.874}) EXPECT_NEAR(0.5 * lattice_sums(WendlandQuintic<2>(hd), 1.0).hl_x2, 2.0, 0.10) << hd;
  EXPECT_NEAR(0.5 * lattice_sums(WendlandQuintic<3>(1.2), 1.0).hl_x2, 2.0, 0.14);
  EXPECT_GT(lattice_sums(WendlandQuintic<2>(1.874), 1.0).hl_x2, 3.8);
}

// The φ-table of Γ_lat (isph/kernel/lattice_table.hpp) with its 64 intervals, against the lattice
// sum computed directly at the midpoint of every interval (the worst place for linear interpolation),
// Larese set-up (d_0 = 0.02 m, min n_w = 0.41): the table's error is reported and bounded; it is
// exact at every node and at each material's n_w.
TEST(LatticeTable, InterpolatesTheShepardSumOfTheLocalLattice) {
  const double d0 = 0.02, n = 0.41, floor = 0.5 * n;
  const WendlandQuintic<2> kernel(1.2 * std::sqrt(d0 * d0 / n));
  const LatticeTable table(kernel, d0, floor, {n}, true);
  auto direct = [&](double phi) { return lattice_sums(kernel, d0 * std::pow(phi, -1.0 / 2)).shepard; };
  EXPECT_EQ(table.shepard(n), direct(n));
  EXPECT_EQ(table.shepard(1.0), direct(1.0));
  double worst = 0.0;
  for (int k = 0; k < LatticeTable::intervals; ++k) {
    const double phi = floor + (1.0 - floor) * (k + 0.5) / LatticeTable::intervals;
    worst = std::max(worst, std::abs(table.shepard(phi) / direct(phi) - 1.0));
  }
  std::printf("  Γ_lat(φ) table, %d intervals on [%.3f, 1]: max relative interpolation error %.2e\n",
              LatticeTable::intervals, floor, worst);
  EXPECT_LT(worst, 1e-3);
}

}  // namespace
}  // namespace isph
