#include "reports/failure_analysis.h"

#include <algorithm>
#include <fmt/format.h>
#include <set>
#include <tuple>

#include "campaign/metrics.h"
#include "reports/report_figures.h"
#include "reports/report_numbers.h"

namespace dasr {
namespace {

constexpr std::size_t kMaxTracesPerPanel = 20;

// The violating trials of `v` with a retained series, read into `series` (at most kMaxTracesPerPanel).
std::vector<std::int64_t> Retained(const Ledger& ledger, const RequirementFailures& v, const std::set<std::int64_t>& kept,
                                   std::map<std::int64_t, SeriesTable>* series) {
  std::vector<std::int64_t> out;
  for (std::int64_t t : v.trials) {
    if (!kept.count(t) || out.size() == kMaxTracesPerPanel) continue;
    if (!series->count(t)) series->emplace(t, ParseSeriesCsv(ledger.Series(t)));
    out.push_back(t);
  }
  return out;
}

}  // namespace

std::string SignalOf(const std::string& metric) {
  static const std::map<std::string, std::string> signals = {
      {"max_position_error_m", "ee_position_error_m"},
      {"final_position_error_m", "ee_position_error_m"},
      {"max_attitude_error_deg", "ee_attitude_error_deg"},
      {"final_attitude_error_deg", "ee_attitude_error_deg"},
      {"max_base_position_error_m", "base_position_error_m"},
      {"max_base_attitude_error_deg", "base_attitude_error_deg"},
      {"momentum_residual", "momentum_residual"},
      {"max_joint_rate_error_rad_s", "joint_rate_error_rad_s"},
      {"min_sigma_Jm", "sigma_min_Jm_lower_bound"},
      {"min_sigma_JTwb", "sigma_min_JTwb"},
  };
  const auto it = signals.find(metric);
  return it == signals.end() ? "" : it->second;
}

std::vector<FailureGroup> GroupFailures(const std::vector<Ledger::Row>& rows) {
  const int hold = TextMetricIndex("base_hold_end");
  std::vector<FailureGroup> groups;
  for (const Ledger::Row& r : rows) {
    if (r.outcome == "pass") continue;
    const std::string& end = r.texts[hold];
    auto g = std::find_if(groups.begin(), groups.end(), [&](const FailureGroup& x) {
      return std::tie(x.outcome, x.detail, x.base_hold_end) == std::tie(r.outcome, r.detail, end);
    });
    if (g == groups.end()) g = groups.insert(groups.end(), FailureGroup{r.outcome, r.detail, end, {}});
    g->trials.push_back(r.trial);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const FailureGroup& a, const FailureGroup& b) { return a.trials.size() > b.trials.size(); });
  return groups;
}

std::vector<RequirementFailures> ViolatedRequirements(const Campaign& campaign, const std::vector<Ledger::Row>& rows) {
  std::vector<RequirementFailures> out;
  for (const Requirement& r : campaign.requirements) {
    const std::size_t k = static_cast<std::size_t>(&r - campaign.requirements.data());
    RequirementFailures v{r, {}, 0.0, r.OverTime() ? "" : SignalOf(r.metric), {}};
    // Violated above the value: the worst is the largest; over time, the lowest robustness.
    const bool below = !r.OverTime() && r.op[0] == '<';
    for (const Ledger::Row& row : rows) {
      if (row.outcome != "requirement_violated") continue;
      const double margin = r.OverTime() ? Ledger::MarginsOf(campaign, row)[k] : 0.0;
      const double x = r.OverTime() ? margin : row.metrics[static_cast<std::size_t>(r.column)];
      if (r.Met(row.metrics, margin)) continue;
      if (v.trials.empty() || (below ? x > v.worst : x < v.worst)) v.worst = x;
      v.trials.push_back(row.trial);
    }
    if (!v.trials.empty()) out.push_back(std::move(v));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const RequirementFailures& a, const RequirementFailures& b) { return a.trials.size() > b.trials.size(); });
  return out;
}

void AddFailureAnalysis(const Ledger& ledger, const std::vector<Ledger::Row>& rows, ReportContent* c, FigureScript* figures) {
  c->failure_groups = GroupFailures(rows);
  c->violated = ViolatedRequirements(c->campaign, rows);
  const std::vector<std::int64_t> kept_list = ledger.SeriesTrials();
  const std::set<std::int64_t> kept(kept_list.begin(), kept_list.end());
  std::map<std::int64_t, SeriesTable> series;
  std::vector<TracePanel> panels;
  for (RequirementFailures& v : c->violated) {
    if (v.signal.empty()) continue;
    const std::vector<std::int64_t> retained = Retained(ledger, v, kept, &series);
    const std::vector<Trace> traces = Traces(series, retained, v.signal);
    TracePanel panel{"", WithUnit(v.signal), {}, Threshold{v.requirement.value, "requirement " + v.requirement.text}, {}};
    for (std::size_t k = 0; k < retained.size(); ++k) {
      if (traces[k].t.size() < 2) continue;  // failed at once: nothing over time
      v.drawn.push_back(retained[k]);
      panel.traces.emplace_back(fmt::format("trial {}", retained[k]), traces[k]);
    }
    if (panel.traces.empty()) continue;
    panel.title = fmt::format("{}: {} of {} violating trials", v.requirement.text, v.drawn.size(), v.trials.size());
    panels.push_back(std::move(panel));
  }
  if (panels.empty()) return;
  figures->Add(c,
               {"failures.svg", "Failing trials against the requirement they violate",
                fmt::format("One panel per violated requirement that a series signal gives: the retained trace of that "
                            "signal (every {}th sample) of each violating trial, up to {}; dashed red: the requirement's "
                            "value. A max_ metric is the trace's largest value, a final_ one its last, a min_ one its smallest.",
                            c->campaign.retention.stride, kMaxTracesPerPanel),
                "failures"},
               TraceFigure(figures->Svg("failures.svg"), panels));
}

}  // namespace dasr
