#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/campaign_rates.h"
#include "rare/subset_simulation.h"
#include "search/falsification.h"
#include "reports/report_data.h"

namespace dasr {

// gnuplot scripts (reports/gnuplot.h runs them) for the campaign report's SVG figures. Data go in
// inline data blocks of numbers only; every label passes through GnuplotQuote and is drawn
// noenhanced, so names with _ ^ { } @ print as written.

/// A trial metric's unit from the metric table (campaign/metrics.h); for any other name (a series
/// column) the unit its name ends in ("m", "deg", "s", "1/s", "N s", "rad/s"), the unit of the two
/// singular-value columns ("1", "kg m"), or "".
std::string MetricUnit(const std::string& metric);

/// A threshold drawn on a figure (a requirement's value), with its text ("< 1e-06").
struct Threshold {
  double value = 0.0;
  std::string text;
};

/// Histogram (left) and empirical CDF with its DKW band (right) of one metric's values.
std::string DistributionFigure(const std::string& svg, const std::string& metric, const std::vector<double>& values,
                               const std::vector<Threshold>& thresholds, double confidence);

/// One panel of time-series envelopes: median and 5-95% band, with a few trials overlaid.
struct EnvelopePanel {
  std::string title, ylabel;
  Envelope envelope;
  std::vector<std::pair<std::string, Trace>> overlays;  ///< label, trace
};
std::string EnvelopeFigure(const std::string& svg, const std::vector<EnvelopePanel>& panels);

/// One panel of single trials' traces, with a requirement's value as a horizontal line.
struct TracePanel {
  std::string title, ylabel;
  std::vector<std::pair<std::string, Trace>> traces;  ///< label, trace
  std::optional<Threshold> threshold;
  std::vector<std::pair<double, double>> windows;  ///< time windows [s] shaded behind the traces (a requirement's)
};
/// The panels two a row; a log y axis where the traces and the threshold are positive over two decades or more.
std::string TraceFigure(const std::string& svg, const std::vector<TracePanel>& panels);

/// Identified rate against chosen gain per channel, with the fitted line, its band at
/// `confidence` and the line k_hat = k; a channel with one gain only (kOneGain) gets the histogram
/// of its k_hat instead, with k and the mean k_hat marked.
std::string RateFigure(const std::string& svg, const std::vector<const analysis::ChannelRates*>& channels, double confidence);

/// One scatter panel: an input against a metric, failing trials marked.
struct ScatterPanel {
  std::string x_label, y_label;
  std::vector<double> x, y;
  std::vector<bool> failed;
  std::optional<Threshold> threshold;  ///< horizontal line at a requirement's value
  double rho = 0.0;
};
std::string ScatterFigure(const std::string& svg, const std::vector<ScatterPanel>& panels);

/// A search's robustness against its evaluations: each evaluation's (finite) robustness, the lowest
/// so far, each generation's range from lowest to highest at its median, and 0, below which the
/// requirement is violated.
std::string SearchFigure(const std::string& svg, const std::vector<double>& robustness, const std::vector<GenerationStats>& generations);

/// Subset simulation's levels: P[g <= b_l], the product of the conditional probabilities up to each
/// level, against the trials spent by its end (log scale), each level's threshold b_l beside its
/// point, and the estimate with its interval at the last.
std::string SubsetFigure(const std::string& svg, const SubsetSummary& estimate, double confidence);

}  // namespace dasr
