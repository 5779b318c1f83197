#include "reports/subset_section.h"

#include <cmath>
#include <fmt/format.h>

#include "reports/escape.h"
#include "reports/report_numbers.h"

namespace dasr {
namespace {

// The section's tables as rows of cells (plain text), shared by both pages.
struct Tables {
  std::vector<std::pair<std::string, std::string>> estimate;
  std::vector<std::vector<std::string>> levels;
  std::vector<std::vector<std::string>> trials;  ///< the most probable failure point, then the failure samples
};

const std::vector<std::string> kLevelHeader = {"level", "threshold b_l (margin)", "P(level | previous)", "P[g <= b_l]",
                                               "gamma (eq. 29)", "delta_l", "acceptance", "trials so far"};
const std::vector<std::string> kTrialHeader = {"", "trial", "|u|", "metric", "inputs", "reproduce with"};

Tables Gather(const ReportContent& c) {
  const SubsetContent& s = *c.subset;
  const SubsetSummary& e = s.estimate;
  const SubsetOptions& o = c.campaign.estimator.subset;
  Tables t;
  t.estimate = {
      {"requirement", c.campaign.requirements[static_cast<std::size_t>(c.campaign.estimator.requirement)].text},
      {"status", e.status},
      {"failure probability p", FormatNumber(e.probability)},
      {fmt::format("{:.0f}% interval (lognormal)", 100 * o.confidence), "[" + FormatNumber(e.lower) + ", " + FormatNumber(e.upper) + "]"},
      {"coefficient of variation", fmt::format("{:.3f}", e.cov)},
      {"trials", std::to_string(e.evaluations)},
      {"plain Monte Carlo trials for the same coefficient of variation", FormatNumber(e.monte_carlo_equivalent)},
      {"samples per level N, p0, sampler",
       fmt::format("{}, {}, {}", o.samples_per_level, o.p0,
                   o.sampler == SubsetOptions::Sampler::kAdaptiveConditional ? "adaptive conditional" : "modified Metropolis")}};
  if (s.importance) {
    const ImportanceSummary& i = *s.importance;
    t.estimate.push_back({"importance sampling: status", i.status});
    if (i.status == "done") {
      t.estimate.push_back({"importance sampling: p", FormatNumber(i.probability)});
      t.estimate.push_back({fmt::format("importance sampling: {:.0f}% interval (central limit)", 100 * o.confidence),
                            "[" + FormatNumber(i.lower) + ", " + FormatNumber(i.upper) + "]"});
      t.estimate.push_back({"importance sampling: coefficient of variation", fmt::format("{:.3f}", i.cov)});
      t.estimate.push_back({"importance sampling: trials, failed, effective sample size",
                            fmt::format("{}, {}, {:.0f}", i.evaluations, i.failures, i.effective_sample_size)});
    }
  }
  double p = 1.0;
  for (std::size_t l = 0; l < e.levels.size(); ++l) {
    const SubsetLevel& L = e.levels[l];
    p *= L.probability;
    t.levels.push_back({std::to_string(l), FormatNumber(L.threshold), FormatNumber(L.probability), FormatNumber(p),
                        fmt::format("{:.2f}", L.gamma), fmt::format("{:.3f}", L.cov),
                        std::isnan(L.acceptance) ? "-" : fmt::format("{:.2f}", L.acceptance), std::to_string(L.evaluations)});
  }
  const auto add = [&](const std::string& what, const WorstTrial& w, double norm) {
    if (w.trial < 0) return;
    const std::string metric = w.metrics.empty() ? "" : FormatAgainst(w.metrics[0].second, w.metrics[0].first, c.campaign.requirements);
    t.trials.push_back({what, std::to_string(w.trial), std::isnan(norm) ? "" : fmt::format("{:.3f}", norm), metric, w.inputs, w.replay});
  };
  add("most probable failure point sampled", s.most_probable, e.most_probable_failure_norm);
  for (const WorstTrial& w : s.failures) add("failure sample", w, std::nan(""));
  return t;
}

constexpr const char* kIntro =
    "Subset simulation (Au & Beck 2001) reaches the failure region level by level: each level keeps the p0 N points of lowest "
    "margin g (g > 0 iff the requirement is met) and grows Markov chains from them that stay below the level's threshold, so "
    "that p = p0^(m-1) N_f / N. The coefficient of variation sums the levels' (with the chains' correlation), taking the "
    "levels as uncorrelated: it is a little optimistic (about 15% on the test problems of tests/rare).";

}  // namespace

std::string SubsetSectionHtml(const ReportContent& c, const std::string& figures) {
  const Tables t = Gather(c);
  const auto row = [](const std::vector<std::string>& cells, bool header) {
    std::string s = "<tr>";
    for (const std::string& x : cells) s += (header ? "<th>" : "<td>") + HtmlEscape(x) + (header ? "</th>" : "</td>");
    return s + "</tr>\n";
  };
  std::string h = "<h2 id=\"rare\">Failure probability by subset simulation</h2>\n<p>" + HtmlEscape(kIntro) + "</p>\n<table>\n";
  for (const auto& [k, v] : t.estimate) h += row({k, v}, false);
  h += "</table>\n<h3>Levels</h3>\n<table>\n" + row(kLevelHeader, true);
  for (const auto& r : t.levels) h += row(r, false);
  h += "</table>\n" + figures;
  if (!t.trials.empty()) {
    h += "<h3>Failure points</h3>\n<table>\n" + row(kTrialHeader, true);
    for (const auto& r : t.trials) h += row(r, false);
    h += "</table>\n";
  }
  return h;
}

std::string SubsetSectionMarkdown(const ReportContent& c) {
  const Tables t = Gather(c);
  const auto row = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const std::string& x : cells) s += " " + MarkdownEscape(x) + " |";
    return s + "\n";
  };
  const auto rule = [](std::size_t n) {
    std::string s = "|";
    for (std::size_t i = 0; i < n; ++i) s += "---|";
    return s + "\n";
  };
  std::string m = "\n## Failure probability by subset simulation\n\n" + MarkdownEscape(kIntro) + "\n\n| | |\n|---|---|\n";
  for (const auto& [k, v] : t.estimate) m += row({k, v});
  m += "\n### Levels\n\n" + row(kLevelHeader) + rule(kLevelHeader.size());
  for (const auto& r : t.levels) m += row(r);
  if (!t.trials.empty()) {
    m += "\n### Failure points\n\n" + row(kTrialHeader) + rule(kTrialHeader.size());
    for (const auto& r : t.trials) m += row(r);
  }
  return m;
}

}  // namespace dasr
