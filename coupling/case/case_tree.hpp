#pragma once
// Typed, schema-checked access to the YAML tree of a case file (internal to the case loader).
//
// A Field is one node of the tree together with its dotted path, its schema pattern and where it
// came from. Every read goes through the schema (coupling/case/schema.hpp): defaults come from the
// table, a key missing from the table is a programming error, and every failure becomes a
// CaseError that names file, line, column and key path.
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "coupling/case/case_error.hpp"
#include "coupling/case/schema.hpp"
#include "coupling/geometry/vec.hpp"

namespace isph {

/// Where the tree came from: the file and the `--set` overrides applied to it, and the schema it is
/// read against.
struct CaseSource {
  const CaseSchema *schema = nullptr;
  std::string file;
  /// concrete key path (or the section an override created) → "path=value"
  std::map<std::string, std::string> overrides;
  std::set<std::string> consumed;                ///< concrete leaf paths the loader has read
  std::map<std::string, CaseLocation> locations; ///< where each read key was given

  CaseLocation locate(const std::string &path, const YAML::Mark &mark) const;
};

class Field {
 public:
  Field(CaseSource &source, YAML::Node node, std::string path, std::string pattern, YAML::Mark key_mark);

  const std::string &path() const { return path_; }
  const std::string &pattern() const { return pattern_; }
  /// Last path component (the user-chosen name for entries of a map of names).
  std::string name() const;
  /// Present with a value (not missing, not an empty `key:`).
  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  const YAML::Node &yaml() const { return node_; }

  /// Whether the child key is present in the file (or set by an override).
  bool has(std::string_view key) const;
  /// The child leaf `key`, with the schema default if absent. Fails if the key is required and
  /// absent; undefined if absent and the default is auto/none/closure default.
  Field get(std::string_view key) const;
  /// The child map `key` (possibly undefined), for reading nested keys.
  Field section(std::string_view key) const;
  /// Size limits of a case: validation compares every pair of regions and every pair of a
  /// polygon's edges, so these keep `isph check` under a second (docs/hostile-input.md).
  static constexpr std::size_t max_entries = 256;
  static constexpr std::size_t max_points = 4096;
  /// The entries of a map of user-chosen names, in file order (at most max_entries).
  std::vector<Field> entries() const;

  // Conversions of this leaf; each fails with "expected ..., found ...".
  double number() const;
  double positive() const;
  double nonnegative() const;
  /// An integer in [min_value, max_value]: every integer key has a range that fits an int, so no
  /// value is ever cut (0x100000000 is refused, not read as 0).
  int integer(int min_value, int max_value) const;
  bool boolean() const;
  std::string string() const;
  std::string choice(const std::vector<std::string> &options) const;
  Vec2 point() const;
  /// At least min_count and at most max_points points.
  std::vector<Vec2> points(std::size_t min_count) const;
  /// A point of the list by index, for errors that concern one vertex.
  Field element(std::size_t index) const;

  [[noreturn]] void fail(const std::string &message) const;
  /// Fail at this node's key (line of `key:`), e.g. for a missing child.
  [[noreturn]] void fail_at_key(const std::string &message) const;

  /// A textual rendering of the value for messages ("1.7", "[1, 2]", "a map").
  std::string found() const;

 private:
  Field make_child(std::string_view key, const YAML::Node &node, YAML::Mark key_mark) const;

  CaseSource *source_;
  YAML::Node node_;
  std::string path_;
  std::string pattern_;
  YAML::Mark key_mark_;
};

/// Rejects keys that the schema does not list (with a did-you-mean), duplicated keys and maps
/// where the schema has leaves or vice versa. Runs over the whole tree before any value is read.
void check_keys_against_schema(CaseSource &source, const YAML::Node &root);

/// Internal consistency: every schema key present in the tree was read by the loader.
void check_all_keys_consumed(const CaseSource &source, const YAML::Node &root);

/// Closest candidate by edit distance, or empty if none is close.
std::string did_you_mean(const std::string &word, const std::vector<std::string> &candidates);

}  // namespace isph
