#include "reports/search_section.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <functional>
#include <limits>
#include <numbers>

#include "campaign/input_space.h"
#include "campaign/parameters.h"
#include "campaign/run_subset.h"
#include "reports/escape.h"
#include "reports/report_numbers.h"
#include "stl/formula.h"
#include "stl/monitor.h"

namespace dasr {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// A trial's signal (stl/formula.h Signals()) at one series row; NaN for one the series lacks.
double SignalAt(const SeriesRow& r, const std::string& name) {
  const auto largest = [](const Eigen::VectorXd& v) { return v.size() > 0 ? v.cwiseAbs().maxCoeff() : 0.0; };
  if (name == "ee_position_error_m") return r.ee_position_error.norm();
  if (name == "ee_attitude_error_deg") return r.ee_rotation_error_deg.norm();
  if (name == "base_position_error_m") return r.base_position_error.norm();
  if (name == "base_attitude_error_deg") return r.base_rotation_error_deg.norm();
  if (name == "joint_rate_rad_s") return std::max(largest(r.theta_dot_a), largest(r.theta_dot_b));
  if (name == "wheel_speed_rad_s") return largest(r.wheel_speeds);
  if (name == "joint_rate_error_rad_s") return r.joint_rate_error;
  if (name == "sigma_min_Jm") return r.sigma_min_Jm_lower_bound;
  if (name == "sigma_min_JTwb") return r.sigma_min_JTwb;
  if (name == "momentum_residual_Ns") return r.momentum_residual;
  return std::numeric_limits<double>::quiet_NaN();
}

// The signal a metric folds, or "".
std::string SignalOfMetric(const std::string& metric) {
  static const std::map<std::string, std::string> signals = {
      {"max_position_error_m", "ee_position_error_m"},         {"final_position_error_m", "ee_position_error_m"},
      {"max_attitude_error_deg", "ee_attitude_error_deg"},     {"final_attitude_error_deg", "ee_attitude_error_deg"},
      {"max_base_position_error_m", "base_position_error_m"},  {"max_base_attitude_error_deg", "base_attitude_error_deg"},
      {"momentum_residual", "momentum_residual_Ns"},           {"peak_joint_rate_rad_s", "joint_rate_rad_s"},
      {"peak_wheel_speed_rad_s", "wheel_speed_rad_s"},         {"min_sigma_Jm", "sigma_min_Jm"},
      {"min_sigma_JTwb", "sigma_min_JTwb"},                   {"max_joint_rate_error_rad_s", "joint_rate_error_rad_s"}};
  const auto it = signals.find(metric);
  return it == signals.end() ? "" : it->second;
}

Trace TraceOf(const std::vector<SeriesRow>& series, const std::string& signal) {
  Trace t;
  for (const SeriesRow& r : series) {
    const double y = SignalAt(r, signal);
    if (std::isfinite(y)) t.t.push_back(r.t), t.y.push_back(y);
  }
  return t;
}

// Every atom of a formula, and the windows of the temporal operators evaluated at time 0 (those with
// no temporal operator above them), resolved with the trial's anchors.
void Walk(const stl::Node& n, const stl::Anchors& anchors, bool at_zero, std::vector<const stl::Node*>* atoms,
          std::vector<std::pair<double, double>>* windows) {
  if (n.kind == stl::Node::Kind::kAtom) {
    atoms->push_back(&n);
    return;
  }
  const bool temporal = n.kind == stl::Node::Kind::kAlways || n.kind == stl::Node::Kind::kEventually || n.kind == stl::Node::Kind::kUntil;
  if (temporal && at_zero) {
    const double a = std::max(0.0, anchors.Resolve(n.a));
    windows->emplace_back(a, std::max(a, std::min(anchors.end, anchors.Resolve(n.b))));
  }
  for (const auto& child : n.children) Walk(*child, anchors, at_zero && !temporal, atoms, windows);
}

// The counterexample's panels: each signal the requirement reads, with its threshold and windows.
std::vector<TracePanel> Panels(const Campaign& campaign, const Requirement& r, const Eigen::VectorXd& u) {
  const TrialRecord record = EvaluateTrial(campaign, u, /*record_series=*/true);
  std::vector<TracePanel> panels;
  if (record.series.empty()) return panels;
  if (r.OverTime()) {
    TrialEdit edit(campaign.base);
    campaign.inputs.Apply(u, &edit);
    Scenario scenario;
    std::string why;
    const stl::Anchors anchors = edit.Build(&scenario, &why) ? stl::AnchorsOf(scenario) : stl::AnchorsOf(campaign.base);
    std::vector<const stl::Node*> atoms;
    std::vector<std::pair<double, double>> windows;
    Walk(r.formula->root(), anchors, true, &atoms, &windows);
    for (const stl::Node* atom : atoms) {
      const stl::Signal& s = stl::Signals()[static_cast<std::size_t>(atom->signal)];
      TracePanel p;
      p.title = s.name;
      p.ylabel = fmt::format("{} [{}]", s.name, s.unit);
      p.traces.push_back({"counterexample", TraceOf(record.series, s.name)});
      const double c = atom->log ? std::pow(10.0, atom->threshold) : atom->threshold;
      p.threshold = Threshold{c, fmt::format("{} {:g}", atom->below ? "<" : ">", c)};
      p.windows = windows;
      if (!p.traces.front().second.t.empty()) panels.push_back(std::move(p));
    }
    return panels;
  }
  const auto add = [&](const std::string& signal, const std::string& unit, std::optional<Threshold> threshold) {
    TracePanel p;
    p.title = signal;
    p.ylabel = signal + " [" + unit + "]";
    p.traces.push_back({"counterexample", TraceOf(record.series, signal)});
    p.threshold = threshold;
    if (!p.traces.front().second.t.empty()) panels.push_back(std::move(p));
  };
  if (r.metric == "base_hold_s") {  // the hold is of both base errors within their tolerances
    const double p = campaign.base.base_hold_position_tolerance, q = campaign.base.base_hold_attitude_tolerance * kRadToDeg;
    add("base_position_error_m", "m", Threshold{p, fmt::format("hold tolerance {:g}", p)});
    add("base_attitude_error_deg", "deg", Threshold{q, fmt::format("hold tolerance {:g}", q)});
  } else if (const std::string signal = SignalOfMetric(r.metric); !signal.empty()) {
    const stl::Signal* s = nullptr;
    for (const stl::Signal& x : stl::Signals()) s = signal == x.name ? &x : s;
    add(signal, s ? s->unit : "", Threshold{r.value, fmt::format("{} {:g}", r.op, r.value)});
  }
  return panels;
}

const Requirement& Searched(const ReportContent& c) {
  return c.campaign.requirements[static_cast<std::size_t>(c.search->falsify.requirement)];
}

// The section's key-value table, shared by both pages.
std::vector<std::pair<std::string, std::string>> Summary(const ReportContent& c) {
  const SearchContent& s = *c.search;
  const SearchSummary& e = s.found.search;
  const Falsify& f = s.falsify;
  std::vector<std::pair<std::string, std::string>> t = {
      {"requirement", Searched(c).text},
      {"method", fmt::format("{} (population {}, seed {}, k = {:g})", ToString(f.search.method), f.search.population, f.search.seed,
                             f.sigma_bound)},
      {"status", e.status == "violated" ? "violated" : e.status == "budget" ? "not violated within the evaluations recorded" : e.status},
      {"evaluations", std::to_string(e.evaluations)},
      {"lowest robustness", e.best_index >= 0 ? fmt::format("{} (trial {})", FormatNumber(e.best), e.best_index) : "-"},
      {"first violation", e.first_violation >= 0 ? fmt::format("trial {} (evaluation {})", e.first_violation, e.first_violation + 1) : "none"}};
  if (s.found.counterexample_row) {
    t.push_back({s.found.search.first_violation >= 0 ? "counterexample" : "closest to violation",
                 fmt::format("trial {}, outcome {}{}{}", s.found.counterexample, s.found.counterexample_row->outcome,
                             s.found.counterexample_row->detail.empty() ? "" : ": ", s.found.counterexample_row->detail)});
    t.push_back({"reproduce with", s.replay});
  }
  return t;
}

constexpr const char* kIntro =
    "A search for the input that breaks the requirement: each evaluation is a trial at a point the optimiser chose in the "
    "input space (a bounded input over its support, an unbounded one within k standard deviations of nominal), its "
    "robustness the requirement's margin (> 0 iff met). The rows are the points it visited, not a random sample: the "
    "distributions and correlations further down describe those points, not the campaign's trials.";

const std::vector<std::string> kInputHeader = {"input [SI units]", "at u = 0 (nominal)", "counterexample"};

}  // namespace

void GatherSearch(const Ledger& ledger, const std::vector<Ledger::Row>& rows, ReportContent* c) {
  const std::optional<Falsify> f = StoredSearch(c->campaign, ledger);
  if (!f) return;
  SearchContent s;
  s.falsify = *f;
  s.found = StoredSearchSummary(c->campaign, *f, ledger);
  const Campaign searched = SearchedCampaign(c->campaign, *f);
  for (const Ledger::Row& row : rows) s.robustness.push_back(SubsetMargin(searched, row));
  if (s.found.counterexample_row) {
    const Ledger::Row& row = *s.found.counterexample_row;
    for (const auto& [parameter, nominal, found] : InputsBesideNominal(c->campaign, row)) s.inputs.push_back({parameter, nominal, found});
    const std::string dir = std::filesystem::absolute(c->dir).lexically_normal().string();
    s.replay = ShellQuote(c->options.program) + " replay " + ShellQuote(dir) + " " + std::to_string(row.trial);
    s.panels = Panels(c->campaign, c->campaign.requirements[static_cast<std::size_t>(f->requirement)], ParseU(row.u));
  }
  c->search = std::move(s);
}

std::vector<std::string> SearchFindings(const ReportContent& c) {
  const SearchContent& s = *c.search;
  const SearchSummary& e = s.found.search;
  std::vector<std::string> out;
  if (e.first_violation >= 0) {
    out.push_back(fmt::format("\"{}\" is violated: the search by {} found a counterexample at evaluation {} (trial {}, robustness {}).",
                              Searched(c).text, ToString(s.falsify.search.method), e.first_violation + 1, e.first_violation,
                              FormatNumber(s.robustness.at(static_cast<std::size_t>(e.first_violation)))));
  } else {
    out.push_back(fmt::format("\"{}\" held in all {} evaluations of the search by {}; the closest to violation has robustness {} (trial {}).",
                              Searched(c).text, e.evaluations, ToString(s.falsify.search.method), FormatNumber(e.best), e.best_index));
  }
  out.push_back("The rows are the points a search chose, not a random sample: the statistics below describe those points, "
                "not the campaign's trials.");
  return out;
}

void AddSearchFigures(ReportContent* c, FigureScript* figures) {
  if (!c->search) return;
  figures->Add(c,
               {"search_progress.svg", "The search: robustness against evaluations",
                "Each point is one evaluation's robustness (the requirement's margin; below 0 it is violated); the step line is the "
                "lowest so far, and each grey bar a generation's range from its lowest to its highest, at its median.",
                "search"},
               SearchFigure(figures->Svg("search_progress.svg"), c->search->robustness, c->search->found.search.generations));
  if (c->search->panels.empty()) return;
  figures->Add(c,
               {"search_counterexample.svg", "The counterexample's signals",
                "The counterexample run again with its full series: each signal the requirement reads, with its threshold (dashed) and "
                "the windows the requirement's temporal operators look at from t = 0 (shaded).",
                "search"},
               TraceFigure(figures->Svg("search_counterexample.svg"), c->search->panels));
}

std::string SearchSectionHtml(const ReportContent& c, const std::string& figures) {
  const auto row = [](const std::vector<std::string>& cells, bool header) {
    std::string s = "<tr>";
    for (const std::string& x : cells) s += (header ? "<th>" : "<td>") + HtmlEscape(x) + (header ? "</th>" : "</td>");
    return s + "</tr>\n";
  };
  std::string h = "<h2 id=\"search\">Falsification</h2>\n<p>" + HtmlEscape(kIntro) + "</p>\n<table>\n";
  for (const auto& [k, v] : Summary(c)) h += row({k, v}, false);
  h += "</table>\n";
  if (!c.search->inputs.empty()) {
    h += "<h3>Its inputs</h3>\n<table>\n" + row(kInputHeader, true);
    for (const auto& r : c.search->inputs) h += row(r, false);
    h += "</table>\n";
  }
  return h + figures;
}

std::string SearchSectionMarkdown(const ReportContent& c) {
  const auto row = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const std::string& x : cells) s += " " + MarkdownEscape(x) + " |";
    return s + "\n";
  };
  std::string m = "\n## Falsification\n\n" + MarkdownEscape(kIntro) + "\n\n| | |\n|---|---|\n";
  for (const auto& [k, v] : Summary(c)) m += row({k, v});
  if (!c.search->inputs.empty()) {
    m += "\n### Its inputs\n\n" + row(kInputHeader) + "|---|---|---|\n";
    for (const auto& r : c.search->inputs) m += row(r);
  }
  return m;
}

}  // namespace dasr
