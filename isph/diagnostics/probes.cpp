#include "isph/diagnostics/probes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace isph {

namespace {
/// The MLS fit is degenerate (a probe at the surface, in a splash) when the smallest eigenvalue of its
/// Shepard-normalised moment matrix is below this; the probe then reads the Shepard mean.
constexpr double degenerate_fit_eigenvalue = 1e-3;
}  // namespace

template <int dim>
ProbeSampler<dim>::ProbeSampler(const StepContext<dim> &context, const ParticleSet<dim> &particles)
    : context_(context), particles_(particles) {
  cells_.build(context.grid, particles.position);
}

// Linear moving least squares with the Shepard weights V_j W_j: p(x) = a_0 of the fit
// p_j ≈ a_0 + a·(x_j − x), exact for a linear field. Plain Shepard is not: where the particle volumes
// jump (a fluid–porous face, V_0 → V_0/n) its first moment is not zero, and the head of a
// hydrostatic layer read 2 mm (0.1 d_0) low at the face while the particle pressures were exact to
// 0.03 mm (docs/validation.md §4). Shepard is the fallback where the fit is degenerate (a probe at
// the surface or in a splash).
template <int dim>
double ProbeSampler<dim>::pressure_head(const Vec<dim> &point) const {
  using Matrix = Eigen::Matrix<double, dim + 1, dim + 1>;
  using Vector = Eigen::Matrix<double, dim + 1, 1>;
  const ParticleSet<dim> &p = particles_;
  // The particles of the 3^D cells around the point (cells are at least the support wide), summed
  // in index order so the result does not depend on the cell layout.
  std::vector<std::uint32_t> near;
  cells_.for_each_near(context_.grid, point, [&](std::uint32_t j) { near.push_back(j); });
  std::sort(near.begin(), near.end());
  Matrix moments = Matrix::Zero();
  Vector rhs = Vector::Zero();
  double fluid_weight = 0.0;
  const double s2 = context_.kernel.support() * context_.kernel.support(), h = context_.kernel.h();
  for (const std::uint32_t i : near) {
    if (p.kind[i] != ParticleKind::fluid && !is_boundary(p.kind[i])) continue;
    const Vec<dim> r = context_.grid.displacement(point, p.position[i]);  // x_i − x
    const double d2 = r.squaredNorm();
    if (d2 >= s2) continue;
    const double w = p.volume[i] * context_.kernel.W(std::sqrt(d2));
    Vector basis;
    basis << 1.0, r / h;  // scaled so that the moments are O(1)
    moments += w * basis * basis.transpose();
    rhs += w * p.pressure[i] * basis;
    if (p.kind[i] == ParticleKind::fluid) fluid_weight += w;
  }
  if (fluid_weight <= 0.0 || moments(0, 0) <= 0.0) return 0.0;
  const double shepard = rhs(0) / moments(0, 0);
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(moments / moments(0, 0), Eigen::EigenvaluesOnly);
  const double head = eigen.eigenvalues()(0) > degenerate_fit_eigenvalue ? moments.ldlt().solve(rhs)(0) : shepard;
  return head / (context_.rho0 * context_.gravity.norm());
}

template <int dim>
double ProbeSampler<dim>::surface_elevation(double x) const {
  const ParticleSet<dim> &p = particles_;
  const CellGrid<dim> &grid = context_.grid;
  Vec<dim> at = context_.domain.min;
  at[0] = x;
  const long column = grid.cell_of(at)[0];
  const long reach = static_cast<long>(std::ceil(context_.d0 / grid.cell_size(0)));
  double top = -std::numeric_limits<double>::infinity();
  auto visit = [&](std::uint32_t i) {
    if (p.kind[i] != ParticleKind::fluid) return;
    Vec<dim> probe = p.position[i];
    probe[0] = x;
    if (std::abs(grid.displacement(probe, p.position[i])[0]) > context_.d0) return;
    // pow, not spacing_of_volume: the readings stay bit-identical with those before issue 9
    top = std::max(top, p.position[i][dim - 1] + 0.5 * std::pow(p.volume[i], 1.0 / dim));
  };
  // Every cell of the columns within d_0 of x (a periodic grid may list a column twice: max is idempotent).
  std::array<long, dim> c;
  for (long offset = -reach; offset <= reach; ++offset) {
    c[0] = column + offset;
    if constexpr (dim == 2) {
      for (c[1] = 0; c[1] < grid.cells()[1]; ++c[1]) cells_.for_each_in_cell(grid, c, visit);
    } else {
      for (c[1] = 0; c[1] < grid.cells()[1]; ++c[1])
        for (c[2] = 0; c[2] < grid.cells()[2]; ++c[2]) cells_.for_each_in_cell(grid, c, visit);
    }
  }
  return std::isfinite(top) ? top : std::numeric_limits<double>::quiet_NaN();
}

template class ProbeSampler<2>;

}  // namespace isph
