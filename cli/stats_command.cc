#include "cli/stats_command.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "analysis/campaign_statistics.h"
#include "cli/json_interval.h"
#include "campaign/metrics.h"

namespace dasr {
namespace {

// The campaign a ledger holds and the statistics of its rows: what both forms print.
struct Stats {
  Campaign campaign;
  analysis::CampaignStatistics s;
};

Stats Compute(const std::string& dir, double confidence) {
  const Ledger ledger(dir);
  Campaign campaign = StoredCampaign(ledger);
  analysis::CampaignStatistics s = analysis::ComputeCampaignStatistics(campaign, ledger.Rows(), confidence);
  return {std::move(campaign), std::move(s)};
}

using Json = nlohmann::ordered_json;

Json ProportionJson(const analysis::Proportion& p) { return IntervalJson(p.estimate, p.lower, p.upper); }

Json QuantileJson(const analysis::QuantileInterval& q) { return IntervalJson(q.estimate, q.lower, q.upper); }

}  // namespace

std::string CampaignStatsJson(const std::string& dir, double confidence) {
  const auto [campaign, s] = Compute(dir, confidence);
  Json j;
  j["campaign"] = campaign.name;
  j["trials"] = campaign.trials;
  j["recorded"] = s.n;
  j["confidence"] = confidence;
  j["passed"] = s.passed;
  j["pass_rate"] = s.n == 0 ? Json(nullptr) : ProportionJson(s.pass);
  j["requirements"] = Json::array();
  for (const analysis::RequirementVerdict& v : s.requirements) {
    j["requirements"].push_back({{"requirement", v.text}, {"met", v.met}, {"n", v.n}, {"at_least", v.lower_bound},
                                 {"rate", ProportionJson(v.rate)},
                                 {"lowest_margin", v.lowest_margin},  // minus infinity: null
                                 {"lowest_margin_trial", v.lowest_margin_trial}});
  }
  j["failure_free_trials_for_99_percent"] = analysis::TrialsNeeded(0.99, confidence);
  j["metrics"] = Json::array();
  for (const analysis::MetricSummary& m : s.metrics) {
    const MetricDef* def = FindMetric(m.name);
    j["metrics"].push_back({{"name", m.name},
                            {"unit", def == nullptr ? "" : def->unit},
                            {"n", m.mean.n},
                            {"mean", {{"estimate", m.mean.mean}, {"sd", m.mean.sd}, {"lower", m.mean.lower}, {"upper", m.mean.upper}}},
                            {"median", QuantileJson(m.median)},
                            {"p95", QuantileJson(m.p95)}});
  }
  j["correlations"] = Json::array();
  j["failure_drivers"] = Json::array();
  for (const analysis::InputLink& l : s.links) {
    j["correlations"].push_back({{"rho", l.rho}, {"input", l.input}, {"target", l.target}});
    if (l.target == "failure") j["failure_drivers"].push_back({{"input", l.input}, {"rho", l.rho}});
  }
  return j.dump(2) + "\n";
}

std::string CampaignStatsText(const std::string& dir, double confidence) {
  const auto [campaign, s] = Compute(dir, confidence);
  std::string out = fmt::format("campaign {}: {} of {} trials recorded; confidence {:.0f}%\n", campaign.name, s.n,
                                campaign.trials, 100 * confidence);
  if (s.n == 0) return out;
  out += fmt::format("pass rate {}/{} = {:.4f}, Clopper-Pearson interval [{:.4f}, {:.4f}]\n", s.passed, s.n, s.pass.estimate,
                     s.pass.lower, s.pass.upper);
  out += "\nrequirements\n";
  for (const analysis::RequirementVerdict& v : s.requirements) {
    out += fmt::format("  {:<40} met {}/{}: in at least {:.2f}% of cases with {:.0f}% confidence (interval [{:.4f}, {:.4f}])\n",
                       v.text, v.met, v.n, 100 * v.lower_bound, 100 * confidence, v.rate.lower, v.rate.upper);
  }
  out += fmt::format("  (0 failures in N trials proves 'met in >= 99%' at {:.0f}% confidence once N >= {})\n", 100 * confidence,
                     analysis::TrialsNeeded(0.99, confidence));
  out += "lowest margins (decades against a threshold > 0, else the metric's unit; -inf: did not finish)\n";
  for (const analysis::RequirementVerdict& v : s.requirements) {
    out += fmt::format("  {:<40} {:.4g} (trial {})\n", v.text, v.lowest_margin, v.lowest_margin_trial);
  }

  out += fmt::format("\n{:<28} {:>12} {:>12} {:>27} {:>12} {:>27}\n", "metric", "mean", "sd", "mean interval", "median",
                     "95th percentile [bounds]");
  for (const analysis::MetricSummary& m : s.metrics) {
    out += fmt::format("{:<28} {:>12.5g} {:>12.5g}   [{:>11.5g}, {:>11.5g}] {:>12.5g} {:>11.5g} [{:.5g}, {:.5g}]\n", m.name,
                       m.mean.mean, m.mean.sd, m.mean.lower, m.mean.upper, m.median.estimate, m.p95.estimate, m.p95.lower,
                       m.p95.upper);
  }

  out += "\nstrongest rank correlations (Spearman) of dispersed inputs\n";
  for (std::size_t i = 0; i < s.links.size() && i < 10; ++i) {
    out += fmt::format("  {:+.3f}  {} ~ {}\n", s.links[i].rho, s.links[i].input, s.links[i].target);
  }
  std::string failure_drivers;
  for (const analysis::InputLink& l : s.links) {
    if (l.target == "failure") failure_drivers += fmt::format("{}{} ({:+.3f})", failure_drivers.empty() ? "" : ", ", l.input, l.rho);
  }
  out += "  with failure: " + (failure_drivers.empty() ? std::string("no failures or no variation") : failure_drivers) + "\n";
  return out;
}

}  // namespace dasr
