#include "coupling/case/case_error.hpp"

#include <cstdio>

namespace isph {

std::size_t utf8_sequence_length(const std::string &text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
  if (extra < 0 || i + extra >= text.size()) return 0;
  for (int k = 1; k <= extra; ++k)
    if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return 0;
  return static_cast<std::size_t>(1 + extra);
}

std::string one_line(const std::string &text) {
  std::string s;
  for (std::size_t i = 0; i < text.size();) {
    const auto ch = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0 || ch < 0x20 || ch == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", ch);
      s += b;
      ++i;
    } else {
      s.append(text, i, n);
      i += n;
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
