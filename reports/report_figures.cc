#include "reports/report_figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "campaign/metrics.h"
#include "reports/gnuplot.h"
#include "reports/report_numbers.h"

namespace dasr {
namespace {

constexpr const char* kBlue = "#2b6cb0";
constexpr const char* kLightBlue = "#bcd4ee";
constexpr const char* kRed = "#c53030";
const char* const kOverlayColours[] = {"#c53030", "#dd6b20", "#805ad5", "#2f855a", "#b7791f"};

std::string Label(const std::string& text) { return GnuplotQuote(text) + " noenhanced"; }

std::string Header(const std::string& svg, int width, int height) {
  return fmt::format(
      "reset\nset terminal svg size {},{} fixed enhanced font 'Helvetica,13' background rgb 'white'\n"
      "set output {}\nset grid lc rgb '#dddddd'\nset border lc rgb '#444444'\n"
      "set key top left opaque box lc rgb '#cccccc' samplen 2\n",
      width, height, GnuplotQuote(svg));
}

std::string Axis(char axis, bool log) {
  return log ? fmt::format("set logscale {0}\nset format {0} '10^{{%L}}'\n", axis)
             : fmt::format("unset logscale {0}\nset format {0} '%g'\n", axis);
}

// A data block: one row per entry of the columns given.
std::string Block(const std::string& name, const std::vector<std::vector<double>>& columns) {
  std::string s = "$" + name + " << EOD\n";
  const std::size_t rows = columns.empty() ? 0 : columns[0].size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) s += fmt::format("{}{:.9g}", c ? " " : "", columns[c][i]);
    s += "\n";
  }
  return s + "EOD\n";
}

// [lo, hi] of `values` and the extra points, padded by 5% (of the decades on a log axis).
std::pair<double, double> Range(std::vector<double> values, bool log) {
  const auto [a, b] = std::minmax_element(values.begin(), values.end());
  double lo = *a, hi = *b;
  if (log) {
    const double pad = std::max(0.05 * std::log10(hi / lo), 0.05);
    return {lo / std::pow(10.0, pad), hi * std::pow(10.0, pad)};
  }
  // At least a millionth of the values' size: gnuplot takes a narrower range for an empty one.
  const double pad = std::max({0.05 * (hi - lo), 1e-6 * std::max(std::abs(lo), std::abs(hi)), 1e-300});
  return {lo - pad, hi + pad};
}

// A histogram's bars as the columns of gnuplot's boxxyerror: centre, count, left, right, 0, count.
std::vector<std::vector<double>> HistogramBars(const Histogram& h, bool log) {
  std::vector<std::vector<double>> bars(6);
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    const double centre = log ? std::sqrt(h.edges[i] * h.edges[i + 1]) : 0.5 * (h.edges[i] + h.edges[i + 1]);
    bars[0].push_back(centre), bars[1].push_back(static_cast<double>(h.counts[i])), bars[2].push_back(h.edges[i]);
    bars[3].push_back(h.edges[i + 1]), bars[4].push_back(0.0), bars[5].push_back(static_cast<double>(h.counts[i]));
  }
  return bars;
}

}  // namespace

std::string MetricUnit(const std::string& metric) {
  if (const MetricDef* m = FindMetric(metric)) return m->unit;  // a trial metric: its unit from the table
  if (metric == "sigma_min_Jm_lower_bound") return "1";  // series columns whose names carry no unit
  if (metric == "sigma_min_JTwb") return "kg m";
  auto ends = [&](const std::string& suffix) {
    return metric.size() > suffix.size() && metric.compare(metric.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends("_per_s")) return "1/s";
  if (ends("_rad_s")) return "rad/s";
  if (ends("_Ns")) return "N s";
  if (ends("_deg")) return "deg";
  if (ends("_m")) return "m";
  if (ends("_s")) return "s";
  return "";
}

std::string DistributionFigure(const std::string& svg, const std::string& metric, const std::vector<double>& values,
                               const std::vector<Threshold>& thresholds, double confidence) {
  std::vector<double> span = values;
  for (const Threshold& t : thresholds) span.push_back(t.value);
  const bool log = WantsLogAxis(span);
  const auto [lo, hi] = Range(span, log);
  const std::vector<std::vector<double>> bars = HistogramBars(MakeHistogram(values, log), log);
  std::vector<std::vector<double>> cdf(4);
  for (const EcdfVertex& v : EmpiricalCdf(values, confidence)) {
    cdf[0].push_back(v.x), cdf[1].push_back(v.f), cdf[2].push_back(v.lower), cdf[3].push_back(v.upper);
  }
  std::string s = Header(svg, 1000, 400) + Block("bars", bars) + Block("cdf", cdf);
  s += "set multiplot layout 1,2\n" + Axis('x', log) + fmt::format("set xrange [{:.9g}:{:.9g}]\n", lo, hi);
  s += "set xlabel " + Label(WithUnit(metric)) + "\n";
  std::string requirement_keys;  // the dashed lines' legend entries
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    s += fmt::format("set arrow {} from {:.9g}, graph 0 to {:.9g}, graph 1 nohead lw 2 dt 2 lc rgb '{}' front\n", i + 1,
                     thresholds[i].value, thresholds[i].value, kRed);
    requirement_keys += fmt::format(", NaN with lines lw 2 dt 2 lc rgb '{}' title {}", kRed, Label("requirement " + thresholds[i].text));
  }
  s += "set key outside below horizontal\nset bmargin 9\n";
  s += fmt::format("set title {}\nset ylabel 'trials'\nset yrange [0:*]\n", Label(fmt::format("histogram of {} trials", values.size())));
  s += fmt::format("set style fill solid 0.85 border lc rgb '{}'\n", kBlue);
  s += fmt::format("plot $bars using 1:2:3:4:5:6 with boxxyerror lc rgb '{}' title 'trials per bin'{}\n", kLightBlue, requirement_keys);
  s += fmt::format("set title {}\nset ylabel 'fraction of trials <= x'\nset yrange [0:1.02]\n",
                   Label(fmt::format("empirical CDF, {:.0f}% DKW band", 100 * confidence)));
  s += "set style fill solid 1.0 noborder\n";
  s += fmt::format("plot $cdf using 1:3:4 with filledcurves fc rgb '{}' title {}, $cdf using 1:2 with lines lw 2 lc rgb '{}' title 'ECDF'{}\n",
                   kLightBlue, Label(fmt::format("{:.0f}% band", 100 * confidence)), kBlue, requirement_keys);
  return s + "unset multiplot\n";
}

std::string EnvelopeFigure(const std::string& svg, const std::vector<EnvelopePanel>& panels) {
  const int rows = static_cast<int>((panels.size() + 1) / 2);
  std::string s = Header(svg, 1100, 440 * rows);
  std::string plots;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const EnvelopePanel& panel = panels[p];
    // A floor twelve decades under the largest value keeps numerical zeros off the log axis.
    double top = 0.0;
    for (const double v : panel.envelope.p95) top = std::max(top, v);
    for (const auto& [label, trace] : panel.overlays) {
      for (const double v : trace.y) top = std::max(top, v);
    }
    const double floor = top > 0 ? top * 1e-12 : 1e-300;
    auto clamp = [&](std::vector<double> v) {
      for (double& x : v) x = std::max(x, floor);
      return v;
    };
    s += Block(fmt::format("env{}", p), {panel.envelope.t, clamp(panel.envelope.p05), clamp(panel.envelope.median),
                                         clamp(panel.envelope.p95)});
    for (std::size_t k = 0; k < panel.overlays.size(); ++k) {
      s += Block(fmt::format("trace{}_{}", p, k), {panel.overlays[k].second.t, clamp(panel.overlays[k].second.y)});
    }
    plots += fmt::format("set title {}\nset ylabel {}\nset xlabel 't [s]'\n", Label(panel.title), Label(panel.ylabel));
    plots += Axis('y', true) + fmt::format("set yrange [{:.9g}:*]\nset key outside below horizontal maxcols 2\nset bmargin 9\nset style fill solid 1.0 noborder\n", floor);
    plots += fmt::format("plot $env{0} using 1:2:4 with filledcurves fc rgb '{1}' title '5-95% of the sample', "
                         "$env{0} using 1:3 with lines lw 2 lc rgb '{2}' title 'median'",
                         p, kLightBlue, kBlue);
    for (std::size_t k = 0; k < panel.overlays.size(); ++k) {
      plots += fmt::format(", $trace{}_{} using 1:2 with lines lw 1.2 lc rgb '{}' title {}", p, k, kOverlayColours[k % 5],
                           Label(panel.overlays[k].first));
    }
    plots += "\n";
  }
  return s + fmt::format("set multiplot layout {},2\n", rows) + plots + "unset multiplot\n";
}

std::string TraceFigure(const std::string& svg, const std::vector<TracePanel>& panels) {
  const int columns = std::min<int>(2, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + 1) / 2;
  std::string s = Header(svg, 550 * columns, 480 * rows);
  std::string plots;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const TracePanel& panel = panels[p];
    std::vector<double> ys;
    for (const auto& [label, trace] : panel.traces) ys.insert(ys.end(), trace.y.begin(), trace.y.end());
    if (panel.threshold) ys.push_back(panel.threshold->value);
    const bool log = WantsLogAxis(ys);
    const auto [lo, hi] = Range(ys, log);
    std::vector<std::string> parts;
    for (std::size_t k = 0; k < panel.traces.size(); ++k) {
      s += Block(fmt::format("failed{}_{}", p, k), {panel.traces[k].second.t, panel.traces[k].second.y});
      parts.push_back(fmt::format("$failed{}_{} using 1:2 with lines lw 1.2 lc rgb '{}' title {}", p, k, kOverlayColours[k % 5],
                                  Label(panel.traces[k].first)));
    }
    if (panel.threshold) {
      parts.push_back(fmt::format("{:.17g} with lines lw 2 dt 2 lc rgb '{}' title {}", panel.threshold->value, kRed,
                                  Label(panel.threshold->text)));
    }
    plots += fmt::format("set title {}\nset ylabel {}\nset xlabel 't [s]'\nunset object\n", Label(panel.title), Label(panel.ylabel));
    for (const auto& [a, b] : panel.windows) {
      plots += fmt::format("set object rect from {:.9g}, graph 0 to {:.9g}, graph 1 behind fc rgb '#e6eefa' fs solid noborder\n", a,
                           std::max(b, a + 1e-3));
    }
    plots += Axis('y', log) + fmt::format("set yrange [{:.9g}:{:.9g}]\nset key outside below horizontal maxcols 4\nset bmargin 9\n", lo, hi);
    plots += "plot ";
    for (std::size_t k = 0; k < parts.size(); ++k) plots += (k ? ", " : "") + parts[k];
    plots += "\n";
  }
  return s + fmt::format("set multiplot layout {},{}\n", rows, columns) + plots + "unset multiplot\n";
}

namespace {

// A channel whose gains vary: its trials' (k, k_hat), the fitted line with its band, and k_hat = k.
std::string LinePanel(std::size_t c, const analysis::ChannelRates& ch, double confidence, std::string* data) {
  const analysis::LineFit& f = ch.fit;
  *data += Block(fmt::format("points{}", c), {ch.k, ch.k_hat});
  const auto [k_lo, k_hi] = std::minmax_element(ch.k.begin(), ch.k.end());
  std::vector<double> all = ch.k;
  all.insert(all.end(), ch.k_hat.begin(), ch.k_hat.end());
  const auto [lo, hi] = Range(all, false);
  std::vector<std::vector<double>> line(4);
  for (int i = 0; i <= 50; ++i) {
    const double x = *k_lo + (*k_hi - *k_lo) * i / 50.0, y = f.alpha * x + f.beta, w = f.BandHalfWidth(x);
    line[0].push_back(x), line[1].push_back(y), line[2].push_back(y - w), line[3].push_back(y + w);
  }
  *data += Block(fmt::format("line{}", c), line);
  const std::string title = fmt::format("{}: alpha {:.4f} [{:.4f}, {:.4f}], beta {:+.3f} 1/s", ch.channel, f.alpha, f.alpha_lower,
                                        f.alpha_upper, f.beta);
  std::string plot = fmt::format("set title {}\nset xlabel 'chosen gain k [1/s]'\nset ylabel 'identified rate as a ZOH gain, k_hat [1/s]' noenhanced\n",
                                 Label(title));
  plot += fmt::format("set format x '%g'\nset format y '%g'\nset xrange [{0:.9g}:{1:.9g}]\nset yrange [{0:.9g}:{1:.9g}]\n"
                      "set key top left\nset bmargin -1\nset style fill solid 1.0 noborder\n",
                      lo, hi);
  return plot + fmt::format("plot $line{0} using 1:3:4 with filledcurves fc rgb '{1}' title {2}, $line{0} using 1:2 with lines lw 2 lc rgb '{3}' "
                            "title 'fit k_hat = alpha k + beta' noenhanced, x with lines dt 2 lc rgb '#555555' title 'k_hat = k' noenhanced, "
                            "$points{0} using 1:2 with points pt 7 ps 0.6 lc rgb '#1a202c' title {4}\n",
                            c, kLightBlue, Label(fmt::format("{:.0f}% band of the line", 100 * confidence)), kBlue,
                            Label(fmt::format("{} trials", ch.k.size())));
}

// A channel with one gain k: the histogram of its trials' k_hat - k, with k_hat = k and the mean marked.
std::string OneGainPanel(std::size_t c, const analysis::ChannelRates& ch, std::string* data) {
  const double k = ch.k.front();
  std::vector<double> excess;  // k_hat - k [1/s]
  double mean = 0.0;
  for (const double x : ch.k_hat) excess.push_back(x - k), mean += (x - k) / static_cast<double>(ch.k_hat.size());
  const Histogram h = MakeHistogram(excess, false);
  const double top = 1.1 * static_cast<double>(*std::max_element(h.counts.begin(), h.counts.end()));
  std::vector<double> span = excess;
  span.push_back(0.0);
  const auto [lo, hi] = Range(span, false);
  *data += Block(fmt::format("bars{}", c), HistogramBars(h, false));
  *data += Block(fmt::format("k{}", c), {{0.0, 0.0}, {0.0, top}}) + Block(fmt::format("mean{}", c), {{mean, mean}, {0.0, top}});
  const std::string title = fmt::format("{}: one gain k = {:g} 1/s, mean k_hat / k = {:.4f}", ch.channel, k, ch.ratio);
  std::string plot = fmt::format("set title {}\nset xlabel {}\nset ylabel 'trials'\n", Label(title),
                                 Label(fmt::format("k_hat - k [1/s]: identified rate as a ZOH gain, less the gain k = {:g} 1/s", k)));
  plot += fmt::format("set format x '%g'\nset format y '%g'\nset xrange [{:.17g}:{:.17g}]\nset yrange [0:{:.9g}]\n"
                      "set key outside below vertical\nset bmargin 9\nset style fill solid 0.85 border lc rgb '{}'\n",
                      lo, hi, top, kBlue);
  return plot + fmt::format("plot $bars{0} using 1:2:3:4:5:6 with boxxyerror lc rgb '{1}' title {2}, $k{0} using 1:2 with lines lw 2 dt 2 "
                            "lc rgb '#555555' title {3}, $mean{0} using 1:2 with lines lw 2 lc rgb '{4}' title {5}\n",
                            c, kLightBlue, Label(fmt::format("{} trials, k_hat - k per bin", ch.k_hat.size())),
                            Label(fmt::format("k_hat = k = {:g} 1/s", k)), kBlue,
                            Label(fmt::format("mean k_hat - k = {:+.3g} 1/s", mean)));
}

}  // namespace

std::string RateFigure(const std::string& svg, const std::vector<const analysis::ChannelRates*>& channels, double confidence) {
  const int columns = std::min<int>(2, static_cast<int>(channels.size()));
  const int rows = (static_cast<int>(channels.size()) + 1) / 2;
  std::string s = Header(svg, 540 * columns, 460 * rows);
  std::string plots;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const analysis::ChannelRates& ch = *channels[c];
    plots += ch.fit.valid ? LinePanel(c, ch, confidence, &s) : OneGainPanel(c, ch, &s);
  }
  return s + fmt::format("set multiplot layout {},{}\n", rows, columns) + plots + "unset multiplot\n";
}

std::string ScatterFigure(const std::string& svg, const std::vector<ScatterPanel>& panels) {
  std::string s = Header(svg, 480 * static_cast<int>(panels.size()), 500);
  std::string plots;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const ScatterPanel& panel = panels[p];
    std::vector<std::vector<double>> pass(2), fail(2);
    // At most about 3000 passing points (every k-th, in trial order); every failing one.
    const std::size_t stride = std::max<std::size_t>(1, panel.x.size() / 3000);
    for (std::size_t i = 0; i < panel.x.size(); ++i) {
      if (panel.failed[i]) fail[0].push_back(panel.x[i]), fail[1].push_back(panel.y[i]);
      else if (i % stride == 0) pass[0].push_back(panel.x[i]), pass[1].push_back(panel.y[i]);
    }
    std::vector<double> ys = panel.y;
    if (panel.threshold) ys.push_back(panel.threshold->value);
    const bool log = WantsLogAxis(ys);
    const auto [lo, hi] = Range(ys, log);
    s += Block(fmt::format("pass{}", p), pass) + Block(fmt::format("fail{}", p), fail);
    plots += fmt::format("set title {}\nset xlabel {}\nset ylabel {}\n", Label(fmt::format("Spearman rho = {:+.3f}", panel.rho)),
                         Label(panel.x_label), Label(WithUnit(panel.y_label)));
    plots += Axis('y', log) + fmt::format("set yrange [{:.9g}:{:.9g}]\nset key outside below vertical\nset bmargin 9\n", lo, hi);
    std::vector<std::string> parts;
    if (!pass[0].empty()) parts.push_back(fmt::format("$pass{} using 1:2 with points pt 7 ps 0.5 lc rgb '{}' title 'pass'", p, kBlue));
    if (!fail[0].empty()) parts.push_back(fmt::format("$fail{} using 1:2 with points pt 2 ps 1.0 lw 2 lc rgb '{}' title 'not pass'", p, kRed));
    if (panel.threshold) {
      parts.push_back(fmt::format("{:.9g} with lines lw 2 dt 2 lc rgb '{}' title {}", panel.threshold->value, kRed,
                                  Label("requirement " + panel.threshold->text)));
    }
    plots += "plot ";
    for (std::size_t k = 0; k < parts.size(); ++k) plots += (k ? ", " : "") + parts[k];
    plots += "\n";
  }
  return s + fmt::format("set multiplot layout 1,{}\n", panels.size()) + plots + "unset multiplot\n";
}

std::string SearchFigure(const std::string& svg, const std::vector<double>& robustness, const std::vector<GenerationStats>& generations) {
  std::vector<double> index, value, best_index, best;
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < robustness.size(); ++i) {
    if (!std::isfinite(robustness[i])) continue;
    index.push_back(static_cast<double>(i + 1));
    value.push_back(robustness[i]);
    lowest = std::min(lowest, robustness[i]);
    best_index.push_back(static_cast<double>(i + 1));
    best.push_back(lowest);
  }
  std::vector<double> at, median, low, high;
  for (const GenerationStats& g : generations) {
    if (!std::isfinite(g.lowest) || !std::isfinite(g.highest)) continue;
    at.push_back(static_cast<double>(g.first_index) + 0.5 * static_cast<double>(g.evaluations) + 0.5);
    median.push_back(g.median), low.push_back(g.lowest), high.push_back(g.highest);
  }
  std::vector<double> extent = value;
  extent.push_back(0.0);
  const auto [lo, hi] = Range(extent, false);
  std::string s = Header(svg, 900, 420) + Axis('y', false) + Axis('x', false);
  s += Block("points", {index, value}) + Block("best", {best_index, best}) + Block("generations", {at, median, low, high});
  s += fmt::format("set yrange [{:.9g}:{:.9g}]\nset xrange [0:{:.9g}]\nset xlabel 'evaluations'\nset ylabel {}\nset key top right\n", lo, hi,
                   1.02 * static_cast<double>(robustness.size()) + 1.0, Label("robustness (margin)"));
  s += fmt::format(
      "plot $generations using 1:2:3:4 with yerrorbars lw 1 pt 1 lc rgb '#999999' title {}, "
      "$points using 1:2 with points pt 7 ps 0.35 lc rgb '{}' title {}, "
      "$best using 1:2 with steps lw 2 lc rgb '{}' title {}, "
      "0 with lines lw 2 dt 2 lc rgb '{}' title {}\n",
      Label("each generation: lowest to highest, at its median"), kBlue, Label("each evaluation"), kOverlayColours[3], Label("lowest so far"),
      kRed, Label("violated below 0"));
  return s;
}

std::string SubsetFigure(const std::string& svg, const SubsetSummary& e, double confidence) {
  std::vector<double> trials, probability, threshold;
  double p = 1.0;
  for (const SubsetLevel& L : e.levels) {
    p *= L.probability;
    trials.push_back(static_cast<double>(L.evaluations));
    probability.push_back(p);
    threshold.push_back(L.threshold);
  }
  std::vector<double> extent = probability;
  extent.push_back(e.lower);
  extent.push_back(e.upper);
  std::erase_if(extent, [](double x) { return !(x > 0.0); });
  if (extent.empty()) extent = {1e-3, 1.0};
  const auto [lo, hi] = Range(extent, true);
  std::string s = Header(svg, 900, 420) + Axis('y', true) + Axis('x', false);
  s += Block("levels", {trials, probability, threshold});
  s += Block("estimate", {{static_cast<double>(e.evaluations)}, {e.probability}, {e.lower}, {e.upper}});
  s += fmt::format("set yrange [{:.9g}:{:.9g}]\nset xrange [0:{:.9g}]\nset xlabel 'trials spent'\nset ylabel {}\n", lo, 2.5 * hi,
                   1.08 * static_cast<double>(e.evaluations), Label("P[margin <= threshold of the level]"));
  s += fmt::format(
      "set key top right\n"
      "plot $levels using 1:2 with linespoints lw 2 pt 7 lc rgb '{}' title {}, "
      "$levels using 1:2:(sprintf('b = %.3g', $3)) with labels offset 0,1 font ',11' noenhanced notitle, "
      "$estimate using 1:2:3:4 with yerrorbars lw 2 pt 5 ps 1.2 lc rgb '{}' title {}\n",
      kBlue, Label("each level: P[g <= b_l]"), kRed, Label(fmt::format("estimate, {:.0f}% interval", 100 * confidence)));
  return s;
}

}  // namespace dasr
