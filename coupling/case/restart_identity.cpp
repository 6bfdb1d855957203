#include "coupling/case/restart_identity.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace isph {

namespace {

/// A scalar as one canonical string: a number in %.17g (so 0.02 and 2e-2 are the same key), else
/// the text.
std::string canonical(const std::string &scalar) {
  if (scalar.empty()) return scalar;
  char *end = nullptr;
  const double v = std::strtod(scalar.c_str(), &end);
  if (end && *end == '\0') {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
  }
  return scalar;
}

bool restart_free(const std::string &path) {
  for (const std::string &k : restart_free_keys()) {
    if (path == k) return true;
    if (!k.empty() && k.back() == '.' && path.compare(0, k.size(), k) == 0) return true;  // a whole section
  }
  return false;
}

void flatten(const YAML::Node &node, const std::string &path, std::map<std::string, std::string> &out) {
  if (restart_free(path)) return;
  if (node.IsMap()) {
    for (const auto &entry : node) flatten(entry.second, path.empty() ? entry.first.Scalar() : path + "." + entry.first.Scalar(), out);
  } else if (node.IsSequence()) {
    std::string value = "[";
    for (std::size_t k = 0; k < node.size(); ++k) {
      std::map<std::string, std::string> element;
      flatten(node[k], "", element);
      std::string text;
      if (element.count("")) {
        text = element[""];
      } else {
        for (const auto &[key, v] : element) text += (text.empty() ? "{" : ", ") + key + "=" + v;
        text += "}";
      }
      value += (k ? ", " : "") + text;
    }
    out[path] = value + "]";
  } else if (node.IsScalar()) {
    out[path] = canonical(node.Scalar());
  }
}

}  // namespace

const std::vector<std::string> &restart_free_keys() {
  // Trailing '.': the whole section.
  static const std::vector<std::string> keys{"description",           "isph.end_time", "isph.output_interval",
                                             "isph.checkpoint_interval", "isph.steady_state.", "measured.", "isph.divergence_check_interval",
                                             "reference."};
  return keys;
}

std::vector<std::string> restart_identity(const YAML::Node &root) {
  std::map<std::string, std::string> flat;
  flatten(root, "", flat);
  std::vector<std::string> lines;
  for (const auto &[key, value] : flat) lines.push_back(key + "=" + value);
  return lines;
}

std::optional<IdentityDifference> first_difference(const std::vector<std::string> &a, const std::vector<std::string> &b) {
  const auto split = [](const std::vector<std::string> &lines) {
    std::map<std::string, std::string> m;
    for (const std::string &l : lines) {
      const std::size_t eq = l.find('=');
      m[l.substr(0, eq)] = eq == std::string::npos ? "" : l.substr(eq + 1);
    }
    return m;
  };
  const auto ma = split(a), mb = split(b);
  std::map<std::string, std::pair<std::string, std::string>> differences;
  for (const auto &[k, v] : ma)
    if (!mb.count(k) || mb.at(k) != v) differences[k] = {v, mb.count(k) ? mb.at(k) : ""};
  for (const auto &[k, v] : mb)
    if (!ma.count(k)) differences[k] = {"", v};
  if (differences.empty()) return std::nullopt;
  const auto &[key, values] = *differences.begin();
  return IdentityDifference{key, values.first, values.second};
}

}  // namespace isph
