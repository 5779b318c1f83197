#include "cli/stats_command.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <nlohmann/json.hpp>

#include "analysis/statistics.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"
#include "campaign/metrics.h"

namespace dasr {

std::string CampaignStatsText(const std::string& dir, double confidence) {
  const Ledger ledger(dir);
  const Campaign campaign = ParseCampaign(ledger.Manifest("campaign_text"), ledger.Manifest("campaign_source"));
  const std::vector<Ledger::Row> rows = ledger.Rows();
  const auto& metrics = NumericMetrics();
  const std::int64_t n = static_cast<std::int64_t>(rows.size());
  std::string out = fmt::format("campaign {}: {} of {} trials recorded; confidence {:.0f}%\n", campaign.name, n,
                                campaign.trials, 100 * confidence);
  if (n == 0) return out;

  const std::int64_t passed = std::count_if(rows.begin(), rows.end(), [](const Ledger::Row& r) { return r.outcome == "pass"; });
  const analysis::Proportion pass = analysis::ClopperPearson(passed, n, confidence);
  out += fmt::format("pass rate {}/{} = {:.4f}, Clopper-Pearson interval [{:.4f}, {:.4f}]\n", passed, n, pass.estimate,
                     pass.lower, pass.upper);
  out += "\nrequirements\n";
  for (const Requirement& req : campaign.requirements) {
    const int column = MetricIndex(req.metric);
    std::int64_t met = 0;
    for (const Ledger::Row& r : rows) met += req.Holds(r.metrics[column]) ? 1 : 0;
    const analysis::Proportion p = analysis::ClopperPearson(met, n, confidence);
    out += fmt::format("  {:<40} met {}/{}: in at least {:.2f}% of cases with {:.0f}% confidence (interval [{:.4f}, {:.4f}])\n",
                       req.text, met, n, 100 * analysis::LowerBound(met, n, confidence), 100 * confidence, p.lower, p.upper);
  }
  out += fmt::format("  (0 failures in N trials proves 'met in >= 99%' at {:.0f}% confidence once N >= {})\n", 100 * confidence,
                     analysis::TrialsNeeded(0.99, confidence));

  out += fmt::format("\n{:<28} {:>12} {:>12} {:>27} {:>12} {:>27}\n", "metric", "mean", "sd", "mean interval", "median",
                     "95th percentile [bounds]");
  std::vector<std::vector<double>> columns(metrics.size());
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    for (const Ledger::Row& r : rows) {
      if (std::isfinite(r.metrics[m])) columns[m].push_back(r.metrics[m]);
    }
    if (columns[m].empty()) continue;
    const analysis::MeanInterval mean = analysis::StudentT(columns[m], confidence);
    const analysis::QuantileInterval median = analysis::OrderStatisticInterval(columns[m], 0.5, confidence);
    const analysis::QuantileInterval p95 = analysis::OrderStatisticInterval(columns[m], 0.95, confidence);
    out += fmt::format("{:<28} {:>12.5g} {:>12.5g}   [{:>11.5g}, {:>11.5g}] {:>12.5g} {:>11.5g} [{:.5g}, {:.5g}]\n", metrics[m].name,
                       mean.mean, mean.sd, mean.lower, mean.upper, median.estimate, p95.estimate, p95.lower, p95.upper);
  }

  // Inputs: each scalar as it is, each vector by its norm; rank-correlated with metrics and failure.
  std::map<std::string, std::vector<double>> inputs;
  for (const Ledger::Row& r : rows) {
    const nlohmann::json parsed = nlohmann::json::parse(r.inputs);  // outlives the loop over its items
    for (const auto& [name, value] : parsed.items()) {
      double x = 0;
      if (value.is_number()) {
        x = value.get<double>();
      } else {
        for (const auto& v : value) x += v.get<double>() * v.get<double>();
        x = std::sqrt(x);
      }
      inputs[value.is_number() ? name : name + " (norm)"].push_back(x);
    }
  }
  std::vector<double> failed;
  for (const Ledger::Row& r : rows) failed.push_back(r.outcome == "pass" ? 0.0 : 1.0);
  struct Link {
    double rho;
    std::string input, target;
  };
  std::vector<Link> links;
  for (const auto& [name, x] : inputs) {
    if (x.size() != rows.size()) continue;
    links.push_back({analysis::Spearman(x, failed), name, "failure"});
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      std::vector<double> a, b;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        if (std::isfinite(rows[i].metrics[m])) a.push_back(x[i]), b.push_back(rows[i].metrics[m]);
      }
      if (a.size() >= 3) links.push_back({analysis::Spearman(a, b), name, metrics[m].name});
    }
  }
  links.erase(std::remove_if(links.begin(), links.end(), [](const Link& l) { return !std::isfinite(l.rho); }), links.end());
  std::sort(links.begin(), links.end(), [](const Link& a, const Link& b) { return std::abs(a.rho) > std::abs(b.rho); });
  out += "\nstrongest rank correlations (Spearman) of dispersed inputs\n";
  for (std::size_t i = 0; i < links.size() && i < 10; ++i) {
    out += fmt::format("  {:+.3f}  {} ~ {}\n", links[i].rho, links[i].input, links[i].target);
  }
  std::string failure_drivers;
  for (const Link& l : links) {
    if (l.target == "failure") failure_drivers += fmt::format("{}{} ({:+.3f})", failure_drivers.empty() ? "" : ", ", l.input, l.rho);
  }
  out += "  with failure: " + (failure_drivers.empty() ? std::string("no failures or no variation") : failure_drivers) + "\n";
  return out;
}

}  // namespace dasr
