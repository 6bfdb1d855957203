#include "isph/app/schemes_command.hpp"

#include "isph/app/exit_codes.hpp"
#include "isph/schemes/registry.hpp"

namespace isph {

int list_schemes(bool markdown, std::ostream &out) {
  if (markdown) {
    out << scheme_keys_markdown();
    return exit_code::ok;
  }
  for (const SchemeEntry &e : scheme_registry()) {
    const SchemeInfo &i = e.info;
    out << i.name << "  " << i.method << " (" << to_string(i.role) << ")\n"
        << "    " << i.citation << "; " << i.formulation << "\n";
    for (const KeySpec &k : i.keys) out << "    " << k.path << " = " << k.default_value << "   " << k.meaning << "\n";
  }
  return exit_code::ok;
}

}  // namespace isph
