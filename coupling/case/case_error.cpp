#include "coupling/case/case_error.hpp"

#include <cstdio>

namespace isph {

std::string one_line(const std::string &text) {
  std::string s;
  for (const char c : text) {
    const auto ch = static_cast<unsigned char>(c);
    if (ch < 0x20 || ch == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", ch);
      s += b;
    } else {
      s += c;
    }
  }
  return s;
}

std::string format_case_error(const CaseLocation &where, const std::string &key_path,
                              const std::string &message) {
  std::string s = where.file;
  if (!where.override_text.empty())
    s += ": --set " + where.override_text;
  else if (where.line > 0)
    s += ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
  s += ": ";
  if (!key_path.empty()) s += key_path + ": ";
  return one_line(s + message);
}

CaseError::CaseError(CaseLocation where, std::string key_path, std::string message)
    : std::runtime_error(format_case_error(where, key_path, message)),
      where_(std::move(where)),
      key_path_(std::move(key_path)),
      message_(std::move(message)) {}

}  // namespace isph
