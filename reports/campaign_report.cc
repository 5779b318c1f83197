#include "reports/campaign_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "campaign/metrics.h"
#include "campaign/run_campaign.h"
#include "common/input_error.h"
#include "reports/escape.h"
#include "reports/failure_analysis.h"
#include "reports/gnuplot.h"
#include "reports/report_content.h"
#include "reports/report_figures.h"
#include "campaign/run_subset.h"
#include "reports/search_section.h"
#include "reports/report_numbers.h"
#include "scenario/series_csv.h"

namespace fs = std::filesystem;

namespace dasr {
namespace {

std::string Compact(const nlohmann::json& value) {
  if (value.is_number()) return fmt::format("{:.4g}", value.get<double>());
  bool equal = true;
  for (const auto& x : value) equal = equal && x.get<double>() == value[0].get<double>();
  if (equal && value.size() > 1) return fmt::format("{:.4g} (all {})", value[0].get<double>(), value.size());
  std::string s = "[";
  for (std::size_t i = 0; i < value.size(); ++i) s += (i ? ", " : "") + fmt::format("{:.4g}", value[i].get<double>());
  return s + "]";
}

const analysis::MetricSummary* FindSummary(const analysis::CampaignStatistics& s, const std::string& name) {
  for (const analysis::MetricSummary& m : s.metrics) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

Threshold ThresholdOf(const Requirement& r) { return {r.value, fmt::format("{} {:g}", r.op, r.value)}; }

std::vector<Threshold> ThresholdsOf(const Campaign& campaign, const std::string& metric) {
  std::vector<Threshold> out;
  for (const Requirement& r : campaign.requirements) {
    if (r.metric == metric) out.push_back(ThresholdOf(r));
  }
  return out;
}

// A subset campaign's sentences: the estimate, and what its rows are.
std::vector<std::string> SubsetFindings(const ReportContent& c) {
  const SubsetSummary& e = c.subset->estimate;
  const std::string& req = c.campaign.requirements[static_cast<std::size_t>(c.campaign.estimator.requirement)].text;
  if (e.status == "incomplete") {
    return {fmt::format("Subset simulation of \"{}\" has not finished: {} trials recorded; run the campaign again to go on.", req, e.evaluations)};
  }
  std::vector<std::string> out = {fmt::format(
      "P[not ({})] = {:.3g} by subset simulation: {:.0f}% interval [{:.3g}, {:.3g}], coefficient of variation {:.2f}, from {} trials "
      "(plain Monte Carlo would need {:.3g} for the same coefficient of variation).",
      req, e.probability, 100 * c.campaign.estimator.subset.confidence, e.lower, e.upper, e.cov, e.evaluations, e.monte_carlo_equivalent)};
  if (c.subset->importance && c.subset->importance->status == "done") {
    const ImportanceSummary& i = *c.subset->importance;
    out.push_back(fmt::format("Importance sampling around its failure points then gave P = {:.3g}: {:.0f}% interval [{:.3g}, {:.3g}], "
                              "coefficient of variation {:.2f}, from {} more trials.",
                              i.probability, 100 * c.campaign.estimator.subset.confidence, i.lower, i.upper, i.cov, i.evaluations));
  }
  if (e.status == "max_levels") {
    out.push_back(fmt::format("It stopped at max_levels = {} before p0 N points of a level failed: the estimate rests on {} failure samples.",
                              c.campaign.estimator.subset.max_levels, e.failures.size()));
  }
  out.push_back("The rows are points chosen level by level, not a random sample: the distributions and correlations below "
                "describe those points, not the campaign's trials.");
  return out;
}

// The sentences at the top of the report.
std::vector<std::string> Findings(const ReportContent& c) {
  std::vector<std::string> out;
  const analysis::CampaignStatistics& s = c.stats;
  const double conf = 100 * s.confidence;
  if (s.n == 0) return {"No trials are recorded yet."};
  if (c.subset) return SubsetFindings(c);
  if (c.search) return SearchFindings(c);
  out.push_back(fmt::format("{} of {} trials pass every requirement: pass rate {:.1f}%, {:.0f}% interval [{:.1f}%, {:.1f}%].",
                            s.passed, s.n, 100 * s.pass.estimate, conf, 100 * s.pass.lower, 100 * s.pass.upper));
  const analysis::RequirementVerdict* weakest = nullptr;
  for (const analysis::RequirementVerdict& v : s.requirements) {
    if (weakest == nullptr || v.lower_bound < weakest->lower_bound) weakest = &v;
  }
  if (weakest != nullptr) {
    out.push_back(fmt::format("Weakest requirement: \"{}\", met in {} of {}: in at least {:.2f}% of cases at {:.0f}% confidence.",
                              weakest->text, weakest->met, weakest->n, 100 * weakest->lower_bound, conf));
  }
  for (std::size_t k = 0; k < c.campaign.requirements.size(); ++k) {
    const Requirement& r = c.campaign.requirements[k];
    const analysis::MetricSummary* m = FindSummary(s, r.metric);
    // A margin only for a requirement every trial met (non-finite values are not in the summary).
    if (m == nullptr || r.op[0] != '<' || !(r.value > 0) || s.requirements[k].met != s.n) continue;
    const double worst = *std::max_element(m->values.begin(), m->values.end());
    if (worst > 0 && worst < r.value) {
      const std::string unit = MetricUnit(r.metric);
      out.push_back(fmt::format("Margin: the largest {} is {}{}, {:.1f} decades under the requirement \"{}\".", r.metric,
                                FormatAgainst(worst, r.metric, c.campaign.requirements), unit.empty() ? "" : " " + unit,
                                std::log10(r.value / worst), r.text));
    }
  }
  if (!c.drivers.empty()) {
    const analysis::InputLink& d = c.drivers.front();
    out.push_back(c.drivers_target == "failure"
                      ? fmt::format("Failures rise with {} most (Spearman rho = {:+.3f}).", d.input, d.rho)
                      : fmt::format("No trial fails; the input that moves {} most is {} (Spearman rho = {:+.3f}).", d.target,
                                    d.input, d.rho));
  }
  for (const analysis::ChannelRates& ch : c.rates) {
    if (ch.kind != analysis::ChannelRates::Kind::kLine) continue;
    out.push_back(fmt::format("The {} error decays at alpha = {:.3f} [{:.3f}, {:.3f}] times the chosen gain (beta {:+.3f} 1/s, "
                              "{} trials): the ideal is alpha = 1, beta = 0.",
                              ch.channel, ch.fit.alpha, ch.fit.alpha_lower, ch.fit.alpha_upper, ch.fit.beta, ch.fit.n));
  }
  if (!c.manifest.at("stop_reason").empty()) out.push_back("The campaign stopped early: " + c.manifest.at("stop_reason") + ".");
  return out;
}

// Correlations to show: with failure when trials fail, else with the requirements' metrics.
void ChooseDrivers(ReportContent* c) {
  const bool failures = c->stats.passed < c->stats.n;
  std::set<std::string> targets;
  if (failures) {
    targets.insert("failure");
  } else {
    for (const Requirement& r : c->campaign.requirements) {
      if (!r.OverTime()) targets.insert(r.metric);
    }
    targets.insert(c->key_metric);
  }
  c->drivers_target = failures ? "failure" : "the requirements' metrics";
  for (const analysis::InputLink& l : c->stats.links) {
    if (targets.count(l.target) && c->drivers.size() < 10) c->drivers.push_back(l);
  }
}

// The trials of the worst-trials table: every one that did not pass, up to options.failures_listed
// (counted in c->failures, c->failures_listed), then passing ones from `worst` (every trial with a
// key metric, largest first) up to options.worst_trials rows in all.
std::vector<std::int64_t> WorstOrder(const Ledger& ledger, const std::vector<std::int64_t>& worst, ReportContent* c) {
  std::vector<std::int64_t> order = ledger.NonPassing();
  const std::set<std::int64_t> failing(order.begin(), order.end());
  c->failures = static_cast<std::int64_t>(order.size());
  if (static_cast<int>(order.size()) > c->options.failures_listed) {
    order.resize(std::max(0, c->options.failures_listed));  // the rest: dasr export
    c->failures_listed = static_cast<std::int64_t>(order.size());
    return order;
  }
  c->failures_listed = c->failures;
  for (std::size_t i = 0; i < worst.size() && static_cast<int>(order.size()) < c->options.worst_trials; ++i) {
    if (!failing.count(worst[i])) order.push_back(worst[i]);
  }
  return order;
}

// `worst`: every trial with a key metric, largest first.
// One trial's row as the report's tables show it: inputs in engineering units, the `shown` metrics
// and the command that replays it.
WorstTrial TrialEntry(const Ledger::Row& row, const std::vector<std::string>& shown, const ReportContent& c) {
  WorstTrial w;
  w.trial = row.trial;
  w.outcome = row.outcome;
  w.detail = row.detail;
  const nlohmann::json inputs = nlohmann::json::parse(row.inputs);  // outlives the loop over its items
  for (const auto& [name, value] : inputs.items()) {
    w.inputs += (w.inputs.empty() ? "" : "; ") + name + " = " + Compact(value);
  }
  for (const std::string& m : shown) w.metrics.emplace_back(m, row.metrics[MetricIndex(m)]);
  w.replay = ShellQuote(c.options.program) + " replay " + ShellQuote(fs::absolute(c.dir).lexically_normal().string()) + " " +
             std::to_string(row.trial);
  return w;
}

void GatherWorst(const Ledger& ledger, const std::vector<Ledger::Row>& rows, const std::vector<std::int64_t>& worst,
                 ReportContent* c) {
  const std::vector<std::int64_t> order = WorstOrder(ledger, worst, c);
  std::vector<std::string> shown = {c->key_metric};
  for (const Requirement& r : c->campaign.requirements) {
    if (!r.OverTime() && std::find(shown.begin(), shown.end(), r.metric) == shown.end()) shown.push_back(r.metric);
  }
  const std::string dir = fs::absolute(c->dir).lexically_normal().string();
  for (std::int64_t t : order) {
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const Ledger::Row& r) { return r.trial == t; });
    if (row != rows.end()) c->worst.push_back(TrialEntry(*row, shown, *c));
  }
  c->export_command = ShellQuote(c->options.program) + " export " + ShellQuote(dir);
}

// A subset campaign's estimate from its rows, its most probable failure point and failure samples.
void GatherSubset(const Ledger& ledger, const std::vector<Ledger::Row>& rows, ReportContent* c) {
  if (!c->campaign.estimator.Rare()) return;
  SubsetContent s;
  s.estimate = StoredSubsetEstimate(c->campaign, ledger);
  s.importance = StoredImportanceEstimate(c->campaign, ledger, s.estimate);
  const Requirement& estimated = c->campaign.requirements[static_cast<std::size_t>(c->campaign.estimator.requirement)];
  const std::vector<std::string> shown = estimated.OverTime() ? std::vector<std::string>{} : std::vector<std::string>{estimated.metric};
  const auto entry = [&](std::int64_t t) {
    const auto row = std::lower_bound(rows.begin(), rows.end(), t, [](const Ledger::Row& r, std::int64_t x) { return r.trial < x; });
    return row != rows.end() && row->trial == t ? TrialEntry(*row, shown, *c) : WorstTrial{-1, "", "", "", {}, ""};
  };
  s.most_probable = s.estimate.most_probable_failure >= 0 ? entry(s.estimate.most_probable_failure) : WorstTrial{-1, "", "", "", {}, ""};
  for (std::size_t i = 0; i < s.estimate.failures.size() && i < SubsetContent::kFailuresShown; ++i) {
    s.failures.push_back(entry(s.estimate.failures[i]));
  }
  c->subset = std::move(s);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Where the report goes: OUT without a trailing separator. An existing OUT is replaced whole, so it
// must be a report folder (report.html, report.md, figures/ and nothing else), never the campaign's.
fs::path ReportFolder(const std::string& dir, const std::string& out_dir) {
  fs::path out = (out_dir.empty() ? fs::path(dir) / "report" : fs::path(out_dir)).lexically_normal();
  if (!out.has_filename()) out = out.parent_path();
  std::error_code ec;
  if (!fs::exists(out, ec)) return out;
  if (!fs::is_directory(out, ec)) throw InputError(out.string() + ": exists and is not a report folder; choose another --out");
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    const std::string name = entry.path().filename().string();
    if (name != "report.html" && name != "report.md" && name != "figures") {
      throw InputError(out.string() + ": holds " + name + ", so it is not a report folder and will not be replaced; choose another --out");
    }
  }
  if (ec) throw InputError(out.string() + ": cannot read the folder (" + ec.message() + ")");
  return out;
}

// The content read from the ledger as stored: the options, the campaign and its manifest.
ReportContent LoadContent(const Ledger& ledger, const std::string& dir, const ReportOptions& options) {
  ReportContent c;
  c.options = options;
  c.dir = dir;
  c.campaign = StoredCampaign(ledger);
  for (const char* key : {"campaign_name", "campaign_source", "campaign_hash", "seed", "trials", "program_version",
                          "start_time", "finish_time", "run_seconds", "host", "stopped_at", "stop_reason"}) {
    c.manifest[key] = ledger.Manifest(key);
  }
  return c;
}

// What "worst" means: retention.worst_metric, else the first requirement's metric, else the largest position error.
std::string KeyMetric(const Campaign& campaign) {
  if (FindMetric(campaign.retention.worst_metric) != nullptr) return campaign.retention.worst_metric;
  for (const Requirement& r : campaign.requirements) {
    if (!r.OverTime()) return r.metric;
  }
  return "max_position_error_m";
}

// Fills the statistics, rates, drivers, worst trials and findings of `rows`; returns every trial
// with a key metric, worst first.
std::vector<std::int64_t> ComputeContent(const Ledger& ledger, const std::vector<Ledger::Row>& rows, ReportContent* c) {
  c->stats = analysis::ComputeCampaignStatistics(c->campaign, rows, c->options.confidence);
  c->rates = analysis::IdentifyCampaignRates(ledger, rows, c->campaign, c->options.confidence);
  c->key_metric = KeyMetric(c->campaign);
  ChooseDrivers(c);
  std::vector<std::int64_t> worst = ledger.Worst(c->key_metric, static_cast<int>(rows.size()));
  GatherWorst(ledger, rows, worst, c);
  GatherSubset(ledger, rows, c);
  GatherSearch(ledger, rows, c);
  c->sobol = analysis::CampaignSobolIndices(c->campaign, rows, c->options.confidence);
  c->findings = Findings(*c);
  return worst;
}

// An empty OUT.partial beside OUT, with its figures/ folder; throws InputError if it cannot be made.
fs::path MakePartialFolder(const fs::path& out) {
  const fs::path partial = out.string() + ".partial";
  std::error_code ec;
  fs::remove_all(partial, ec);
  fs::create_directories(partial / "figures", ec);
  if (ec) throw InputError(partial.string() + ": cannot create the report folder (" + ec.message() + ")");
  return partial;
}

// The metrics whose distributions are drawn: the requirements' metrics and the largest errors
// first (also listed in `*primary`, repeats kept), every other summarised metric after.
std::vector<std::string> DistributionOrder(const ReportContent& c, std::vector<std::string>* primary) {
  for (const Requirement& r : c.campaign.requirements) {
    if (!r.OverTime()) primary->push_back(r.metric);
  }
  for (const char* m : {c.key_metric.c_str(), "max_position_error_m", "max_attitude_error_deg", "max_base_position_error_m",
                        "max_base_attitude_error_deg"}) {
    primary->push_back(m);
  }
  std::vector<std::string> order;
  for (const std::string& m : *primary) {
    if (std::find(order.begin(), order.end(), m) == order.end()) order.push_back(m);
  }
  for (const analysis::MetricSummary& m : c.stats.metrics) {
    if (std::find(order.begin(), order.end(), m.name) == order.end()) order.push_back(m.name);
  }
  return order;
}

// One histogram + empirical CDF figure per metric that varies, the primary ones in section "metrics".
void AddDistributionFigures(ReportContent* c, FigureScript* figures) {
  std::vector<std::string> primary;
  const std::vector<std::string> order = DistributionOrder(*c, &primary);
  const double confidence = c->options.confidence;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const analysis::MetricSummary* m = FindSummary(c->stats, order[i]);
    if (m == nullptr) continue;
    const auto [lo, hi] = std::minmax_element(m->values.begin(), m->values.end());
    if (!(*hi - *lo > 1e-9 * std::max(std::abs(*hi), std::abs(*lo)))) continue;  // constant to rounding: the table says it
    const bool is_primary = i < primary.size() && std::find(primary.begin(), primary.end(), m->name) != primary.end();
    const std::vector<Threshold> thresholds = ThresholdsOf(c->campaign, m->name);
    const std::string file = "dist_" + m->name + ".svg";
    figures->Add(c,
                 {file, m->name,
                  fmt::format("{} trials. Left: histogram{}. Right: empirical CDF with its {:.0f}% Dvoretzky-Kiefer-Wolfowitz "
                              "band (the true CDF lies inside it with {:.0f}% confidence).{}",
                              m->values.size(), WantsLogAxis(m->values) ? " (bins equal in log x)" : "", 100 * confidence,
                              100 * confidence, thresholds.empty() ? "" : " Dashed red: the requirement."),
                  is_primary ? "metrics" : "other_metrics"},
                 DistributionFigure(figures->Svg(file), m->name, m->values, thresholds, confidence));
  }
}

// The retained trials an envelope is drawn from, and the worst ones drawn over it.
struct EnvelopeTrials {
  std::vector<std::int64_t> sample;   ///< the random sample where it has >= 3 retained trials, else every retained one
  bool unbiased = false;              ///< whether `sample` is the random sample
  std::vector<std::int64_t> overlay;  ///< up to 3 retained trials, worst first
};

// Chooses the envelope's trials from the retained ones; `worst` is every trial, worst first.
EnvelopeTrials ChooseEnvelopeTrials(const Ledger& ledger, const ReportContent& c, const std::vector<std::int64_t>& worst) {
  const std::vector<std::int64_t> kept_list = ledger.SeriesTrials();
  const std::set<std::int64_t> kept(kept_list.begin(), kept_list.end());
  const std::string& stopped_at = c.manifest.at("stopped_at");
  const std::int64_t effective = stopped_at.empty() ? c.campaign.trials : std::stoll(stopped_at);
  EnvelopeTrials e;
  for (std::int64_t t : RandomlyRetainedTrials(c.campaign, effective)) {
    if (kept.count(t)) e.sample.push_back(t);
  }
  e.unbiased = e.sample.size() >= 3;
  if (!e.unbiased) e.sample = kept_list;
  for (std::int64_t t : worst) {
    if (kept.count(t) && e.overlay.size() < 3) e.overlay.push_back(t);
  }
  return e;
}

// One panel per error channel with anything over time: the envelope of the sample, the overlay drawn over it.
std::vector<EnvelopePanel> EnvelopePanels(const Ledger& ledger, const EnvelopeTrials& e, const std::string& key_metric) {
  std::map<std::int64_t, SeriesTable> series;  // only the traces drawn
  for (const std::vector<std::int64_t>* trials : {&e.sample, &e.overlay}) {
    for (std::int64_t t : *trials) {
      if (!series.count(t)) series.emplace(t, ParseSeriesCsv(ledger.Series(t)));
    }
  }
  std::vector<EnvelopePanel> panels;
  for (const analysis::ErrorChannel& ch : analysis::ErrorChannels()) {
    if (e.sample.empty()) break;
    EnvelopePanel panel{std::string(ch.name) + " error", ch.axis_label, MakeEnvelope(Traces(series, e.sample, ch.series_column), 400), {}};
    if (panel.envelope.t.size() < 2) continue;  // traces of trials that failed at once: nothing over time
    const std::vector<Trace> worst_traces = Traces(series, e.overlay, ch.series_column);
    for (std::size_t k = 0; k < e.overlay.size(); ++k) {
      if (worst_traces[k].t.size() < 2) continue;
      panel.overlays.emplace_back(fmt::format("trial {} (worst {} #{})", e.overlay[k], key_metric, k + 1), worst_traces[k]);
    }
    panels.push_back(std::move(panel));
  }
  return panels;
}

// The errors over time, from the retained traces, if any are usable.
void AddEnvelopeFigure(const Ledger& ledger, const std::vector<std::int64_t>& worst, ReportContent* c, FigureScript* figures) {
  const EnvelopeTrials e = ChooseEnvelopeTrials(ledger, *c, worst);
  const std::vector<EnvelopePanel> panels = EnvelopePanels(ledger, e, c->key_metric);
  if (panels.empty()) return;
  figures->Add(c,
               {"envelopes.svg", "Errors over time",
                fmt::format("Median and 5-95% band over time of {} {} trials' retained traces (every {}th sample), log scale; "
                            "the {} trials worst by {} drawn over them.",
                            e.sample.size(), e.unbiased ? "randomly chosen" : "retained (failures and worst first: biased)",
                            c->campaign.retention.stride, e.overlay.size(), c->key_metric),
                "envelopes"},
               EnvelopeFigure(figures->Svg("envelopes.svg"), panels));
}

// Identified rate against chosen gain, for the channels with rates.
void AddRateFigure(ReportContent* c, FigureScript* figures) {
  std::vector<const analysis::ChannelRates*> fitted;
  for (const analysis::ChannelRates& ch : c->rates) {
    if (ch.kind != analysis::ChannelRates::Kind::kNoWindows) fitted.push_back(&ch);
  }
  if (fitted.empty()) return;
  std::string lines, one_gain;  // the channels drawn each way
  for (const analysis::ChannelRates* ch : fitted) {
    std::string& list = ch->kind == analysis::ChannelRates::Kind::kLine ? lines : one_gain;
    list += (list.empty() ? "" : ", ") + ch->channel;
  }
  std::string caption = fmt::format("Each trial's identified decay rate is expressed as the gain a zero-order hold of {:g} s needs "
                                    "for it, k_hat.", c->campaign.base.control_period);
  if (!lines.empty()) {
    caption += fmt::format(" {}: one point per trial, k_hat against the gain it was given; solid: least-squares line with "
                           "its {:.0f}% band; dashed: k_hat = k, a loop that decays exactly as designed.",
                           lines, 100 * c->options.confidence);
  }
  if (!one_gain.empty()) {
    caption += " " + one_gain + ": every trial had the same gain k, so no line k_hat = alpha k + beta can be fitted; the "
               "histogram of k_hat - k shows how the trials' rates spread about k (dashed: k_hat = k; solid: their mean; "
               "alpha = mean k_hat / k).";
  }
  figures->Add(c,
               {"rates.svg", lines.empty() ? "Identified rate at the one chosen gain" : "Identified rate against chosen gain",
                caption, "rates"},
               RateFigure(figures->Svg("rates.svg"), fitted, c->options.confidence));
}

// Scatter panels of the strongest drivers (distinct inputs, at most 3); when the target is failure,
// against the metric of the requirement violated most (with its value drawn), else the key metric.
std::vector<ScatterPanel> DriverPanels(const ReportContent& c, const std::vector<Ledger::Row>& rows) {
  std::vector<ScatterPanel> scatter;
  std::set<std::string> used;
  for (const analysis::InputLink& l : c.drivers) {
    if (scatter.size() == 3 || used.count(l.input)) continue;
    used.insert(l.input);
    const auto on_metric = std::find_if(c.violated.begin(), c.violated.end(), [](const RequirementFailures& v) { return !v.requirement.OverTime(); });
    const std::string metric = l.target != "failure" ? l.target : on_metric == c.violated.end() ? c.key_metric : on_metric->requirement.metric;
    const int column = MetricIndex(metric);
    ScatterPanel panel{l.input, metric, {}, {}, {}, std::nullopt, l.rho};
    const std::vector<double>& x = c.stats.inputs.at(l.input);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (!std::isfinite(rows[i].metrics[column])) continue;
      panel.x.push_back(x[i]), panel.y.push_back(rows[i].metrics[column]), panel.failed.push_back(rows[i].outcome != "pass");
    }
    const std::vector<Threshold> t = ThresholdsOf(c.campaign, metric);
    if (l.target == "failure" && on_metric != c.violated.end()) {
      panel.threshold = ThresholdOf(on_metric->requirement);
    } else if (!t.empty()) {
      panel.threshold = t.front();
    }
    if (panel.x.size() >= 2) scatter.push_back(std::move(panel));
  }
  return scatter;
}

// The strongest drivers' scatter plots, if any has two points.
void AddDriverFigure(const std::vector<Ledger::Row>& rows, ReportContent* c, FigureScript* figures) {
  const std::vector<ScatterPanel> scatter = DriverPanels(*c, rows);
  if (scatter.empty()) return;
  figures->Add(c,
               {"drivers.svg", "Strongest drivers",
                "The dispersed inputs most rank-correlated with " + c->drivers_target +
                    (c->drivers_target == "failure" && !c->violated.empty()
                         ? ", against the metric of the requirement violated most, \"" + c->violated.front().requirement.text + "\""
                         : "") +
                    ", one trial per point (red: trials that did not pass).",
                "drivers"},
               ScatterFigure(figures->Svg("drivers.svg"), scatter));
}

// Runs gnuplot once over the script and returns each figure's SVG text by file name; throws
// std::runtime_error if gnuplot fails or leaves a figure without an SVG.
std::map<std::string, std::string> DrawFigures(const FigureScript& figures, const ReportContent& c) {
  if (!figures.script.empty()) RunGnuplot(figures.script);
  std::map<std::string, std::string> svg;
  for (const ReportFigure& f : c.figures) {
    svg[f.file] = ReadText(figures.Svg(f.file));
    if (svg[f.file].find("<svg") == std::string::npos) throw std::runtime_error("gnuplot wrote no SVG to " + figures.Svg(f.file));
  }
  return svg;
}

// report.html (figures inline) and report.md into `folder`.
void WritePages(const ReportContent& c, const std::map<std::string, std::string>& svg, const fs::path& folder) {
  WriteFileAtomically((folder / "report.html").string(), ReportHtml(c, svg));
  WriteFileAtomically((folder / "report.md").string(), ReportMarkdown(c));
}

// Moves `partial` to `out` whole: the old report (if any) aside, the new one in, the old one gone
// (or back, if the move fails: then InputError).
void MoveIntoPlace(const fs::path& partial, const fs::path& out) {
  std::error_code ec;
  const fs::path old = out.string() + ".old";
  fs::remove_all(old, ec);
  const bool replacing = fs::exists(out, ec);
  if (replacing) fs::rename(out, old, ec);
  if (ec) throw InputError(out.string() + ": cannot replace the old report (" + ec.message() + ")");
  fs::rename(partial, out, ec);
  if (ec) {
    std::error_code ignored;
    if (replacing) fs::rename(old, out, ignored);
    throw InputError(out.string() + ": cannot write the report (" + ec.message() + ")");
  }
  fs::remove_all(old, ec);
}

}  // namespace

std::string FigureScript::Svg(const std::string& name) const { return fs::absolute(fs::path(folder) / name).string(); }

void FigureScript::Add(ReportContent* c, ReportFigure figure, const std::string& figure_script) {
  c->figures.push_back(std::move(figure));
  script += figure_script;
}

std::vector<Trace> Traces(const std::map<std::int64_t, SeriesTable>& series, const std::vector<std::int64_t>& trials,
                          const std::string& column) {
  std::vector<Trace> out;
  for (std::int64_t t : trials) {
    const SeriesTable& table = series.at(t);
    const int col = table.Column(column);
    Trace& tr = out.emplace_back();
    for (const std::vector<double>& row : table.rows) {
      if (static_cast<int>(row.size()) > col && std::isfinite(row[col])) tr.t.push_back(row[0]), tr.y.push_back(row[col]);
    }
  }
  return out;
}

ReportSummary WriteCampaignReport(const std::string& dir, const ReportOptions& options) {
  const Ledger ledger(dir);
  const std::vector<Ledger::Row> rows = ledger.Rows();
  ReportContent c = LoadContent(ledger, dir, options);
  const std::vector<std::int64_t> worst = ComputeContent(ledger, rows, &c);

  const fs::path out = ReportFolder(dir, options.out_dir);
  const fs::path partial = MakePartialFolder(out);
  FigureScript figures{(partial / "figures").string(), ""};
  if (c.subset && c.subset->estimate.status != "incomplete") {
    figures.Add(&c,
                {"subset_levels.svg", "Subset simulation: the levels against the trials spent",
                 "Each point is a level's P[g <= b_l] (the product of the conditional probabilities so far) at the trials spent by "
                 "its end, labelled with its threshold b_l on the margin; the last, in red, is the estimate with its interval.",
                 "rare"},
                SubsetFigure(figures.Svg("subset_levels.svg"), c.subset->estimate, c.campaign.estimator.subset.confidence));
  }
  AddSearchFigures(&c, &figures);
  AddDistributionFigures(&c, &figures);
  AddEnvelopeFigure(ledger, worst, &c, &figures);
  AddRateFigure(&c, &figures);
  AddFailureAnalysis(ledger, rows, &c, &figures);
  AddDriverFigure(rows, &c, &figures);
  WritePages(c, DrawFigures(figures, c), partial);
  MoveIntoPlace(partial, out);

  ReportSummary summary;
  summary.html = (out / "report.html").string();
  summary.markdown = (out / "report.md").string();
  for (const ReportFigure& f : c.figures) summary.figures.push_back((out / "figures" / f.file).string());
  return summary;
}

}  // namespace dasr
