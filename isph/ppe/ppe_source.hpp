#pragma once
// The right-hand side of the modified PPE (formulation §8.2, the method paper's Eq. 12), per fluid
// particle:
//
//     RHS_i = ⟨∇·u*⟩_i + (1/φ_i) ⟨Dφ/Dt⟩_i + (the source terms of the active schemes),
//
// the divergence estimate from the HS scheme, or without it the density-invariance source of
// Shao & Lo (2003), −(Γ*_i/Γ_lat − 1)/Δt. The porosity term makes ∇·u^{k+1} = −(1/φ) Dφ/Dt: a
// particle entering the medium (Dφ/Dt < 0) expands to V_0/φ (switched off with the volume
// variation). The schemes add ECS and the density relaxation (schemes/).
#include <vector>

namespace isph {

struct PpeSource {
  std::vector<double> rhs;        ///< RHS_i [1/s]
  /// The part of RHS_i only a body of water with a free surface can satisfy (a change of its volume):
  /// removed again where no known pressure reaches (ppe/floating_components.cpp).
  std::vector<double> open_only;
};

template <int dim>
struct StepView;
template <int dim>
class SchemeSet;

template <int dim>
void build_ppe_source(const StepView<dim> &view, const SchemeSet<dim> &schemes, PpeSource &source);

}  // namespace isph
