#pragma once
// The complete case schema of the `isph` program: the shared keys (coupling/case/schema.cpp) and
// the keys the particle solver's registered schemes declare (isph/schemes/registry.cpp), and the
// case loaders that read against it.
#include <string>
#include <vector>

#include "coupling/case/case.hpp"

namespace isph {

const CaseSchema &case_schema();

/// Reads and validates a case file against case_schema(), applying `--set` overrides first.
/// Throws CaseError.
Case load_case(const std::string &file, const std::vector<std::string> &overrides = {});
/// The same for YAML text; `file` only labels the messages.
Case load_case_from_text(const std::string &yaml, const std::string &file, const std::vector<std::string> &overrides = {});

}  // namespace isph
