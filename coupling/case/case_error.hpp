#pragma once
// The one error a case file can produce: where (file:line:col, or the --set override), which key
// (its full path) and what was expected versus found. Printed as one line; the CLI exits with 2.
#include <stdexcept>
#include <string>

namespace isph {

struct CaseLocation {
  std::string file;
  int line = 0;    ///< 1-based; 0 = unknown
  int column = 0;  ///< 1-based
  std::string override_text;  ///< non-empty if the value came from `--set key=value`
};

class CaseError : public std::runtime_error {
 public:
  CaseError(CaseLocation where, std::string key_path, std::string message);

  const CaseLocation &where() const { return where_; }
  const std::string &key_path() const { return key_path_; }
  const std::string &message() const { return message_; }

 private:
  CaseLocation where_;
  std::string key_path_;
  std::string message_;
};

/// The length of the well-formed UTF-8 sequence that starts at text[i], or 0 if none does.
std::size_t utf8_sequence_length(const std::string &text, std::size_t i);

/// Text as it may be printed on one line: control characters (a line break, a NUL) and bytes
/// that are not UTF-8 as \xNN.
std::string one_line(const std::string &text);

/// "FILE:LINE:COL: key.path: message" (or "FILE: --set k=v: key.path: message"), on one line
/// whatever the file, the override or the message hold.
std::string format_case_error(const CaseLocation &where, const std::string &key_path,
                              const std::string &message);

}  // namespace isph
