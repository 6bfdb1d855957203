// ECS — the error-compensating source of Khayyer & Gotoh (2011), J. Comput. Phys. 230:3093–3118, in
// the SPH form of formulation §9.3 with the deviation ε_i = Γ_i/Γ_lat(φ_i) − 1 of formulation §8.4,
// both at the start of the step:
//
//     S_i = −(1/ρ_0) [ α_i ⟨Dρ/Dt⟩_i + β_i ρ_0 ε_i/Δt ],   α_i = |ε_i|,  β_i = (Δt/ρ_0) |⟨Dρ/Dt⟩_i|
//         = |ε_i| (∇·u)_i − |(∇·u)_i| ε_i ,                  using ⟨Dρ/Dt⟩/ρ_0 = −∇·u.
//
// The coefficients are dynamic: S vanishes where the particles are at the reference spacing or at
// rest. Sign: a compressed particle (ε > 0) moving apart more slowly gets S < 0, i.e. repulsion.
#include <cmath>
#include <stdexcept>

#include "isph/schemes/registry.hpp"

namespace isph {

namespace {

template <int dim>
class KhayyerGotoh2011Ecs final : public Scheme<dim> {
 public:
  KhayyerGotoh2011Ecs(const SchemeSettings &, const StepContext<dim> &) {}

  bool reads_divergence(PositionState state) const override { return state == PositionState::k; }

  void at_state_k(const StepView<dim> &v) override {
    if (v.state.sums.divergence.size() != v.particles.size())
      throw std::logic_error("ECS: the kernel sums of state k carry no divergence");
    divergence_k_ = v.state.sums.divergence;  // ∇·u^k, formed with the kernel sums of state k
  }

  void add_source(const StepView<dim> &v, PpeSource &source) const override {
    const std::vector<double> &epsilon = v.state.deviation_k;
    for (std::size_t i = 0; i < v.particles.size(); ++i)
      if (v.particles.kind[i] == ParticleKind::fluid)
        source.rhs[i] += std::abs(epsilon[i]) * divergence_k_[i] - std::abs(divergence_k_[i]) * epsilon[i];
  }

 private:
  std::vector<double> divergence_k_;  ///< (∇·u)^k
};

}  // namespace

SchemeEntry khayyer_gotoh_2011_ecs() {
  return {{"ECS", "error-compensating source", "Khayyer & Gotoh (2011), J. Comput. Phys. 230:3093-3118",
           "formulation §9.3", SchemeRole::ppe_source,
           {{"isph.schemes.ECS", "boolean", "-", "true", "error-compensating source (false: none)"}}},
          make_scheme<KhayyerGotoh2011Ecs<2>>};
}

}  // namespace isph
