#include "isph/porous/skeleton_table.hpp"

#include <algorithm>
#include <cmath>

#include "isph/porous/skeleton_field.hpp"

namespace isph {

namespace {

/// The cubic Hermite basis on [0, 1]: value at 0, slope at 0, value at 1, slope at 1.
struct Hermite {
  double v0, s0, v1, s1;     ///< the basis functions at t
  double dv0, ds0, dv1, ds1;  ///< their derivatives d/dt

  explicit Hermite(double t) {
    const double t2 = t * t, t3 = t2 * t;
    v0 = 2.0 * t3 - 3.0 * t2 + 1.0;
    s0 = t3 - 2.0 * t2 + t;
    v1 = -2.0 * t3 + 3.0 * t2;
    s1 = t3 - t2;
    dv0 = 6.0 * t2 - 6.0 * t;
    ds0 = 3.0 * t2 - 4.0 * t + 1.0;
    dv1 = -dv0;
    ds1 = 3.0 * t2 - 2.0 * t;
  }
};

/// A reproducible number in [0, 1) from an integer (splitmix64).
double unit_hash(std::uint64_t k) {
  k += 0x9e3779b97f4a7c15ULL;
  k = (k ^ (k >> 30)) * 0xbf58476d1ce4e5b9ULL;
  k = (k ^ (k >> 27)) * 0x94d049bb133111ebULL;
  k ^= k >> 31;
  return static_cast<double>(k >> 11) * 0x1.0p-53;
}

}  // namespace

template <int dim>
SkeletonTable<dim>::SkeletonTable(const StepContext<dim> &context, const ParticleSet<dim> &particles, int nodes_per_h,
                                  int max_refinements) {
  if (context.medium.empty()) return;
  fields_ = static_cast<int>(context.medium.materials.size());
  zero_below_ = 1e-6 * context.medium.skeleton_shepard;
  for (const PorousMedium::MaterialData &m : context.medium.materials) d50_.push_back(m.d50);
  const SkeletonField<dim> field(context, particles);
  double spacing = context.kernel.h() / nodes_per_h;
  // By default two halvings at most: the error falls as Δ³ near skeleton points, so a table that
  // misses the bound at Δ = h/16 by more than 64× points at a layout it is not meant for.
  for (int refinement = 0;; ++refinement) {
    tabulate(context, field, spacing);
    accuracy_ = check(context, field);
    if (accuracy_.max_phi_error <= phi_tolerance || refinement >= max_refinements) break;
    spacing *= 0.5;
  }
}

template <int dim>
void SkeletonTable<dim>::tabulate(const StepContext<dim> &context, const SkeletonField<dim> &field, double spacing) {
  const CellGrid<dim> &grid = context.grid;
  const Box<dim> bounds = field.bounds();
  const double margin = context.kernel.support() + spacing;  // beyond it every sum is exactly zero
  spacing_ = spacing;
  for (int d = 0; d < dim; ++d) {
    periodic_[d] = grid.periodic(d);
    if (periodic_[d]) {  // one period, Δ adjusted to divide it
      const double period = context.domain.max[d] - context.domain.min[d];
      n_[d] = std::max(4L, static_cast<long>(std::ceil(period / spacing)));
      origin_[d] = context.domain.min[d];
    } else {
      origin_[d] = bounds.min[d] - margin;
      n_[d] = static_cast<long>(std::ceil((bounds.max[d] + margin - origin_[d]) / spacing)) + 1;
    }
  }
  for (int d = 0; d < dim; ++d)
    step_[d] = periodic_[d] ? (context.domain.max[d] - context.domain.min[d]) / static_cast<double>(n_[d]) : spacing;
  const std::size_t nodes = static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]);
  data_.assign(nodes * static_cast<std::size_t>(fields_) * 4, 0.0f);
  const PorousMedium &medium = context.medium;
  const WendlandQuintic<dim> &kernel = context.kernel;
  const double support = kernel.support(), dx = step_[0], dy = step_[1];

  // The skeleton points and, in periodic directions, their images one period away that reach into
  // the table, ordered by x (then y, then index: a fixed summation order whatever the threads).
  struct Source {
    Vec<dim> x;
    double weight;  ///< φ_p,j V_s,j
    int material;
  };
  std::vector<Source> sources;
  const std::vector<Vec<dim>> &points = field.positions();
  const Vec<dim> period = context.domain.max - context.domain.min;
  for (std::size_t j = 0; j < points.size(); ++j) {
    const int material = field.material(j);
    const double weight = medium.materials[material].solid_fraction * field.volume(j);
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy) {
        if ((sx != 0 && !periodic_[0]) || (sy != 0 && !periodic_[1])) continue;
        const Vec<dim> x = points[j] + Vec<dim>(sx * period[0], sy * period[1]);
        bool reaches = true;
        for (int d = 0; d < dim; ++d)
          reaches = reaches && x[d] > origin_[d] - support && x[d] < origin_[d] + static_cast<double>(n_[d]) * step_[d] + support;
        if (reaches) sources.push_back({x, weight, material});
      }
  }
  std::stable_sort(sources.begin(), sources.end(), [](const Source &a, const Source &b) {
    return a.x[0] < b.x[0] || (a.x[0] == b.x[0] && a.x[1] < b.x[1]);
  });

  // Row by row (x fixed): every source within the support of the row adds to the nodes of the row
  // inside its disc. S_m and its derivatives from the kernel's W, W' and W'' (∇_x W(|x − x_j|) =
  // (F/r) r with r = x_j − x; ∂xy W = (W'' + F/r) r_x r_y / r², finite at r = 0, where it vanishes).
  const std::size_t row_size = static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(fields_) * 4;
#pragma omp parallel
  {
    std::vector<double> row(row_size);
#pragma omp for schedule(dynamic, 8)
    for (long i = 0; i < n_[0]; ++i) {
      const double x = origin_[0] + static_cast<double>(i) * dx;
      std::fill(row.begin(), row.end(), 0.0);
      auto first = std::lower_bound(sources.begin(), sources.end(), x - support,
                                    [](const Source &a, double v) { return a.x[0] < v; });
      for (auto src = first; src != sources.end() && src->x[0] < x + support; ++src) {
        const double rx = src->x[0] - x, half = std::sqrt(std::max(support * support - rx * rx, 0.0));
        const long lo = std::max(0L, static_cast<long>(std::ceil((src->x[1] - half - origin_[1]) / dy)));
        const long hi = std::min(n_[1] - 1, static_cast<long>(std::floor((src->x[1] + half - origin_[1]) / dy)));
        for (long j = lo; j <= hi; ++j) {
          const double ry = src->x[1] - (origin_[1] + static_cast<double>(j) * dy), d = std::sqrt(rx * rx + ry * ry);
          if (d >= support) continue;
          const double f_over_r = kernel.F_over_r(d);
          double *n = &row[(static_cast<std::size_t>(j) * static_cast<std::size_t>(fields_) + static_cast<std::size_t>(src->material)) * 4];
          n[0] += src->weight * kernel.W(d);
          n[1] += src->weight * f_over_r * rx;
          n[2] += src->weight * f_over_r * ry;
          if (d > 0.0) n[3] += src->weight * (kernel.d2W(d) + f_over_r) * rx * ry / (d * d);
        }
      }
      float *out = &data_[static_cast<std::size_t>(i) * row_size];
      for (std::size_t k = 0; k < row_size; k += 4) {
        out[k + 0] = static_cast<float>(row[k + 0]);
        out[k + 1] = static_cast<float>(row[k + 1] * dx);
        out[k + 2] = static_cast<float>(row[k + 2] * dy);
        out[k + 3] = static_cast<float>(row[k + 3] * dx * dy);
      }
    }
  }
}

template <int dim>
void SkeletonTable<dim>::sample(const Vec<dim> &x, SkeletonSum &sum, Vec<dim> &grad_solid) const {
  sum = SkeletonSum{};
  grad_solid.setZero();
  if (fields_ == 0) return;
  std::array<long, dim> lo, hi;
  std::array<double, dim> t;
  for (int d = 0; d < dim; ++d) {
    double s = (x[d] - origin_[d]) / step_[d];
    if (periodic_[d]) {
      s = std::fmod(s, static_cast<double>(n_[d]));
      if (s < 0.0) s += static_cast<double>(n_[d]);
    } else if (!(s >= 0.0 && s < static_cast<double>(n_[d] - 1))) {
      return;  // outside the table: farther than the support from every skeleton point
    }
    lo[d] = std::min(static_cast<long>(s), n_[d] - 1);
    t[d] = s - static_cast<double>(lo[d]);
    hi[d] = lo[d] + 1 == n_[d] ? 0 : lo[d] + 1;  // wraps only in a periodic direction
  }
  const Hermite a(t[0]), b(t[1]);
  const std::size_t stride = static_cast<std::size_t>(fields_) * 4;
  const float *corner[4] = {
      &data_[(static_cast<std::size_t>(lo[0]) * n_[1] + lo[1]) * stride],
      &data_[(static_cast<std::size_t>(hi[0]) * n_[1] + lo[1]) * stride],
      &data_[(static_cast<std::size_t>(lo[0]) * n_[1] + hi[1]) * stride],
      &data_[(static_cast<std::size_t>(hi[0]) * n_[1] + hi[1]) * stride],
  };
  // Per corner (x side, y side): the weights of S, Δ∂xS, Δ∂yS, Δ²∂xyS in the value and in d/dt, d/du.
  const double vx[2] = {a.v0, a.v1}, sx[2] = {a.s0, a.s1}, dvx[2] = {a.dv0, a.dv1}, dsx[2] = {a.ds0, a.ds1};
  const double vy[2] = {b.v0, b.v1}, sy[2] = {b.s0, b.s1}, dvy[2] = {b.dv0, b.dv1}, dsy[2] = {b.ds0, b.ds1};
  double gx = 0.0, gy = 0.0;
  for (int m = 0; m < fields_; ++m) {
    double value = 0.0, dt = 0.0, du = 0.0;
    for (int k = 0; k < 4; ++k) {
      const int ix = k & 1, iy = k >> 1;
      const float *c = corner[k] + 4 * m;
      value += vx[ix] * vy[iy] * c[0] + sx[ix] * vy[iy] * c[1] + vx[ix] * sy[iy] * c[2] + sx[ix] * sy[iy] * c[3];
      dt += dvx[ix] * vy[iy] * c[0] + dsx[ix] * vy[iy] * c[1] + dvx[ix] * sy[iy] * c[2] + dsx[ix] * sy[iy] * c[3];
      du += vx[ix] * dvy[iy] * c[0] + sx[ix] * dvy[iy] * c[1] + vx[ix] * dsy[iy] * c[2] + sx[ix] * dsy[iy] * c[3];
    }
    gx += dt;
    gy += du;
    // The true shares are ≥ 0; clipping an overshoot of the interpolant only moves it towards them
    // and keeps the grain size and the closure weights convex combinations. Shares below
    // `zero_below_` (1e-6 of Γ_s) are zero: in the cells the support's edge crosses, the interpolant
    // leaks up to ~4e-8 Γ_s beyond it, and clear water must read φ = 1 exactly.
    const double share = value < zero_below_ ? 0.0 : value;
    sum.share[m] = share;
    sum.solid += share;
    sum.grain += share * d50_[m];
  }
  if (sum.solid == 0.0) return;  // and at rest with it
  grad_solid[0] = gx / step_[0];
  grad_solid[1] = gy / step_[1];
}

template <int dim>
typename SkeletonTable<dim>::Accuracy SkeletonTable<dim>::check(const StepContext<dim> &context,
                                                                const SkeletonField<dim> &field) const {
  Accuracy a;
  a.spacing = spacing_;
  a.nodes = data_.size() / (static_cast<std::size_t>(fields_) * 4);
  a.bytes = data_.size() * sizeof(float);
  const std::vector<Vec<dim>> &points = field.positions();
  if (points.empty()) return a;
  // Up to 1 000 skeleton points, evenly strided; at each the point itself (the |r|³ term of W) and
  // three points scattered over its support (interfaces, the support's edge, the floor of φ).
  constexpr std::size_t centres = 1000, per_centre = 4;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / centres);
  std::vector<Vec<dim>> samples;
  for (std::size_t j = 0; j < points.size(); j += stride)
    for (std::size_t k = 0; k < per_centre; ++k) {
      Vec<dim> x = points[j];
      if (k > 0)
        for (int d = 0; d < dim; ++d)
          x[d] += (2.0 * unit_hash((j * per_centre + k) * dim + d) - 1.0) * context.kernel.support();
      samples.push_back(context.grid.wrap(x));
    }
  const PorousMedium &medium = context.medium;
  const double scale = context.kernel.h() / medium.skeleton_shepard;
  double phi_error = 0.0, rate_error = 0.0;
#pragma omp parallel for reduction(max : phi_error, rate_error)
  for (std::size_t s = 0; s < samples.size(); ++s) {
    Vec<dim> grad_direct, grad_table;
    const SkeletonSum direct = field.sum(samples[s], &grad_direct);
    SkeletonSum table;
    sample(samples[s], table, grad_table);
    phi_error = std::max(phi_error, std::abs(fluid_fraction(medium, table.solid) - fluid_fraction(medium, direct.solid)));
    rate_error = std::max(rate_error, (grad_table - grad_direct).norm() * scale);
  }
  a.samples = samples.size();
  a.max_phi_error = phi_error;
  a.max_rate_error = rate_error;
  return a;
}

template class SkeletonTable<2>;

}  // namespace isph
