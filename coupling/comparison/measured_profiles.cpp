#include "coupling/comparison/measured_profiles.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "coupling/case/case_error.hpp"

namespace isph {

namespace {

/// The line as the message shows it: on one line, at most 60 characters.
std::string shown(const std::string &line) { return line.size() > 60 ? one_line(line.substr(0, 60)) + "…" : one_line(line); }

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

MeasuredProfile read_measured_profile(const std::filesystem::path &file, double time) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw DataError(name + ": no such data file");
  std::ifstream in(file);
  if (!in) throw DataError(name + ": cannot be read");
  MeasuredProfile profile{time, file, {}};
  std::string line;
  for (int number_of_line = 1; std::getline(in, line); ++number_of_line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double x = NAN, eta = NAN;
    std::string rest;
    if (!(fields >> x >> eta) || (fields >> rest) || !std::isfinite(x) || !std::isfinite(eta))
      throw DataError(name + ":" + std::to_string(number_of_line) + ": expected two finite numbers \"x eta\" [m], found \"" +
                      shown(line) + "\"");
    if (!profile.points.empty() && x < profile.points.back().x() - profile_face_allowance)
      throw DataError(name + ":" + std::to_string(number_of_line) + ": x = " + number(x) + " m after " +
                      number(profile.points.back().x()) + " m: the points must run in increasing x (a step back of " +
                      "at most " + number(1e3 * profile_face_allowance) + " mm is read as a vertical face)");
    profile.points.emplace_back(x, eta);
  }
  if (in.bad()) throw DataError(name + ": read error");
  if (profile.points.empty()) throw DataError(name + ": no data points (expected lines \"x eta\" after the '#' header)");
  return profile;
}

double interpolate_profile(const MeasuredProfile &profile, double x) {
  const std::vector<Vec2> &p = profile.points;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    const double a = p[k].x(), b = p[k + 1].x();
    if (a <= x && x <= b) return b > a ? p[k].y() + (p[k + 1].y() - p[k].y()) * (x - a) / (b - a) : p[k].y();
  }
  if (p.size() == 1 && x == p.front().x()) return p.front().y();
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace isph
