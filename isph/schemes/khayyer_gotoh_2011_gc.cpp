// GC — the gradient correction of Khayyer & Gotoh (2011), J. Comput. Phys. 230:3093–3118, in the SPH
// form of formulation §9.4: L_i = B_i⁻¹ with B_i = Σ_j V_j F_ij r_ij e_ij ⊗ e_ij (operators/
// kernel_sums.hpp), so the pressure gradient ⟨∇p⟩_i = L_i Σ_j V_j (p_j − p_i) F_ij e_ij is exact for
// linear p (formulation §10.3). Without it the gradient is under-estimated by 1 − B_xx, 3.6 % in the
// 2-D porous interior: mandatory in porous regions (formulation §9.4). Where B_i is ill-conditioned
// (λ_min(B_i) below `isph.gc_min_eigenvalue`: free surface, splashes) L_i falls back to I; the
// inverse itself is operators/gradient_correction.hpp, inlined by the kernel-sum loop.
#include "isph/schemes/registry.hpp"

namespace isph {

namespace {

template <int dim>
class KhayyerGotoh2011Gc final : public Scheme<dim> {
 public:
  KhayyerGotoh2011Gc(const SchemeSettings &settings, const StepContext<dim> &)
      : min_eigenvalue_(settings.number("isph.gc_min_eigenvalue")) {}

  GradientCorrection<dim> gradient_correction() const override { return {true, min_eigenvalue_}; }

 private:
  double min_eigenvalue_;
};

}  // namespace

SchemeEntry khayyer_gotoh_2011_gc() {
  return {{"GC", "gradient correction", "Khayyer & Gotoh (2011), J. Comput. Phys. 230:3093-3118", "formulation §9.4",
           SchemeRole::gradient_correction,
           {{"isph.schemes.GC", "boolean", "-", "true", "gradient correction (false: uncorrected gradient)"},
            {"isph.gc_min_eigenvalue", "number", "-", "0.3",
             "GC is used only where λ_min(B_i) reaches this (formulation §9.4)", {},
             Range{0.0, 1.0, false, true, "an eigenvalue threshold"}}}},
          make_scheme<KhayyerGotoh2011Gc<2>>};
}

}  // namespace isph
