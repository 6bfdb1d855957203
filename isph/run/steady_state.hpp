#pragma once
// The steady-state detector of a run with an inflow (formulation §14.3): the run is steady at a probe
// record t when, over the window W,
//   - the running mean of every probe column (pressure heads, gauge elevations) over (t − W, t]
//     differs from that over (t − 2W, t − W] by less than the tolerance, and
//   - the mean outflow discharge over (t − W, t], (V_out(t) − V_out(t − W)) / W, is within the
//     discharge tolerance of q.
// It reads only the probe records, so a restarted run decides exactly as an uninterrupted one.
#include <optional>
#include <string>
#include <vector>

#include "coupling/case/case.hpp"

namespace isph {

/// Where the columns of a probe record are (run/run_outputs.hpp, probe_columns).
struct ProbeLayout {
  std::vector<std::string> names;  ///< every column, "time" first
  std::size_t values = 0;          ///< columns 1 … values are the probes and gauge stations
  std::optional<std::size_t> v_out, v_in;  ///< the cumulative volume columns, with open boundaries

  explicit ProbeLayout(const Case &c);
};

/// Whether the records are steady at their last row.
bool is_steady(const std::vector<std::vector<double>> &rows, const ProbeLayout &layout,
               const SteadyStateSettings &settings, double q);

/// Mean and standard deviation of one column over the rows with time in [from, to] (NaN samples
/// skipped; NaN if none).
struct ColumnStatistics {
  double mean, std;
  std::size_t samples;
};
ColumnStatistics column_statistics(const std::vector<std::vector<double>> &rows, std::size_t column, double from,
                                   double to);

/// The mean discharge (V(to) − V(from)) / (to − from) of a cumulative volume column, from the rows
/// nearest to `from` and `to`.
double mean_discharge(const std::vector<std::vector<double>> &rows, std::size_t volume_column, double from, double to);

}  // namespace isph
