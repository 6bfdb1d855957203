#pragma once
// What a case file may not use of YAML, checked on the text before it is loaded: anchors and
// aliases (a shared node has one location, so an error inside an alias would point at its
// anchor, and a `--set` through it would change both places) and quoted values that run past
// the end of their line (YAML allows them, so an unclosed quote would swallow the following keys
// and the error would surface far below it), and a second document. The pass also bounds yaml-cpp
// 0.7's document loop, which repeats forever on a token it cannot place.
#include <string>

#include "coupling/case/case_tree.hpp"

namespace isph {

/// Throws CaseError at the first anchor, alias, unclosed quote or second document; YAML syntax errors as
/// "invalid YAML: …" at the parser's mark.
void check_yaml_restrictions(const std::string &yaml, const CaseSource &source);

}  // namespace isph
