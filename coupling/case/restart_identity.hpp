#pragma once
// What a checkpoint must share with the case it restarts (issue 12, class 4): every key of the case
// after the `--set` overrides, flattened to sorted "key.path=value" lines with numbers written in one
// form, except the keys a restart may change — how far to run and how often to write, when to call
// the run steady, and what the run is compared with.
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace isph {

/// The sorted "key.path=value" lines of the tree, the restart-free keys left out.
std::vector<std::string> restart_identity(const YAML::Node &root);

/// The keys that may change between a run and its restart, as documented.
const std::vector<std::string> &restart_free_keys();

/// The first key whose line differs between a checkpoint's identity and a case's: its path, the
/// checkpoint's value and the case's ("" where the key is absent on that side); nullopt if equal.
struct IdentityDifference {
  std::string key, checkpoint_value, case_value;
};
std::optional<IdentityDifference> first_difference(const std::vector<std::string> &checkpoint,
                                                   const std::vector<std::string> &this_case);

}  // namespace isph
