#pragma once

#include <cstdint>
#include <vector>

namespace dasr {

/// Whether values are best shown on a log axis: all positive and spanning at least two decades.
bool WantsLogAxis(const std::vector<double>& values);

/// Counts in bins of equal width (in log10 x when `log_x`); the Rice rule 2 n^(1/3) bins, 5 to 40.
/// A constant sample gets one bin of width 1 (or a factor of 10) around its value.
struct Histogram {
  std::vector<double> edges;  ///< bins + 1 increasing edges, in the values' units
  std::vector<std::int64_t> counts;
};
Histogram MakeHistogram(const std::vector<double>& values, bool log_x);

/// The empirical CDF as a step curve, with the Dvoretzky-Kiefer-Wolfowitz band at `confidence`:
/// two vertices per step (just before and at each order statistic) so that lines and filled bands
/// draw it exactly. At most `max_steps` steps (every k-th order statistic beyond that).
struct EcdfVertex {
  double x, f, lower, upper;
};
std::vector<EcdfVertex> EmpiricalCdf(std::vector<double> values, double confidence, int max_steps = 1000);

/// The q-quantile of sorted values, linear between order statistics (Hyndman-Fan type 7).
double SortedQuantile(const std::vector<double>& sorted, double q);

/// One time series y(t) (t increasing).
struct Trace {
  std::vector<double> t, y;
};
/// Pointwise 5%, 50% and 95% quantiles of `traces` on `points` equally spaced times from 0 to the
/// longest trace's end, each trace interpolated linearly and counted only up to its own end.
struct Envelope {
  std::vector<double> t, p05, median, p95;
  std::vector<int> count;  ///< traces present at each time
};
Envelope MakeEnvelope(const std::vector<Trace>& traces, int points);

}  // namespace dasr
