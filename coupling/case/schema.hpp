#pragma once
// The case-file schema: every key the parser accepts, with its type, unit and default. The reader
// refuses keys that are not listed here and reads listed keys only through this table, so the table
// *is* the accepted key set; docs/case-format.md documents exactly this set (checked by a test).
//
// The shared keys (geometry, materials, boundaries, probes, the particle solver's and the
// reference's settings) are listed in schema.cpp. A solver component may contribute further keys —
// the particle solver's schemes declare theirs in their own files (isph/schemes/) — through
// CaseSchema::extended; the loader reads those generically by type and range into
// IsphSettings::schemes.
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace isph {

/// The admissible values of a number key read generically.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;
  std::string_view what = "a number";  ///< "expected <what> in <interval>"
  std::string_view note = {};          ///< appended to the interval in messages
  bool contains(double v) const { return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max); }
  std::string interval() const;
};

struct KeySpec {
  std::string_view path;           ///< dotted path; `<name>` stands for a user-chosen name
  std::string_view type;           ///< number, integer, boolean, string, choice, point, ...
  std::string_view unit;           ///< SI unit, or "-"
  std::string_view default_value;  ///< "required", "auto", "none" or a YAML value
  std::string_view meaning;
  std::string_view choices = {};   ///< choice keys: the options, separated by '|'
  Range range = {};                ///< number keys: the admissible values
};

class CaseSchema {
 public:
  explicit CaseSchema(std::vector<KeySpec> keys);
  /// This schema with the keys a component contributes (read generically by the loader).
  CaseSchema extended(const std::vector<KeySpec> &contributed) const;

  /// All leaf keys, in documentation order.
  const std::vector<KeySpec> &keys() const { return keys_; }
  /// The contributed keys.
  const std::vector<KeySpec> &contributed() const { return contributed_; }
  /// The entry for a leaf pattern, or nullptr.
  const KeySpec *find(std::string_view pattern) const;
  /// Whether `pattern` is a leaf or an inner map of the schema.
  bool has_prefix(std::string_view pattern) const { return prefixes_.count(pattern) > 0; }
  /// The pattern of `key` below `parent_pattern`: the literal child if the schema has it, else the
  /// `<name>` child if the parent is a map of names, else empty (unknown key).
  std::string child_pattern(std::string_view parent_pattern, std::string_view key) const;
  /// The literal child keys the schema allows below `parent_pattern` (for "did you mean").
  std::vector<std::string> children(std::string_view parent_pattern) const;

 private:
  std::vector<KeySpec> keys_, contributed_;
  std::set<std::string, std::less<>> prefixes_;
};

/// The shared keys, without any contributed by a solver component.
const CaseSchema &shared_case_schema();

}  // namespace isph
