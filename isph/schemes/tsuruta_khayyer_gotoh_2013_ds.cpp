// DS — the dynamic stabilisation of Tsuruta, Khayyer & Gotoh (2013), Computers & Fluids 82:158–164,
// in the reconstruction of formulation §9.5 [derived]: for every pair whose end-of-step distance
// r̂ = r^k + Δt u^{k+1} would fall below α_DS d_ij (d_ij the mean particle spacing V^(1/D)), restore
// that distance along the current pair direction within one step (τ = Δt), momentum-conserving with
// the partial masses: each fluid particle of a fluid pair takes half, a fluid particle facing a wall
// all of it. The corrections of all pairs are summed (Jacobi) and applied with relaxation ω_DS.
#include <algorithm>
#include <cmath>

#include "isph/schemes/registry.hpp"

namespace isph {

namespace {

template <int dim>
class TsurutaKhayyerGotoh2013Ds final : public Scheme<dim> {
 public:
  TsurutaKhayyerGotoh2013Ds(const SchemeSettings &settings, const StepContext<dim> &)
      : alpha_(settings.number("isph.ds.alpha")), omega_(settings.number("isph.ds.relaxation")) {}

  void correct_velocities(const StepView<dim> &v, std::vector<Vec<dim>> &u) const override {
    const ParticleSet<dim> &p = v.particles;
    const std::size_t n = p.size();
    const auto &x_old = v.state.prediction.x_old;
    const double dt = v.state.dt;
    // Each particle's spacing and end-of-step position, formed once (every pair read them).
    size_.resize(n);
    end_.resize(n);
    delta_.resize(n);
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
    for (std::size_t i = 0; i < n; ++i) {
      size_[i] = spacing_of_volume<dim>(p.volume[i]);
      end_[i] = p.kind[i] == ParticleKind::fluid ? Vec<dim>(x_old[i] + dt * u[i]) : x_old[i];
    }
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      if (p.kind[i] == ParticleKind::fluid) delta_[i] = correction_of(v, i);
#pragma omp parallel for schedule(dynamic, particle_chunk(n)) if (n >= parallel_threshold)
    for (std::size_t i = 0; i < n; ++i)
      if (p.kind[i] == ParticleKind::fluid) u[i] += omega_ * delta_[i];
  }

 private:
  /// Σ over i's pairs of the velocity change that restores α_DS d_ij within the step.
  Vec<dim> correction_of(const StepView<dim> &v, std::size_t i) const {
    const ParticleSet<dim> &p = v.particles;
    const auto &grid = v.context.grid;
    const auto &x_old = v.state.prediction.x_old;
    const double dt = v.state.dt;
    const Vec<dim> hat_i = end_[i];
    Vec<dim> delta = Vec<dim>::Zero();
    const NeighbourList<dim> &neighbours = v.neighbours.all();
    for (const std::uint32_t *q = neighbours.begin(i); q != neighbours.end(i); ++q) {
      const std::uint32_t j = *q;
      const bool fluid = p.kind[j] == ParticleKind::fluid;
      if (!fluid && !is_boundary(p.kind[j])) continue;
      const Vec<dim> hat = grid.displacement(hat_i, end_[j]);
      const double limit = alpha_ * 0.5 * (size_[i] + size_[j]);
      if (hat.squaredNorm() >= limit * limit) continue;
      const Vec<dim> now = grid.displacement(x_old[i], x_old[j]);
      const double now_norm = now.norm();
      if (now_norm == 0.0) continue;
      const Vec<dim> e = now / now_norm;
      const double along = hat.dot(e);
      const double across2 = std::max(0.0, hat.squaredNorm() - along * along);
      const double gap = std::sqrt(std::max(0.0, limit * limit - across2)) - along;
      if (gap <= 0.0) continue;
      const double share = fluid ? 0.5 : 1.0;
      delta -= (share * gap / dt) * e;
    }
    return delta;
  }

  double alpha_;  ///< α_DS
  double omega_;  ///< ω_DS
  // Scratch of correct_velocities, kept between steps (no allocation per step).
  mutable std::vector<double> size_;     ///< d_i = V_i^(1/D)
  mutable std::vector<Vec<dim>> end_;    ///< r̂_i: r^k + Δt u^{k+1} for fluid, r^k for the others
  mutable std::vector<Vec<dim>> delta_;  ///< Σ_j of the pair corrections (fluid only)
};

}  // namespace

SchemeEntry tsuruta_khayyer_gotoh_2013_ds() {
  return {{"DS", "dynamic stabilisation", "Tsuruta, Khayyer & Gotoh (2013), Computers & Fluids 82:158-164",
           "formulation §9.5", SchemeRole::velocity_correction,
           {{"isph.schemes.DS", "boolean", "-", "true", "dynamic stabilisation (false: none)"},
            {"isph.ds.alpha", "number", "-", "0.85", "DS acts on pairs closer than alpha · d_ij (formulation §9.5)", {},
             Range{0.0, 1.0, true, false, "a fraction of the particle spacing"}},
            {"isph.ds.relaxation", "number", "-", "1.0", "DS relaxation ω_DS in (0, 1]", {},
             Range{0.0, 1.0, true, false, "a relaxation"}}}},
          make_scheme<TsurutaKhayyerGotoh2013Ds<2>>};
}

}  // namespace isph
