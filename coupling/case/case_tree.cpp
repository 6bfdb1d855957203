#include "coupling/case/case_tree.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>


namespace isph {

namespace {

std::string join(const std::string &parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

bool is_prefix_path(const std::string &prefix, const std::string &path) {
  return path == prefix || (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 &&
                            path[prefix.size()] == '.');
}

std::string quote_list(const std::vector<std::string> &items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s;
}

std::size_t edit_distance(const std::string &a, const std::string &b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// yaml-cpp converts some non-numbers (".inf", ".nan") to doubles; a case wants finite values.
bool parse_number(const YAML::Node &node, double &value) {
  if (!node.IsScalar()) return false;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception &) {
    return false;
  }
  return std::isfinite(value);
}

}  // namespace

std::string did_you_mean(const std::string &word, const std::vector<std::string> &candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string &c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

CaseLocation CaseSource::locate(const std::string &path, const YAML::Mark &mark) const {
  CaseLocation where{file, 0, 0, {}};
  std::size_t longest = 0;  // the innermost override holding the path speaks for it
  for (const auto &[overridden, text] : overrides)
    if (is_prefix_path(overridden, path) && overridden.size() >= longest) {
      where.override_text = text;
      longest = overridden.size();
    }
  if (!where.override_text.empty()) return where;
  if (!mark.is_null()) {
    where.line = mark.line + 1;
    where.column = mark.column + 1;
  }
  return where;
}

Field::Field(CaseSource &source, YAML::Node node, std::string path, std::string pattern, YAML::Mark key_mark)
    : source_(&source), node_(std::move(node)), path_(std::move(path)), pattern_(std::move(pattern)),
      key_mark_(key_mark) {}

std::string Field::name() const {
  const auto dot = path_.rfind('.');
  return dot == std::string::npos ? path_ : path_.substr(dot + 1);
}

void Field::fail(const std::string &message) const {
  const YAML::Mark mark = node_.IsDefined() ? node_.Mark() : key_mark_;
  throw CaseError(source_->locate(path_, mark.is_null() ? key_mark_ : mark), path_, message);
}

void Field::fail_at_key(const std::string &message) const {
  throw CaseError(source_->locate(path_, key_mark_.is_null() ? node_.Mark() : key_mark_), path_, message);
}

std::string Field::found() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing";
  if (node_.IsScalar())
    return "'" + (node_.Scalar().size() > 200 ? node_.Scalar().substr(0, 200) + "…" : node_.Scalar()) + "'";
  if (node_.IsMap()) return "a map";
  std::ostringstream s;
  s << "a list of " << node_.size();
  return s.str();
}

Field Field::make_child(std::string_view key, const YAML::Node &node, YAML::Mark key_mark) const {
  return Field(*source_, node, join(path_, key), source_->schema->child_pattern(pattern_, key), key_mark);
}

bool Field::has(std::string_view key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node child = node_[std::string(key)];
  return child.IsDefined();
}

Field Field::section(std::string_view key) const {
  if (source_->schema->child_pattern(pattern_, key).empty())
    throw std::logic_error("case schema has no section '" + join(pattern_, key) + "'");
  YAML::Mark key_mark = node_.IsDefined() ? node_.Mark() : key_mark_;
  if (node_.IsMap())
    for (const auto &entry : node_)
      if (entry.first.Scalar() == key) return make_child(key, entry.second, entry.first.Mark());
  return make_child(key, YAML::Node(YAML::NodeType::Undefined), key_mark);
}

Field Field::get(std::string_view key) const {
  const std::string pattern = source_->schema->child_pattern(pattern_, key);
  const KeySpec *spec = source_->schema->find(pattern);
  if (!spec) throw std::logic_error("case schema has no key '" + join(pattern_, key) + "'");
  Field child = section(key);
  source_->consumed.insert(child.path_);
  if (child.node_.IsDefined()) {
    source_->locations[child.path_] = source_->locate(child.path_, child.node_.Mark());
    return child;
  }
  source_->locations[child.path_] = source_->locate(child.path_, key_mark_);
  const std::string_view d = spec->default_value;
  if (d == "required") {
    // Point at the enclosing map: the line where the key should have been.
    const YAML::Mark where = !key_mark_.is_null() ? key_mark_ : node_.Mark();
    throw CaseError(source_->locate(child.path_, where), child.path_,
                    "missing required key (" + std::string(spec->meaning) + ")");
  }
  if (d == "auto" || d == "none" || d == "closure default") return child;  // undefined
  child.node_ = YAML::Load(std::string(d));
  return child;
}

std::vector<Field> Field::entries() const {
  std::vector<Field> out;
  if (!node_.IsMap()) return out;
  if (node_.size() > max_entries)
    fail("expected at most " + std::to_string(max_entries) + " entries, found " + std::to_string(node_.size()) +
         " (the limit of a case; merge entries that share their settings)");
  for (const auto &entry : node_) {
    // Names become key-path components (`--set regions.dam.polygon=...`): no dots or spaces.
    const std::string &name = entry.first.Scalar();
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                            std::string::npos)
      throw CaseError(source_->locate(join(path_, name), entry.first.Mark()), join(path_, name),
                      "expected a name of letters, digits, '_' or '-', found '" + name + "'");
    out.push_back(make_child(name, entry.second, entry.first.Mark()));
    source_->locations[out.back().path_] = source_->locate(out.back().path_, entry.first.Mark());
    if (source_->schema->find(out.back().pattern_)) source_->consumed.insert(out.back().path_);
  }
  return out;
}

double Field::number() const {
  double v;
  if (!parse_number(node_, v)) fail("expected a number, found " + found());
  return v;
}

double Field::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail("expected a positive number, found " + found());
  return v;
}

double Field::nonnegative() const {
  const double v = number();
  if (v < 0.0) fail("expected a number >= 0, found " + found());
  return v;
}

int Field::integer(int min_value, int max_value) const {
  long long v = 0;
  bool ok = node_.IsScalar();
  if (ok) {
    try {
      v = node_.as<long long>();
    } catch (const YAML::Exception &) {
      ok = false;
    }
  }
  if (!ok || v < min_value || v > max_value)
    fail("expected an integer in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "], found " + found());
  return static_cast<int>(v);
}

bool Field::boolean() const {
  bool v = false;
  bool ok = node_.IsScalar();
  if (ok) {
    try {
      v = node_.as<bool>();
    } catch (const YAML::Exception &) {
      ok = false;
    }
  }
  if (!ok) fail("expected true or false, found " + found());
  return v;
}

namespace {
/// Whether `s` is well-formed UTF-8 without control characters (names end up in JSON and paths).
bool is_text(const std::string &s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0 || c < 0x20 || c == 0x7f) return false;
    i += n;
  }
  return true;
}
}  // namespace

std::string Field::string() const {
  if (!node_.IsScalar()) fail("expected a string, found " + found());
  if (!is_text(node_.Scalar())) fail("expected UTF-8 text without control characters, found " + found());
  return node_.Scalar();
}

std::string Field::choice(const std::vector<std::string> &options) const {
  const std::string v = string();
  if (std::find(options.begin(), options.end(), v) != options.end()) return v;
  std::string message = "expected one of " + quote_list(options) + ", found " + found();
  const std::string guess = did_you_mean(v, options);
  if (!guess.empty()) message += " (did you mean '" + guess + "'?)";
  fail(message);
}

Vec2 Field::point() const {
  if (!node_.IsSequence() || node_.size() != 2) fail("expected a point [x, y], found " + found());
  Vec2 p;
  for (std::size_t i = 0; i < 2; ++i) p[i] = element(i).number();
  return p;
}

std::vector<Vec2> Field::points(std::size_t min_count) const {
  if (!node_.IsSequence())
    fail("expected a list of points [[x, y], ...], found " + found());
  if (node_.size() < min_count)
    fail("expected at least " + std::to_string(min_count) + " points, found " + std::to_string(node_.size()));
  if (node_.size() > max_points)
    fail("expected at most " + std::to_string(max_points) + " points, found " + std::to_string(node_.size()) +
         " (the limit of a case: simplicity is checked for every pair of edges)");
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < node_.size(); ++i) out.push_back(element(i).point());
  return out;
}

Field Field::element(std::size_t index) const {
  const YAML::Node e = node_[index];
  return Field(*source_, e, path_ + "." + std::to_string(index), pattern_, e.Mark());
}

namespace {

void check_map(CaseSource &source, const YAML::Node &map, const std::string &path, const std::string &pattern) {
  std::set<std::string> seen;
  for (const auto &entry : map) {
    const YAML::Node &key = entry.first;
    const std::string key_path = path.empty() ? key.Scalar() : path + "." + key.Scalar();
    auto fail = [&](const std::string &message) {
      throw CaseError(source.locate(key_path, key.Mark()), key_path, message);
    };
    if (!key.IsScalar()) throw CaseError(source.locate(path, key.Mark()), path, "expected a plain key name");
    if (!seen.insert(key.Scalar()).second) fail("duplicate key '" + key.Scalar() + "'");
    const std::string child = source.schema->child_pattern(pattern, key.Scalar());
    if (child.empty()) {
      std::string message = "unknown key '" + key.Scalar() + "'";
      const std::vector<std::string> options = source.schema->children(pattern);
      const std::string guess = did_you_mean(key.Scalar(), options);
      if (!guess.empty())
        message += " (did you mean '" + guess + "'?)";
      else
        message += "; expected one of " + quote_list(options);
      fail(message);
    }
    if (source.schema->find(child)) continue;  // a leaf: its value is checked when it is read
    const YAML::Node &value = entry.second;
    if (!value.IsMap()) {
      const std::vector<std::string> options = source.schema->children(child);
      throw CaseError(source.locate(key_path, value.IsNull() ? key.Mark() : value.Mark()), key_path,
                      options.empty() ? "expected a map of named entries"
                                      : "expected a map with keys " + quote_list(options));
    }
    check_map(source, value, key_path, child);
  }
}

void collect_unread(const CaseSource &source, const YAML::Node &map, const std::string &path,
                    const std::string &pattern, std::vector<std::string> &unread) {
  for (const auto &entry : map) {
    const std::string key_path = path.empty() ? entry.first.Scalar() : path + "." + entry.first.Scalar();
    const std::string child = source.schema->child_pattern(pattern, entry.first.Scalar());
    if (source.schema->find(child)) {
      if (!source.consumed.count(key_path)) unread.push_back(key_path);
    } else if (entry.second.IsMap()) {
      collect_unread(source, entry.second, key_path, child, unread);
    }
  }
}

}  // namespace

void check_keys_against_schema(CaseSource &source, const YAML::Node &root) {
  if (!root.IsMap()) throw CaseError(source.locate("", root.Mark()), "", "expected a YAML map of case keys");
  check_map(source, root, "", "");
}

void check_all_keys_consumed(const CaseSource &source, const YAML::Node &root) {
  std::vector<std::string> unread;
  collect_unread(source, root, "", "", unread);
  if (!unread.empty())
    throw std::logic_error("case loader did not read schema keys: " + quote_list(unread));
}

}  // namespace isph
