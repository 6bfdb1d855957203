#include "isph/setup/case_schema.hpp"

#include "isph/schemes/registry.hpp"

namespace isph {

const CaseSchema &case_schema() {
  static const CaseSchema schema = shared_case_schema().extended(scheme_case_keys());
  return schema;
}

Case load_case(const std::string &file, const std::vector<std::string> &overrides) {
  Case c = load_case(file, overrides, case_schema());
  check_scheme_roles(c);
  return c;
}

Case load_case_from_text(const std::string &yaml, const std::string &file, const std::vector<std::string> &overrides) {
  Case c = load_case_from_text(yaml, file, overrides, case_schema());
  check_scheme_roles(c);
  return c;
}

}  // namespace isph
