// The seepage reference on verification problems (seepage-reference §9): the Jacobian against
// finite differences, V1 (Ergun column), V2 (manufactured solution), V3 (Darcy rectangular dam),
// V5 (Forchheimer rectangular dam vs 1-D Forchheimer–Dupuit), mass balance, point sampling.
// Tolerances are stated here and justified in docs/validation.md ("Continuum reference").
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>

// gmock before deal.II: deal.II defines a macro Assert that clashes with gmock's function.
#include <gmock/gmock.h>

#include <Sacado.hpp>
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/numerics/vector_tools.h>
#include <gtest/gtest.h>

#include "reference/dupuit.hpp"

#include "reference/seepage_problem.hpp"
#include "coupling/discretisation/particle_layout.hpp"
#include "isph/porous/skeleton_field.hpp"
#include "isph/setup/case_schema.hpp"
#include "isph/setup/continuum_reference.hpp"
#include "isph/setup/initial_particles.hpp"

namespace isph::reference {
namespace {

using dealii::Point;
using dealii::Vector;

/// A rectangular dam [0, L] × [0, height] on a floor, with a reservoir region upstream; `levels`
/// and `reference` are YAML flow-map bodies.
Case rectangular_dam(double L, double height, const std::string &resistance, const std::string &boundaries,
                     const std::string &reference) {
  // The domain reaches above every level the tests set (2.2 m at most): a level is still water
  // against the domain, and one above its top is refused.
  std::ostringstream y;
  y << "name: rectangular_dam\n"
    << "domain: {min: [-0.6, -0.2], max: [" << L + 0.6 << ", " << std::max(height + 0.2, 2.5) << "]}\n"
    << "materials:\n  soil: {porosity: 0.41, d50: 0.035, resistance: " << resistance << "}\n"
    << "regions:\n"
    << "  reservoir: {kind: fluid, polygon: [[-0.5, 0], [0, 0], [0, 0.1], [-0.5, 0.1]]}\n"
    << "  dam: {kind: porous, material: soil, polygon: [[0, 0], [" << L << ", 0], [" << L << ", " << height
    << "], [0, " << height << "]]}\n"
    << "walls:\n  floor: {polyline: [[-0.5, 0], [" << L + 0.5 << ", 0]]}\n"
    << "boundaries: " << boundaries << "\n"
    << "isph: {particle_spacing: 0.02, end_time: 1}\n"
    << "reference: " << reference << "\n";
  return load_case_from_text(y.str(), "rectangular_dam.yaml");
}

TEST(SeepageProblem, JacobianEqualsTheFiniteDifferenceOfTheResidual) {
  // seepage-reference §3.3: the full Newton matrix (with the k_r' term) is dR/dh. Central
  // differences of R with step 1e-6 m agree to truncation ~1e-10 of the entries; 1e-6 relative to
  // the largest entry of the column.
  const Case c = rectangular_dam(1.0, 0.6, "{closure: ergun}", "{reservoir_level: 0.5, tailwater_level: 0.1}",
                                 "{degree: 2, mesh_size: 0.2}");
  SeepageProblem<2> p(c);
  p.make_grid();
  p.setup_system();
  p.initial_guess();
  p.set_regularisation({0.01, 0.3}, true);
  // Perturb the head so the ramp −δ < ψ < 0 and the Forchheimer regime are both exercised.
  std::mt19937 random(11);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  Vector<double> h = p.solution();
  for (auto &v : h) v += noise(random);
  const Linearisation newton = Linearisation::newton;
  p.assemble(h, &newton);
  dealii::SparseMatrix<double> J;
  J.reinit(p.system_matrix().get_sparsity_pattern());
  J.copy_from(p.system_matrix());
  const auto &constraints = p.update_constraints();
  const double step = 1e-6;
  int checked = 0;
  for (unsigned j = 0; j < h.size(); j += 7) {
    if (constraints.is_constrained(j)) continue;
    Vector<double> plus = h, minus = h;
    plus(j) += step;
    minus(j) -= step;
    p.assemble(plus, nullptr);
    Vector<double> column = p.residual();
    p.assemble(minus, nullptr);
    column -= p.residual();
    column /= 2.0 * step;
    double largest = 0.0, error = 0.0;
    for (unsigned i = 0; i < h.size(); ++i) {
      if (constraints.is_constrained(i)) continue;
      largest = std::max(largest, std::abs(column(i)));
      error = std::max(error, std::abs(J.el(i, j) - column(i)));
    }
    EXPECT_LT(error, 1e-6 * largest) << "column " << j;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}


/// Ergun α that gives a = 1/K for φ = 0.41, d = 0.035 m (ν = 1e-6 m²/s, g = 9.81 m/s²).
double alpha_for_conductivity(double K) {
  const double phi = 0.41, d = 0.035;
  return (1.0 / K) * 9.81 * phi * phi * phi * d * d / (1e-6 * (1.0 - phi) * (1.0 - phi));
}

std::string darcy_resistance(double K) {
  std::ostringstream s;
  s << std::setprecision(17) << "{closure: ergun, alpha: " << alpha_for_conductivity(K) << ", beta: 0}";
  return s.str();
}

// ------------------------------------------------------------------------------------------------
// V1 — Ergun column (seepage-reference §9): a confined block with a head drop Δh over L.
// ------------------------------------------------------------------------------------------------

TEST(SeepageV1, ErgunColumnIsExactToSolverTolerance) {
  // Both levels lie above the block, so k_r = 1 and the flow is uniform: h linear in x, which
  // FE_Q holds exactly; U = (−a + √(a² + 4bΔh/L))/(2b). The discrete solution is exact, so only the
  // Newton tolerance (1e-10 relative residual) remains: 1e-8 relative on Q and 1e-9 m on h.
  // Test values (§9): Δh/L = 0.1 → U = 0.047157 m/s, Δh/L = 1 → U = 0.150670 m/s (to 5e-7).
  const double L = 1.0, height = 0.2;
  const struct { double drop, table; } rows[] = {{0.1, 0.047157}, {1.0, 0.150670}};
  for (const int degree : {1, 2}) {
    for (const auto &row : rows) {
      std::ostringstream levels, reference;
      levels << "{reservoir_level: " << 1.2 + row.drop << ", tailwater_level: 1.2}";
      reference << "{degree: " << degree << ", mesh_size: 0.05, adaptive_cycles: 1}";  // one cycle: hanging nodes too
      const Case c = rectangular_dam(L, height, "{closure: ergun}", levels.str(), reference.str());
      SeepageProblem<2> p(c);
      p.run();
      const HeadLossCoefficients &m = p.coefficients(0);
      const double U = (-m.a + std::sqrt(m.a * m.a + 4.0 * m.b * row.drop / L)) / (2.0 * m.b);
      EXPECT_NEAR(U, row.table, 5e-7);
      const SeepageSummary &s = p.summary();
      EXPECT_NEAR(s.discharge_in / (U * height), 1.0, 1e-8) << "degree " << degree << " drop " << row.drop;
      EXPECT_NEAR(s.discharge_out / (U * height), 1.0, 1e-8);
      EXPECT_LT(s.mass_balance_error, 1e-10);
      // Heads at interior and boundary points (the corners and faces of the block).
      const std::vector<Point<2>> points{{0.5, 0.1}, {0.0, 0.0}, {1.0, 0.2}, {0.25, 0.0}, {0.75, 0.2}, {1.0, 0.05}};
      const std::vector<double> h = p.head_at(points);
      for (std::size_t k = 0; k < points.size(); ++k)
        EXPECT_NEAR(h[k], 1.2 + row.drop * (1.0 - points[k][0] / L), 1e-9) << points[k];
    }
  }
}

// ------------------------------------------------------------------------------------------------
// V2 — manufactured solution with the Forchheimer law (seepage-reference §9).
// ------------------------------------------------------------------------------------------------

/// h* = 0.5 sin(πx) sin(πz) + 2x on the unit square: ∂h*/∂x ≥ 2 − π/2 > 0, so ∇h* never vanishes
/// and the flux map is smooth everywhere (|∇h*| ∈ [0.4, 3.6]: the Forchheimer term dominates).
template <typename Number>
std::array<Number, 2> exact_gradient(const Number &x, const Number &z) {
  using std::cos;
  using std::sin;
  const double pi = dealii::numbers::PI;
  return {0.5 * pi * cos(pi * x) * sin(pi * z) + 2.0, 0.5 * pi * sin(pi * x) * cos(pi * z)};
}

class ExactHead : public dealii::Function<2> {
 public:
  double value(const Point<2> &p, unsigned = 0) const override {
    const double pi = dealii::numbers::PI;
    return 0.5 * std::sin(pi * p[0]) * std::sin(pi * p[1]) + 2.0 * p[0];
  }
  dealii::Tensor<1, 2> gradient(const Point<2> &p, unsigned = 0) const override {
    const auto g = exact_gradient(p[0], p[1]);
    dealii::Tensor<1, 2> t;
    t[0] = g[0];
    t[1] = g[1];
    return t;
  }
};

/// f = −∇·(k_r(h* − z) K_F(|∇h*|) ∇h*), differentiated by Sacado (forward AD in x and z) from the
/// same templated K_F and k_r as the solver uses.
class ManufacturedSource : public dealii::Function<2> {
 public:
  ManufacturedSource(HeadLossCoefficients m, RelativeConductivity kr) : m_(m), kr_(kr) {}
  double value(const Point<2> &p, unsigned = 0) const override {
    using AD = Sacado::Fad::DFad<double>;
    const AD x(2, 0, p[0]), z(2, 1, p[1]);
    const double pi = dealii::numbers::PI;
    const AD h = 0.5 * sin(pi * x) * sin(pi * z) + 2.0 * x;
    const std::array<AD, 2> g = exact_gradient(x, z);
    const AD c = kr_.value(AD(h - z)) * forchheimer_conductivity(AD(sqrt(g[0] * g[0] + g[1] * g[1])), m_.a, m_.b);
    const AD fx = c * g[0], fz = c * g[1];
    return -(fx.dx(0) + fz.dx(1));
  }

 private:
  HeadLossCoefficients m_;
  RelativeConductivity kr_;
};

struct ConvergenceRow {
  unsigned dofs;
  double l2, h1;
};

std::vector<ConvergenceRow> manufactured_study(int degree, const RelativeConductivity &kr, int levels) {
  std::vector<ConvergenceRow> rows;
  for (int level = 0; level < levels; ++level) {
    std::ostringstream y;
    y << "name: manufactured\n"
      << "domain: {min: [-0.5, -0.5], max: [1.5, 1.5]}\n"
      << "materials: {gravel: {porosity: 0.41, d50: 0.035}}\n"
      << "regions:\n"
      << "  water: {kind: fluid, polygon: [[-0.4, 0], [-0.1, 0], [-0.1, 0.3], [-0.4, 0.3]]}\n"
      << "  square: {kind: porous, material: gravel, polygon: [[0, 0], [1, 0], [1, 1], [0, 1]]}\n"
      << "isph: {particle_spacing: 0.02, end_time: 1}\n"
      << "reference: {degree: " << degree << ", mesh_size: 0.25, global_refinements: " << level
      << ", adaptive_cycles: 0}\n";
    const Case c = load_case_from_text(y.str(), "manufactured.yaml");
    const ExactHead exact;
    const HeadLossCoefficients m = SeepageProblem<2>(c, ManufacturedData<2>{&exact, nullptr, kr}).coefficients(0);
    const ManufacturedSource source(m, kr);
    ManufacturedData<2> data;
    data.boundary_head = &exact;
    data.source = &source;
    data.relative_conductivity = kr;
    SeepageProblem<2> p(c, data);
    p.run();
    dealii::Vector<double> cellwise(p.dof_handler().get_triangulation().n_active_cells());
    const dealii::QGauss<2> quadrature(degree + 3);
    dealii::VectorTools::integrate_difference(p.mapping(), p.dof_handler(), p.solution(), exact, cellwise, quadrature,
                                              dealii::VectorTools::L2_norm);
    const double l2 = dealii::VectorTools::compute_global_error(p.dof_handler().get_triangulation(), cellwise,
                                                                dealii::VectorTools::L2_norm);
    dealii::VectorTools::integrate_difference(p.mapping(), p.dof_handler(), p.solution(), exact, cellwise, quadrature,
                                              dealii::VectorTools::H1_seminorm);
    const double h1 = dealii::VectorTools::compute_global_error(p.dof_handler().get_triangulation(), cellwise,
                                                                dealii::VectorTools::H1_seminorm);
    rows.push_back({p.summary().dofs, l2, h1});
  }
  return rows;
}

void expect_orders(const std::vector<ConvergenceRow> &rows, int degree) {
  // Uniform refinement halves h: order = log2(e_k / e_{k+1}). Q_k: L2 ~ h^(k+1), H1 ~ h^k. The
  // gmsh meshes are unstructured (asymptotically parallelogram after refinement), so the first
  // refinement may be pre-asymptotic: each of the last two L2 orders must lie within 0.3 of
  // k + 1, the H1 orders within 0.3 of k.
  ASSERT_GE(rows.size(), 4u);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double l2 = std::log2(rows[k - 1].l2 / rows[k].l2), h1 = std::log2(rows[k - 1].h1 / rows[k].h1);
    std::cout << "  Q" << degree << " " << rows[k].dofs << " DoFs: L2 " << rows[k].l2 << " (order " << l2 << "), H1 "
              << rows[k].h1 << " (order " << h1 << ")\n";
    if (k + 2 < rows.size()) continue;
    EXPECT_NEAR(l2, degree + 1.0, 0.3) << "L2 order, refinement " << k;
    EXPECT_NEAR(h1, degree, 0.3) << "H1 order, refinement " << k;
  }
}

TEST(SeepageV2, ManufacturedForchheimerSolutionConvergesAtOptimalOrder) {
  for (const int degree : {1, 2, 3}) expect_orders(manufactured_study(degree, {1.0, 1.0}, 4), degree);
}

TEST(SeepageV2, ManufacturedSolutionWithActiveRelativeConductivity) {
  // k_r(h* − z) with ε = 0.1 and a wide ramp δ = 0.5 (the design's linear form below ψ = 0): near
  // x = 0, ψ* = −z spans the ramp, so the k_r' Jacobian term is exercised.
  expect_orders(manufactured_study(2, {0.1, 0.5}, 4), 2);
}

// ------------------------------------------------------------------------------------------------
// V3 — Darcy rectangular dam (b = 0): q = K (H1² − H2²) / (2L) exactly (Charny).
// ------------------------------------------------------------------------------------------------

SeepageSummary darcy_dam(double H1, double H2, double L, double mesh_size) {
  std::ostringstream levels, reference;
  levels << "{reservoir_level: " << H1 << ", tailwater_level: " << H2 << "}";
  reference << "{mesh_size: " << mesh_size << ", adaptive_cycles: 2}";
  const Case c = rectangular_dam(L, 1.2 * H1, darcy_resistance(0.01), levels.str(), reference.str());
  SeepageProblem<2> p(c);
  p.run();
  return p.summary();
}

TEST(SeepageV3, DarcyRectangularDamPassesTheCharnyDischarge) {
  // Test values of seepage-reference §9 (K = 0.01 m/s); target < 0.5 % at the finest level.
  const struct { double H1, H2, L, q, mesh; } rows[] = {{1.0, 0.2, 1.0, 4.8e-3, 0.05}, {1.0, 0.0, 1.0, 5.0e-3, 0.05},
                                                        {0.5, 0.1, 2.0, 6.0e-4, 0.025}};
  for (const auto &r : rows) {
    EXPECT_NEAR(0.01 * (r.H1 * r.H1 - r.H2 * r.H2) / (2.0 * r.L), r.q, 1e-15);
    const SeepageSummary s = darcy_dam(r.H1, r.H2, r.L, r.mesh);
    std::cout << "  H1 " << r.H1 << " H2 " << r.H2 << " L " << r.L << ": q " << s.discharge_in << " (error "
              << 100.0 * (s.discharge_in / r.q - 1.0) << " %), exit height " << s.exit_point[1] << " m, "
              << s.dofs << " DoFs\n";
    EXPECT_NEAR(s.discharge_in / r.q, 1.0, 0.005);
    EXPECT_LT(s.mass_balance_error, 1e-10);
    EXPECT_GT(s.seepage_nodes, 0u);      // a seepage face is present ...
    EXPECT_GT(s.exit_point[1], r.H2);    // ... and the exit point lies above the tailwater
    EXPECT_NEAR(s.exit_point[0], r.L, 1e-12);
  }
}

// V7 with the particles' porosity (reference.porosity: particle_kernel). Charny's argument needs only
// a conductivity that varies along the flow: integrating q a(x) = −∂/∂x [∫₀^H h dz − H²/2] from the
// seepage face to the reservoir gives q = (H1² − H2²) / (2 ∫₀^L a dx) exactly. With the skeleton
// under the floor and the crest 0.2 m above the water, the particles' a(x, y) depends on x alone
// where water flows, so the FE discharge must be Charny's with the band-integrated resistance — the
// 2h bands at both faces lower ∫ a by ≈ 2 · 0.64 h · a (docs/validation.md §6.7), +4.8 % on q here,
// and the FE must resolve that from the sharp value to the 0.5 % of V3.
TEST(SeepageV7, DarcyDamWithTheParticlesPorosityPassesTheCharnyDischargeOfItsMeanResistance) {
  const double H1 = 1.0, H2 = 0.2, L = 1.0;
  Case c = rectangular_dam(L, 1.2 * H1, darcy_resistance(0.01), "{reservoir_level: 1.0, tailwater_level: 0.2}",
                           "{mesh_size: 0.05, adaptive_cycles: 2, porosity: particle_kernel}");
  const StepContext<2> context(c);
  const SkeletonField<2> field(context, make_initial_particles(c, make_particle_layout(c)));
  // ∫₀^L a dx at mid-depth by the composite Simpson rule (a is C² in x: error ≪ 1e-6).
  const int n = 4000;
  double integral = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    integral += w * field.at(Vec2(L * k / n, 0.5 * H1)).resistance.head.a;
  }
  integral *= L / n / 3.0;
  const double q_band = (H1 * H1 - H2 * H2) / (2.0 * integral), q_sharp = 0.01 * (H1 * H1 - H2 * H2) / (2.0 * L);
  const std::unique_ptr<Seepage> fe = make_continuum_reference(c, nullptr);
  fe->run();
  const double q = fe->summary().discharge_in;
  std::cout << "  ∫a dx = " << integral << " s (sharp " << L / 0.01 << "): Charny q " << q_band << " (sharp " << q_sharp
            << "), FE " << q << " (error " << 100.0 * (q / q_band - 1.0) << " %)\n";
  EXPECT_NEAR(q / q_band, 1.0, 0.005);
  EXPECT_GT(q_band / q_sharp - 1.0, 0.03);  // the bands are resolved: the sharp value is well outside
}

// ------------------------------------------------------------------------------------------------
// V5 — Forchheimer rectangular dam against the 1-D Forchheimer–Dupuit model.
// ------------------------------------------------------------------------------------------------


struct V5Row {
  double q, L, h2, h1;  ///< the table of seepage-reference §9 (h1 of the 1-D model)
};

/// The FE upstream level of a Forchheimer rectangular dam that passes q (level search, §7.2).
SeepageSummary forchheimer_dam(const V5Row &r, double mesh_size, int cycles) {
  std::ostringstream boundaries, reference;
  boundaries << "{inflow: {segment: [[-0.5, 0.1], [-0.5, 0.0]], unit_discharge: " << r.q << "}, tailwater_level: " << r.h2
             << "}";
  reference << "{mesh_size: " << mesh_size << ", adaptive_cycles: " << cycles << "}";
  const Case c = rectangular_dam(r.L, 1.25 * r.h1, "{closure: ergun}", boundaries.str(), reference.str());
  SeepageProblem<2> p(c);
  p.run();
  return p.summary();
}

TEST(SeepageV5, ForchheimerRectangularDamAgainstTheOneDimensionalModel) {
  // φ = 0.41, D = 0.035 m: a = 6.3043e-2 s/m, b = 43.632 s²/m² (the closure's values to the digits
  // of the table). The 1-D model assumes horizontal, hydrostatic flow and ignores the seepage face;
  // for Darcy flow these errors cancel in q exactly (Charny), for Forchheimer flow they do not, so
  // the discrepancy measures the model, not the solver (seepage-reference §9: "report it").
  // Asserted (docs/validation.md): |H1_FE / h1 − 1| < 2 % for all three rows (the expected size of
  // the long-wave error for these aspect ratios), and the longest dam (L/h1 ≈ 6.6) agrees best, as
  // a long-wave approximation must. The FE level itself is converged to ~0.1 % at this mesh.
  const V5Row rows[] = {{0.01, 1.0, 0.05, 0.238432}, {0.02, 1.0, 0.0, 0.376631}, {0.01, 2.0, 0.1, 0.303880}};
  std::vector<double> discrepancy;
  for (const V5Row &r : rows) {
    EXPECT_NEAR(forchheimer_dupuit_upstream_level(r.q, 6.3043e-2, 43.632, r.L, r.h2), r.h1, 5e-7);
    const SeepageSummary s = forchheimer_dam(r, 0.02, 2);
    discrepancy.push_back(s.upstream_level / r.h1 - 1.0);
    std::cout << "  q " << r.q << " L " << r.L << " h2 " << r.h2 << ": H1 FE " << s.upstream_level << " m, 1-D "
              << r.h1 << " m (" << 100.0 * discrepancy.back() << " %), exit height " << s.exit_point[1] << " m, "
              << s.dofs << " DoFs, " << s.level_iterations << " level solves\n";
    EXPECT_NEAR(s.discharge_in, r.q, 1e-4 * r.q);  // reference.discharge_tolerance
    EXPECT_LT(s.mass_balance_error, 1e-9);
    EXPECT_LT(std::abs(discrepancy.back()), 0.02);
    EXPECT_GT(s.seepage_nodes, 0u);
  }
  EXPECT_LT(std::abs(discrepancy[2]), std::abs(discrepancy[0]));
  EXPECT_LT(std::abs(discrepancy[2]), std::abs(discrepancy[1]));
}

TEST(SeepageV5, DarcyLimitOfTheLevelSearchIsExact) {
  // The last row of the V5 table: K = 0.01 m/s, b = 0, q = 1e-4 m²/s, L = 1 m, h2 = 0.2 m →
  // h1 = √(2qL/K + h2²) = 0.244949 m, exact for the discharge (Charny). The V3 discharge error
  // (< 0.5 %) maps to δH1/H1 = (δq/q) (H1² − h2²)/(2 H1²) < 0.1 %.
  const Case c = rectangular_dam(1.0, 0.3, darcy_resistance(0.01),
                                 "{inflow: {segment: [[-0.5, 0.1], [-0.5, 0.0]], unit_discharge: 1.0e-4}, "
                                 "tailwater_level: 0.2}",
                                 "{mesh_size: 0.02, adaptive_cycles: 2, discharge_tolerance: 1.0e-7}");
  // The search starts at the 1-D level, which is exact here; the tight discharge tolerance makes
  // it iterate to the FE root instead of accepting the start.
  SeepageProblem<2> p(c);
  p.run();
  const double h1 = std::sqrt(2.0 * 1e-4 * 1.0 / 0.01 + 0.04);
  EXPECT_NEAR(h1, 0.244949, 5e-7);
  std::cout << "  H1 FE " << p.summary().upstream_level << " m, exact " << h1 << " m ("
            << 100.0 * (p.summary().upstream_level / h1 - 1.0) << " %), " << p.summary().level_iterations
            << " level solves\n";
  EXPECT_NEAR(p.summary().upstream_level / h1, 1.0, 1e-3);
  EXPECT_NEAR(p.summary().discharge_in, 1e-4, 1e-11);
  EXPECT_GT(p.summary().level_iterations, 3);
}

// ------------------------------------------------------------------------------------------------
// Point sampling and case checks.
// ------------------------------------------------------------------------------------------------

TEST(SeepageSampling, FindsPointsOnTheBoundaryAndRejectsPointsOutside) {
  // V1 column (h exactly linear), sampled at vertices, on faces, 1e-12 m outside a face (snapped
  // onto it) and far outside (NaN): seepage-reference §12.10.
  const Case c = rectangular_dam(1.0, 0.2, "{closure: ergun}", "{reservoir_level: 1.3, tailwater_level: 1.2}",
                                 "{mesh_size: 0.07, adaptive_cycles: 0}");
  SeepageProblem<2> p(c);
  p.run();
  const std::vector<Point<2>> points{{0.0, 0.0}, {1.0, 0.0}, {0.0, 0.2}, {1.0, 0.2}, {0.3, 0.0},
                                     {0.3, -1e-12}, {1.0 + 1e-12, 0.1}, {0.6, 0.2 + 1e-12}, {0.5, 0.5}, {-0.3, 0.1}};
  const std::vector<double> h = p.head_at(points);
  for (std::size_t k = 0; k + 2 < points.size(); ++k) EXPECT_NEAR(h[k], 1.3 - 0.1 * points[k][0], 1e-9) << points[k];
  EXPECT_TRUE(std::isnan(h[8]));
  EXPECT_TRUE(std::isnan(h[9]));
  const std::vector<double> psi = p.pressure_head_at({{0.5, 0.1}});
  EXPECT_NEAR(psi[0], 1.25 - 0.1, 1e-9);
  // A saturated column has no phreatic line inside; its stations read the levels outside.
  EXPECT_TRUE(p.phreatic_line().empty());
  EXPECT_DOUBLE_EQ(p.free_surface_elevation(-0.2), 1.3);
  EXPECT_DOUBLE_EQ(p.free_surface_elevation(1.5), 1.2);
}

TEST(SeepageCase, WhatTheReferenceCannotSolveIsACaseError) {
  auto message = [](const std::string &boundaries) {
    try {
      const Case c = rectangular_dam(1.0, 0.5, "{closure: ergun}", boundaries, "{mesh_size: 0.1}");
      SeepageProblem<2> p(c);
      p.run();
    } catch (const CaseError &e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("{tailwater_level: 0.1}"),
              testing::HasSubstr("boundaries.reservoir_level: the continuum reference needs boundaries.reservoir_level"));
  EXPECT_THAT(message("{reservoir_level: 0.1, tailwater_level: 0.2}"),
              testing::HasSubstr("boundaries.reservoir_level: the reservoir level 0.1 m lies below the tailwater level"));
  // The dam (0.5 m high, 1 m long, gravel) cannot pass 1 m²/s without overtopping (the particle
  // solver's inlet limit raised so that the reference's own check is the one that speaks).
  EXPECT_THAT(message("{inflow: {segment: [[-0.5, 0.1], [-0.5, 0.0]], unit_discharge: 1.0, max_velocity: 20}}"),
              testing::HasSubstr("boundaries.inflow.unit_discharge: the porous body cannot pass q = 1 m²/s below its "
                                 "crest"));
}

TEST(SeepageCase, GravityMustPointDown) {
  const Case c = load_case_from_text("name: tilted\n"
                                     "gravity: [1.0, -9.76]\n"
                                     "domain: {min: [-0.6, -0.2], max: [1.6, 0.7]}\n"
                                     "materials: {soil: {porosity: 0.41, d50: 0.035}}\n"
                                     "regions:\n"
                                     "  water: {kind: fluid, polygon: [[-0.5, 0], [0, 0], [0, 0.1], [-0.5, 0.1]]}\n"
                                     "  dam: {kind: porous, material: soil, polygon: [[0, 0], [1, 0], [1, 0.5], [0, 0.5]]}\n"
                                     "boundaries: {reservoir_level: 0.4}\n"
                                     "isph: {particle_spacing: 0.02, end_time: 1}\n",
                                     "tilted.yaml");
  try {
    SeepageProblem<2> p(c);
    ADD_FAILURE() << "no error";
  } catch (const CaseError &e) {
    EXPECT_THAT(std::string(e.what()), testing::StartsWith("tilted.yaml:2:"));
    EXPECT_THAT(std::string(e.what()), testing::HasSubstr("gravity: the continuum reference needs gravity along −y"));
  }
}

// ------------------------------------------------------------------------------------------------
// cases/rockfill_dam: the transducer heads converge under mesh refinement and a narrower ramp.
// ------------------------------------------------------------------------------------------------

std::vector<double> rockfill_heads(const std::vector<std::string> &overrides, double *level = nullptr) {
  const Case c = load_case(std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam/case.yaml", overrides);
  SeepageProblem<2> p(c);
  p.run();
  if (level) *level = p.summary().upstream_level;
  EXPECT_NEAR(p.summary().discharge_in, 0.02546, 1e-4 * 0.02546);
  EXPECT_LT(p.summary().mass_balance_error, 1e-9);
  return p.summary().cycle_summaries.back().probe_pressure_heads;
}

TEST(SeepageRockfillDam, TransducerHeadsConvergeInMeshAndRamp) {
  // The full study (three meshes, three ramps, ε) is bench/seepage_study.py, recorded in
  // docs/validation.md: P1–P4 change by ≈ 0.1 mm between meshes. Here two meshes (0.1 m and the
  // shipped 0.05 m, 2 adaptive cycles each) and the shipped mesh at two ramp widths δ: the heads
  // must agree to 1 mm, a tenth of the 10 mm ISPH comparison tolerance of benchmarks.md §7, and
  // the upstream level to 1 mm. The heads fall monotonically from P1 to P4.
  double coarse_level = 0.0, level = 0.0, wide_level = 0.0;
  const std::vector<double> coarse = rockfill_heads({"reference.mesh_size=0.1"}, &coarse_level);
  const std::vector<double> shipped = rockfill_heads({}, &level);
  const std::vector<double> wide = rockfill_heads({"reference.delta_end=0.025"}, &wide_level);
  ASSERT_EQ(shipped.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    std::cout << "  P" << k + 1 << ": mesh 0.1 " << coarse[k] << " m, mesh 0.05 " << shipped[k] << " m, delta 0.025 "
              << wide[k] << " m\n";
    EXPECT_NEAR(coarse[k], shipped[k], 1e-3) << "P" << k + 1;
    EXPECT_NEAR(wide[k], shipped[k], 1e-3) << "P" << k + 1;
    if (k > 0) {
      EXPECT_LT(shipped[k], shipped[k - 1]);
    }
  }
  EXPECT_NEAR(coarse_level, level, 1e-3);
  EXPECT_NEAR(wide_level, level, 1e-3);
}

std::vector<double> case_heads(const std::string &name, const std::vector<std::string> &overrides) {
  const Case c = load_case(std::string(ISPH_SOURCE_DIR) + "/cases/" + name + "/case.yaml", overrides);
  SeepageProblem<2> p(c);
  p.run();
  EXPECT_NEAR(p.summary().discharge_in, c.boundaries.inflow->unit_discharge, 1e-4 * c.boundaries.inflow->unit_discharge);
  EXPECT_LT(p.summary().mass_balance_error, 1e-9);
  return p.summary().cycle_summaries.back().probe_pressure_heads;
}

TEST(SeepageRockfillDam, DrainOfTheMainGravelReproducesTheHomogeneousDam) {
  // benchmarks.md §1.9: the drain variant with n_w2 = 0.41 (same d50) is the homogeneous dam, on a
  // mesh with an extra zone interface: the heads agree to the mesh convergence of the study
  // (< 1 mm). With n_w2 = 0.8 the drain lowers the pressure head (the paper's observation),
  // most at the transducers near it (P3, P4).
  const std::vector<std::string> coarse{"reference.mesh_size=0.1"};
  const std::vector<double> homogeneous = case_heads("rockfill_dam", coarse);
  std::vector<std::string> same = coarse;
  same.push_back("materials.drain.porosity=0.41");
  const std::vector<double> drain41 = case_heads("rockfill_dam_drain", same);
  const std::vector<double> drain80 = case_heads("rockfill_dam_drain", coarse);
  for (std::size_t k = 0; k < 4; ++k) {
    std::cout << "  P" << k + 1 << ": homogeneous " << homogeneous[k] << " m, drain n = 0.41 " << drain41[k]
              << " m, drain n = 0.8 " << drain80[k] << " m\n";
    EXPECT_NEAR(drain41[k], homogeneous[k], 1e-3) << "P" << k + 1;
    EXPECT_LT(drain80[k], homogeneous[k]) << "P" << k + 1;
  }
  EXPECT_GT(homogeneous[3] - drain80[3], homogeneous[0] - drain80[0]);
}

}  // namespace
}  // namespace isph::reference
