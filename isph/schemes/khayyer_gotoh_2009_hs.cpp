// HS — the higher-order source of Khayyer & Gotoh (2009), Coastal Eng. 56:419–440, in the SPH form
// of formulation §9.1: the PPE source's estimate of ∇·u* is the time derivative of the summation
// density written with the pair velocities (operators/velocity_divergence.hpp),
//
//     ∇·u*_i ≈ −(1/ρ_0) ⟨Dρ/Dt⟩*_i = Σ_j V_j F_ij e_ij · (u*_j − u*_i),
//
// rather than a density difference. Without it the step uses the density-invariance source of
// Shao & Lo (2003), −(Γ*_i/Γ_lat − 1)/Δt (ppe/ppe_source.cpp).
#include <stdexcept>

#include "isph/schemes/registry.hpp"

namespace isph {

namespace {

template <int dim>
class KhayyerGotoh2009Hs final : public Scheme<dim> {
 public:
  KhayyerGotoh2009Hs(const SchemeSettings &, const StepContext<dim> &) {}

  bool reads_divergence(PositionState state) const override { return state == PositionState::star; }

  void estimate_divergence(const StepView<dim> &v, std::vector<double> &divergence) const override {
    if (v.state.sums.divergence.size() != v.particles.size())
      throw std::logic_error("HS: the kernel sums of state * carry no divergence");
    divergence = v.state.sums.divergence;  // ∇·u*, formed with the kernel sums of state *
  }
};

}  // namespace

SchemeEntry khayyer_gotoh_2009_hs() {
  return {{"HS", "higher-order source", "Khayyer & Gotoh (2009), Coastal Eng. 56:419-440", "formulation §9.1",
           SchemeRole::divergence_estimate,
           {{"isph.schemes.HS", "boolean", "-", "true",
             "higher-order source (false: the density-invariance source of Shao & Lo 2003)"}}},
          make_scheme<KhayyerGotoh2009Hs<2>>};
}

}  // namespace isph
