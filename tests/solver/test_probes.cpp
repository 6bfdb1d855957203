// Probes read the particles through a cell index (isph/diagnostics/probes.hpp) instead of looping
// over all particles: the readings must equal the all-particle formulas bit for bit (the MLS sums
// are taken in index order either way), at points in the fluid, at the wall, at the surface and in
// the air, and on a domain periodic in x and y.
#include <cmath>
#include <fstream>
#include <limits>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/solver/solver_fixture.hpp"

namespace isph {
namespace {

/// The pressure head by MLS over every particle (the loop the probes replaced).
double head_over_all_particles(const ParticleSet<2> &p, const Case &c, const Vec2 &point) {
  const WendlandQuintic<2> kernel(c.smoothing_length());
  const double s2 = kernel.support() * kernel.support(), h = kernel.h();
  const Vec2 period = c.domain.max - c.domain.min;
  Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  double fluid_weight = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid && !is_boundary(p.kind[i])) continue;
    Vec2 r = p.position[i] - point;
    if (c.periodic_x) r.x() -= period.x() * std::round(r.x() / period.x());
    if (c.periodic_y) r.y() -= period.y() * std::round(r.y() / period.y());
    const double d2 = r.squaredNorm();
    if (d2 >= s2) continue;
    const double w = p.volume[i] * kernel.W(std::sqrt(d2));
    Eigen::Vector3d basis;
    basis << 1.0, r / h;
    moments += w * basis * basis.transpose();
    rhs += w * p.pressure[i] * basis;
    if (p.kind[i] == ParticleKind::fluid) fluid_weight += w;
  }
  if (fluid_weight <= 0.0 || moments(0, 0) <= 0.0) return 0.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(moments / moments(0, 0), Eigen::EigenvaluesOnly);
  const double value = eigen.eigenvalues()(0) > 1e-3 ? moments.ldlt().solve(rhs)(0) : rhs(0) / moments(0, 0);
  return value / (c.fluid.density * c.gravity.norm());
}

double elevation_over_all_particles(const ParticleSet<2> &p, double x, double d0) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid && std::abs(p.position[i].x() - x) <= d0)
      top = std::max(top, p.position[i].y() + 0.5 * std::pow(p.volume[i], 0.5));
  return std::isfinite(top) ? top : std::numeric_limits<double>::quiet_NaN();
}

TEST(Probes, CellIndexReadingsEqualTheAllParticleFormulas) {
  testing_support::SolverRun run(testing_support::tank_case(0.5, 0.3, 0.02));
  run.run_to(0.05);
  const ProbeSampler<2> probes = run.solver->probes();
  for (const Vec2 &point : {Vec2(0.25, 0.1), Vec2(0.01, 0.01), Vec2(0.49, 0.29), Vec2(0.25, 0.7), Vec2(0.0, 0.0)})
    EXPECT_EQ(probes.pressure_head(point), head_over_all_particles(run.particles(), run.c, point))
        << point.transpose();
  for (const double x : {0.0, 0.013, 0.25, 0.5, 0.6}) {
    const double a = probes.surface_elevation(x), b = elevation_over_all_particles(run.particles(), x, 0.02);
    EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << x << ": " << a << " vs " << b;
  }
}

// The periodic Forchheimer column (periodic in x and y, no walls): points at and across the period
// boundaries see the particles' images through the wrapped cells.
TEST(Probes, CellIndexReadingsOnAPeriodicDomain) {
  std::ifstream in(std::string(ISPH_SOURCE_DIR) + "/tests/regression/cases/forchheimer_column.yaml");
  testing_support::SolverRun run(std::string((std::istreambuf_iterator<char>(in)), {}));
  run.run_to(0.01);
  const ProbeSampler<2> probes = run.solver->probes();
  for (const Vec2 &point : {Vec2(0.25, 0.13), Vec2(0.0, 0.0), Vec2(0.499, 0.259), Vec2(0.01, 0.25)}) {
    EXPECT_EQ(probes.pressure_head(point), head_over_all_particles(run.particles(), run.c, point)) << point.transpose();
  }
}

}  // namespace
}  // namespace isph
