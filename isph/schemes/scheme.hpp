#pragma once
// A published scheme of the Enhanced ISPH step: one file per scheme, named after its paper, holding
// its description (name, method, citation, case keys, default) and its implementation, and
// registered by name in one line of registry.cpp — the pattern of the resistance closures
// (coupling/materials/). A scheme acts at one place of the step (its role); the step calls every
// active scheme of a role there (projection/isph_solver.cpp). Where no scheme of a replacing role is
// active the step uses the default form the role names.
#include <memory>
#include <string_view>
#include <vector>

#include "coupling/case/schema.hpp"
#include "isph/operators/gradient_correction.hpp"
#include "isph/ppe/laplacian.hpp"
#include "isph/step/step_state.hpp"

namespace isph {

enum class SchemeRole {
  divergence_estimate,  ///< ∇·u* in the PPE source; default: density invariance (Shao & Lo 2003)
  ppe_source,           ///< an additive term of the PPE source (formulation §8.2)
  laplacian,            ///< the PPE Laplacian; default: Morris et al. (1997)
  gradient_correction,  ///< L_i of the pressure gradient; default: none (L = I)
  velocity_correction,  ///< applied after the corrector (formulation §11 step 8)
};

const char *to_string(SchemeRole role);

struct SchemeInfo {
  std::string_view name;         ///< registry name, as in isph.schemes.<name>
  std::string_view method;       ///< what it is, in a few words
  std::string_view citation;     ///< the paper
  std::string_view formulation;  ///< where the design notes give its SPH form
  SchemeRole role;
  /// Its case keys. The first switches it: a boolean, or a number that is 0 when off.
  std::vector<KeySpec> keys;
};

/// The two position states of a step (formulation §11): r^k, and r* after the predictor.
enum class PositionState { k, star };

template <int dim>
class Scheme {
 public:
  virtual ~Scheme() = default;

  /// State k, after the kernel sums and before the predictor (formulation §11 step 3): keep what
  /// the scheme needs from r^k, u^k.
  virtual void at_state_k(const StepView<dim> &) {}
  /// Whether the scheme reads KernelSums::divergence at state k (in at_state_k) or at state * (in
  /// estimate_divergence or add_source): the kernel-sum pass forms it only where it is read.
  virtual bool reads_divergence(PositionState) const { return false; }
  /// divergence_estimate: write ∇·u* of every particle (0 for non-fluid particles).
  virtual void estimate_divergence(const StepView<dim> &, std::vector<double> &) const {}
  /// ppe_source: add the scheme's term to source.rhs at fluid particles (and to source.open_only
  /// the part a closed body of water cannot satisfy).
  virtual void add_source(const StepView<dim> &, PpeSource &) const {}
  // The operator-form roles return a value the step's pair and particle loops inline (a virtual
  // call per particle for the gradient correction cost 11 % of the kernel sums' instructions).
  /// laplacian: the pair coefficient of the PPE Laplacian.
  virtual LaplacianCoefficient<dim> laplacian(const StepContext<dim> &context) const {
    return LaplacianCoefficient<dim>::morris(context.kernel);
  }
  /// gradient_correction: the correction L_i of B_i the kernel sums apply.
  virtual GradientCorrection<dim> gradient_correction() const { return {}; }
  /// velocity_correction: correct the fluid velocities u^{k+1} (particles hold r^k positions in
  /// state.prediction.x_old and u^{k+1} in u).
  virtual void correct_velocities(const StepView<dim> &, std::vector<Vec<dim>> &) const {}
};

/// One registry row: the description and how to make the scheme for a case.
struct SchemeEntry {
  SchemeInfo info;
  /// Whether the case switches it on (from its first key).
  bool active(const SchemeSettings &settings) const;
  std::unique_ptr<Scheme<2>> (*make_2d)(const SchemeSettings &settings, const StepContext<2> &context);
};

}  // namespace isph
