// HL — the higher-order Laplacian of Khayyer & Gotoh (2010), Appl. Ocean Res. 32:124–131, in the
// SPH form of formulation §9.2: c_ij = C_HL V_j f(r_ij), f = W'' + (D − 3) W'/r (2-D: ≥ 0, an
// M-matrix PPE). For a normalised kernel with W'(2h) = 0 the sum tends to 2∇²p, so C_HL = 1/2
// (continuum, the default); `lattice` calibrates C_HL on the clear-water lattice (formulation §6.4);
// `mps` keeps the MPS factor 1 — the naive port that doubles the Laplacian and halves the pressure
// (formulation §9.2.2), kept only to demonstrate it. Without HL the PPE uses Morris's form.
#include "isph/schemes/registry.hpp"

namespace isph {

namespace {

template <int dim>
class KhayyerGotoh2010Hl final : public Scheme<dim> {
 public:
  KhayyerGotoh2010Hl(const SchemeSettings &settings, const StepContext<dim> &context) {
    const std::string &normalisation = settings.choice("isph.hl_normalisation");
    factor_ = normalisation == "lattice" ? context.clear_water.hl_calibration() : normalisation == "mps" ? 1.0 : 0.5;
  }

  LaplacianCoefficient<dim> laplacian(const StepContext<dim> &context) const override {
    return LaplacianCoefficient<dim>::higher_order(context.kernel, factor_);
  }

 private:
  double factor_;  ///< C_HL
};

}  // namespace

SchemeEntry khayyer_gotoh_2010_hl() {
  return {{"HL", "higher-order Laplacian", "Khayyer & Gotoh (2010), Appl. Ocean Res. 32:124-131", "formulation §9.2",
           SchemeRole::laplacian,
           {{"isph.schemes.HL", "boolean", "-", "true", "higher-order Laplacian (false: Morris form)"},
            {"isph.hl_normalisation", "choice", "-", "continuum",
             "HL factor C_HL: continuum (1/2), lattice (calibrated at h/d_0) or mps (1, the naive port; formulation "
             "§9.2.2)",
             "continuum|lattice|mps"}}},
          make_scheme<KhayyerGotoh2010Hl<2>>};
}

}  // namespace isph
