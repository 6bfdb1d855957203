#include "coupling/case/overrides.hpp"

#include <cctype>
#include <limits>
#include <vector>

namespace isph {

namespace {
std::vector<std::string> split_path(const std::string &path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

bool is_index(const std::string &s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}
/// The list index an all-digit path component names; any index of ten digits or more is past the
/// end of every list a case holds (and would overflow the conversion).
std::size_t index_of(const std::string &s) { return s.size() > 9 ? std::numeric_limits<std::size_t>::max() : std::stoul(s); }
}  // namespace

void apply_override(YAML::Node &root, const std::string &text, CaseSource &source) {
  const CaseLocation where{source.file, 0, 0, text};
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError(where, "", "expected --set key.path=value");
  const std::string path = text.substr(0, eq);
  const std::string value_text = text.substr(eq + 1);
  const std::vector<std::string> parts = split_path(path);
  for (const std::string &p : parts)
    if (p.empty()) throw CaseError(where, path, "empty component in key path");

  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception &e) {
    throw CaseError(where, path, "the value is not valid YAML: " + e.msg);
  }

  // Walk down, creating maps on the way. Node::reset rebinds the handle; plain assignment would
  // overwrite the tree (yaml-cpp reference semantics).
  YAML::Node current;
  current.reset(root);
  std::string walked, created;  // created: the outermost section this override brings into being
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (i ? "." : "") + parts[i];
    YAML::Node next;
    if (current.IsSequence() && is_index(parts[i])) {
      const std::size_t index = index_of(parts[i]);
      if (index >= current.size())
        throw CaseError(where, walked, "index " + parts[i] + " is past the end of a list of " +
                                           std::to_string(current.size()));
      next.reset(current[index]);
    } else if (current.IsMap() || current.IsNull() || !current.IsDefined()) {
      if (!current.IsMap()) current = YAML::Node(YAML::NodeType::Map);
      next.reset(current[parts[i]]);
      if (!next.IsDefined()) {
        current[parts[i]] = YAML::Node(YAML::NodeType::Map);
        next.reset(current[parts[i]]);
        if (created.empty()) created = walked;
      }
    } else {
      throw CaseError(where, walked, "cannot set a key inside a value");
    }
    current.reset(next);
  }
  const std::string &last = parts.back();
  if (current.IsSequence()) {
    if (!is_index(last) || index_of(last) >= current.size())
      throw CaseError(where, path, "expected an index below " + std::to_string(current.size()));
    current[index_of(last)] = value;
  } else if (current.IsMap() || current.IsNull()) {
    current[last] = value;
  } else {
    throw CaseError(where, path, "cannot set a key inside a value");
  }
  // What is missing or wrong inside a section the override created is the override's doing.
  source.overrides[created.empty() ? path : created] = text;
}

}  // namespace isph
