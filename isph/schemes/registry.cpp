#include "isph/schemes/registry.hpp"

#include <sstream>

namespace isph {

// The registered schemes, one line each: the function the scheme's file defines. Adding a scheme is
// its file and one line here (docs/architecture.md).
#define ISPH_FOR_EACH_SCHEME(X)         \
  X(khayyer_gotoh_2009_hs)              \
  X(khayyer_gotoh_2010_hl)              \
  X(khayyer_gotoh_2011_ecs)             \
  X(khayyer_gotoh_2011_gc)              \
  X(tsuruta_khayyer_gotoh_2013_ds)      \
  X(asai_2012_density_relaxation)

#define ISPH_DECLARE_SCHEME(f) SchemeEntry f();
ISPH_FOR_EACH_SCHEME(ISPH_DECLARE_SCHEME)
#undef ISPH_DECLARE_SCHEME

const std::vector<SchemeEntry> &scheme_registry() {
#define ISPH_LIST_SCHEME(f) f(),
  static const std::vector<SchemeEntry> registry{ISPH_FOR_EACH_SCHEME(ISPH_LIST_SCHEME)};
#undef ISPH_LIST_SCHEME
  return registry;
}

std::vector<KeySpec> scheme_case_keys() {
  std::vector<KeySpec> keys;
  for (const SchemeEntry &e : scheme_registry()) keys.insert(keys.end(), e.info.keys.begin(), e.info.keys.end());
  return keys;
}

std::string scheme_keys_markdown() {
  std::ostringstream out;
  out << "| key | type | unit | default | meaning |\n|---|---|---|---|---|\n";
  for (const KeySpec &k : scheme_case_keys())
    out << "| `" << k.path << "` | " << k.type << " | " << k.unit << " | `" << k.default_value << "` | " << k.meaning << " |\n";
  return out.str();
}

const char *to_string(SchemeRole role) {
  switch (role) {
    case SchemeRole::divergence_estimate: return "divergence estimate";
    case SchemeRole::ppe_source: return "PPE source term";
    case SchemeRole::laplacian: return "PPE Laplacian";
    case SchemeRole::gradient_correction: return "gradient correction";
    case SchemeRole::velocity_correction: return "velocity correction";
  }
  return "?";
}

bool replaces_default(SchemeRole role) {
  return role == SchemeRole::divergence_estimate || role == SchemeRole::laplacian ||
         role == SchemeRole::gradient_correction;
}

void check_scheme_roles(const Case &c) {
  for (const SchemeEntry &e : scheme_registry()) {
    if (!replaces_default(e.info.role) || !e.active(c.isph.schemes)) continue;
    for (const SchemeEntry &other : scheme_registry()) {
      if (&other == &e) break;
      if (other.info.role == e.info.role && other.active(c.isph.schemes))
        c.fail(std::string(e.info.keys.front().path), std::string(e.info.name) + " and " + std::string(other.info.name) +
                                                          " both provide the " + to_string(e.info.role) +
                                                          " and the step takes one; switch one off");
    }
  }
}

bool SchemeEntry::active(const SchemeSettings &settings) const {
  const KeySpec &switch_key = info.keys.front();
  return switch_key.type == "boolean" ? settings.boolean(switch_key.path) : settings.number(switch_key.path) != 0.0;
}

template <int dim>
SchemeSet<dim>::SchemeSet(const SchemeSettings &settings, const StepContext<dim> &context) {
  static_assert(dim == 2, "the schemes are registered for 2-D (SchemeEntry::make_2d)");
  for (const SchemeEntry &e : scheme_registry())
    if (e.active(settings)) active_.push_back({&e, e.make_2d(settings, context)});
}

template <int dim>
const Scheme<dim> *SchemeSet<dim>::only(SchemeRole role) const {
  for (const Active &a : active_)
    if (a.entry->info.role == role) return a.scheme.get();
  return nullptr;
}

template class SchemeSet<2>;

}  // namespace isph
