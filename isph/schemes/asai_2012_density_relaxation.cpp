// The density-invariance relaxation of Asai, Aly, Sonoda & Sakai (2012), J. Appl. Math. 2012:139583
// [derived for porous media]: the static term −γ ε_i^k/Δt added to the PPE source relaxes the
// density deviation ε (formulation §8.4) over ~1/γ steps. ECS is dynamic — it vanishes once the
// particles stop — so a volume error left by the flow is never removed: water entering a porous zone
// must expand to V_0/φ within the few steps it takes to cross the 2h band, and the rate source
// (1/φ)Dφ/Dt does that with a first-order time error; after a filling the layer stood 7 % compressed
// (Γ/Γ_lat = 1.07) and the level 0.6 d_0 low. Only at particles whose full support measures ε
// (λ_min ≥ full_support_eigenvalue). A body of water without a free surface cannot change its
// volume, so there the term is dropped (ppe/floating_components.cpp): a uniform ε (the kernel sum of
// a slightly non-square lattice) would otherwise be an incompatible source.
#include "isph/schemes/registry.hpp"

namespace isph {

namespace {

template <int dim>
class Asai2012DensityRelaxation final : public Scheme<dim> {
 public:
  Asai2012DensityRelaxation(const SchemeSettings &settings, const StepContext<dim> &)
      : gamma_(settings.number("isph.schemes.density_relaxation")) {}

  void add_source(const StepView<dim> &v, PpeSource &source) const override {
    const ParticleSet<dim> &p = v.particles;
    const StepState<dim> &s = v.state;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::fluid && s.surface.has_equation(i) &&
          s.sums.lambda_min[i] >= full_support_eigenvalue) {
        const double relaxation = -gamma_ * s.deviation_k[i] / s.dt;
        source.open_only[i] = relaxation;
        source.rhs[i] += relaxation;
      }
  }

 private:
  double gamma_;
};

}  // namespace

SchemeEntry asai_2012_density_relaxation() {
  return {{"density_relaxation", "density-invariance relaxation",
           "Asai, Aly, Sonoda & Sakai (2012), J. Appl. Math. 2012:139583", "docs/validation.md §4",
           SchemeRole::ppe_source,
           {{"isph.schemes.density_relaxation", "number", "-", "0",
             "γ of the density-invariance relaxation −γ ε_i/Δt added to the PPE source at full-support particles "
             "(0: none); 0.01 for water entering a dry porous zone (the unsaturated filling settles 7 % compressed "
             "without it); at most 0.1",
             {}, Range{0.0, 0.1, false, false, "a relaxation coefficient", "(0.05 already blows up the filling case)"}}}},
          make_scheme<Asai2012DensityRelaxation<2>>};
}

}  // namespace isph
