#pragma once
// How the comparison tables and reports write numbers: six significant digits, "nan" in CSV and
// null in JSON where there is no value; the reports' own formats.
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace isph {

/// printf-formatted for the reports; `missing` where there is no value.
inline std::string report_number(double v, const char *format, const char *missing = "n/a") {
  if (!std::isfinite(v)) return missing;
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

inline std::string csv_number(double v) { return report_number(v, "%.6g", "nan"); }

inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace isph
