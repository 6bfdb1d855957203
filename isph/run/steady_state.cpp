#include "isph/run/steady_state.hpp"

#include <algorithm>
#include <cmath>

#include "isph/run/run_outputs.hpp"

namespace isph {

ProbeLayout::ProbeLayout(const Case &c) : names(probe_columns(c)) {
  values = c.probe_points.size() + c.gauge_stations.size();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == "V_out") v_out = k;
    if (names[k] == "V_in") v_in = k;
  }
}

ColumnStatistics column_statistics(const std::vector<std::vector<double>> &rows, std::size_t column, double from,
                                   double to) {
  // the records are in time order: the window is one contiguous range
  const auto begin = std::lower_bound(rows.begin(), rows.end(), from,
                                      [](const std::vector<double> &r, double t) { return r.front() < t; });
  const auto end = std::upper_bound(begin, rows.end(), to, [](double t, const std::vector<double> &r) { return t < r.front(); });
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (auto r = begin; r != end; ++r)
    if (std::isfinite((*r)[column])) sum += (*r)[column], ++n;
  if (n == 0) return {NAN, NAN, 0};
  const double mean = sum / static_cast<double>(n);
  for (auto r = begin; r != end; ++r)
    if (std::isfinite((*r)[column])) sum2 += ((*r)[column] - mean) * ((*r)[column] - mean);
  return {mean, std::sqrt(sum2 / static_cast<double>(n)), n};
}

namespace {

/// The row whose time is nearest to t.
const std::vector<double> &row_near(const std::vector<std::vector<double>> &rows, double t) {
  auto it = std::lower_bound(rows.begin(), rows.end(), t, [](const std::vector<double> &r, double v) { return r.front() < v; });
  if (it == rows.end()) return rows.back();
  if (it != rows.begin() && t - (it - 1)->front() < it->front() - t) --it;
  return *it;
}

}  // namespace

double mean_discharge(const std::vector<std::vector<double>> &rows, std::size_t volume_column, double from, double to) {
  if (rows.empty()) return NAN;
  const std::vector<double> &a = row_near(rows, from), &b = row_near(rows, to);
  return b.front() > a.front() ? (b[volume_column] - a[volume_column]) / (b.front() - a.front()) : NAN;
}

bool is_steady(const std::vector<std::vector<double>> &rows, const ProbeLayout &layout,
               const SteadyStateSettings &settings, double q) {
  if (rows.size() < 3 || !layout.v_out) return false;
  const double t = rows.back().front(), W = settings.window;
  if (t - rows.front().front() < 2.0 * W) return false;
  // Half-open windows (t − 2W, t − W] and (t − W, t]: a record on the seam counts once.
  const double eps = 1e-9 * W;
  for (std::size_t c = 1; c <= layout.values; ++c) {
    const ColumnStatistics before = column_statistics(rows, c, t - 2.0 * W + eps, t - W);
    const ColumnStatistics last = column_statistics(rows, c, t - W + eps, t);
    if (before.samples == 0 && last.samples == 0) continue;  // never wetted
    if (before.samples == 0 || last.samples == 0) return false;
    if (std::abs(last.mean - before.mean) >= settings.tolerance) return false;
  }
  const double q_out = mean_discharge(rows, *layout.v_out, t - W, t);
  return std::isfinite(q_out) && std::abs(q_out - q) < settings.discharge_tolerance * q;
}

}  // namespace isph
