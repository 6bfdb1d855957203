#pragma once
// The registered schemes (one line each in registry.cpp) and what the rest of the program takes
// from them: the case keys they contribute to the schema, and the active ones for a case.
#include <memory>
#include <string>
#include <vector>

#include "isph/schemes/scheme.hpp"

namespace isph {

/// Every registered scheme, in registry order: the order in which the schemes of one role act
/// (it fixes the order in which PPE source terms are summed, so it is part of the results).
const std::vector<SchemeEntry> &scheme_registry();

/// Whether the step calls one scheme of the role (it replaces the role's default), not all of them.
bool replaces_default(SchemeRole role);
/// Refuses a case that switches on two schemes of a role that takes one (CaseError at the second's
/// switch key).
void check_scheme_roles(const Case &c);

/// The case keys of all registered schemes, in registry order.
std::vector<KeySpec> scheme_case_keys();
/// Their table in docs/case-format.md (| key | type | unit | default | meaning |).
std::string scheme_keys_markdown();

/// Makes an entry's factory from a scheme class constructible from (settings, context).
template <typename S>
std::unique_ptr<Scheme<2>> make_scheme(const SchemeSettings &settings, const StepContext<2> &context) {
  return std::make_unique<S>(settings, context);
}

/// The active schemes of a case, made once for a run.
template <int dim>
class SchemeSet {
 public:
  SchemeSet(const SchemeSettings &settings, const StepContext<dim> &context);

  /// The active scheme of a replacing role (divergence_estimate, laplacian, gradient_correction), or null.
  const Scheme<dim> *only(SchemeRole role) const;
  /// Calls f(scheme) for every active scheme of the role, in registry order.
  template <typename F>
  void for_each(SchemeRole role, F &&f) const {
    for (const Active &a : active_)
      if (a.entry->info.role == role) f(*a.scheme);
  }
  /// Calls f(scheme) for every active scheme.
  template <typename F>
  void for_all(F &&f) {
    for (Active &a : active_) f(*a.scheme);
  }
  /// Whether some active scheme reads the velocity divergence at the state.
  bool read_divergence(PositionState state) const {
    for (const Active &a : active_)
      if (a.scheme->reads_divergence(state)) return true;
    return false;
  }

 private:
  struct Active {
    const SchemeEntry *entry;
    std::unique_ptr<Scheme<dim>> scheme;
  };
  std::vector<Active> active_;
};

}  // namespace isph
