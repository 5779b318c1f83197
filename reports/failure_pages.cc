// The failure analysis and the worst-trials sentence of the campaign report, as HTML and as
// Markdown. User text (details, requirement text, commands) passes through the escape given.
#include <fmt/format.h>
#include <map>

#include "reports/escape.h"
#include "reports/failure_analysis.h"
#include "reports/report_figures.h"
#include "reports/report_numbers.h"

namespace dasr {
namespace {

constexpr std::size_t kTrialsNamed = 20;  // per failure group

// "3, 4, 6" (the first kTrialsNamed, then how many more).
std::string TrialList(const std::vector<std::int64_t>& trials) {
  std::string s;
  for (std::size_t i = 0; i < trials.size() && i < kTrialsNamed; ++i) s += (i ? ", " : "") + std::to_string(trials[i]);
  if (trials.size() > kTrialsNamed) s += fmt::format(" and {} more", trials.size() - kTrialsNamed);
  return s;
}

// "12 of 30 trials did not pass: 6 numerical_failure, 6 requirement_violated."
std::string FailureCount(const ReportContent& c) {
  std::map<std::string, std::size_t> by_outcome;
  for (const FailureGroup& g : c.failure_groups) by_outcome[g.outcome] += g.trials.size();
  std::string s = fmt::format("{} of {} trials did not pass:", c.failures, c.stats.n);
  for (const auto& [outcome, n] : by_outcome) s += fmt::format("{} {} {}", s.back() == ':' ? "" : ",", n, outcome);
  return s + ".";
}

// The table rows (cells as plain text) of the failures by outcome, detail and base_hold_end.
std::vector<std::vector<std::string>> GroupRows(const ReportContent& c) {
  std::vector<std::vector<std::string>> rows = {{"outcome", "detail", "base_hold_end", "trials", "which"}};
  for (const FailureGroup& g : c.failure_groups) {
    rows.push_back({g.outcome, g.detail.empty() ? "-" : g.detail, g.base_hold_end, std::to_string(g.trials.size()), TrialList(g.trials)});
  }
  return rows;
}

// The table rows of the violated requirements.
std::vector<std::vector<std::string>> ViolatedRows(const ReportContent& c) {
  std::vector<std::vector<std::string>> rows = {{"requirement", "violated in", "worst value", "signal drawn", "traces drawn"}};
  for (const RequirementFailures& v : c.violated) {
    const std::string unit = MetricUnit(v.requirement.metric);
    const bool over_time = v.requirement.OverTime();  // its worst is the lowest robustness
    rows.push_back({v.requirement.text, fmt::format("{} trials", v.trials.size()),
                    over_time ? "robustness " + FormatNumber(v.worst)
                              : FormatAgainst(v.worst, v.requirement.metric, c.campaign.requirements) + (unit.empty() ? "" : " " + unit),
                    over_time ? "none: a requirement over time" : v.signal.empty() ? "none: no series column gives " + v.requirement.metric : v.signal,
                    fmt::format("{} of {} (retained traces)", v.drawn.size(), v.trials.size())});
  }
  return rows;
}

std::string HtmlTable(const std::vector<std::vector<std::string>>& rows) {
  std::string s = "<table>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s += "<tr>";
    for (const std::string& cell : rows[i]) s += (i == 0 ? "<th>" : "<td>") + HtmlEscape(cell) + (i == 0 ? "</th>" : "</td>");
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

std::string MarkdownTable(const std::vector<std::vector<std::string>>& rows) {
  std::string s;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s += "|";
    for (const std::string& cell : rows[i]) s += " " + MarkdownEscape(cell) + " |";
    s += "\n";
    if (i == 0) {
      s += "|";
      for (std::size_t k = 0; k < rows[0].size(); ++k) s += "---|";
      s += "\n";
    }
  }
  return s;
}

}  // namespace

std::string FailureSectionHtml(const ReportContent& c, const std::string& figures) {
  if (c.failures == 0) return "";
  std::string h = "<h2 id=\"failures\">Failure analysis</h2>\n<p>" + HtmlEscape(FailureCount(c)) + "</p>\n";
  h += "<h3>By outcome, detail and base_hold_end</h3>\n" + HtmlTable(GroupRows(c));
  if (!c.violated.empty()) h += "<h3>Violated requirements</h3>\n" + HtmlTable(ViolatedRows(c));
  return h + figures;
}

std::string FailureSectionMarkdown(const ReportContent& c) {
  if (c.failures == 0) return "";
  std::string m = "\n## Failure analysis\n\n" + MarkdownEscape(FailureCount(c)) + "\n\n" + MarkdownTable(GroupRows(c));
  if (!c.violated.empty()) m += "\n### Violated requirements\n\n" + MarkdownTable(ViolatedRows(c));
  return m;
}

std::string WorstTrialsIntro(const ReportContent& c, const std::function<std::string(const std::string&)>& code,
                             const std::function<std::string(const std::string&)>& escape) {
  const std::size_t passing = c.worst.size() - static_cast<std::size_t>(c.failures_listed);
  const std::string largest = fmt::format("{} passing trials with the largest ", passing) + code(c.key_metric);
  std::string s;
  if (c.failures == 0) {
    s = escape("No trial failed: the ") + largest + ".";
  } else if (c.failures_listed == c.failures) {
    s = escape(fmt::format("All {} trials that did not pass", c.failures)) + (passing > 0 ? ", then the " + largest : "") + ".";
  } else {
    s = escape(fmt::format("{} of the {} trials that did not pass are shown (the first in trial order); ", c.failures_listed,
                           c.failures)) +
        code(c.export_command) + escape(" writes every trial, with its outcome and detail, to trials.csv in the campaign folder.");
  }
  return s + escape(" Each command reruns its trial bit for bit and writes its full time series.");
}

}  // namespace dasr
