#include "cli/stats_command.h"

#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <nlohmann/json.hpp>

#include "analysis/campaign_statistics.h"
#include "analysis/sobol_indices.h"
#include "cli/json_interval.h"
#include "campaign/metrics.h"
#include "campaign/run_subset.h"

namespace dasr {
namespace {

// The campaign a ledger holds and the statistics of its rows: what both forms print.
// For a subset campaign, its estimate too.
struct Stats {
  Campaign campaign;
  analysis::CampaignStatistics s;
  std::optional<SubsetSummary> subset;
  std::optional<ImportanceSummary> importance;  ///< method = "importance": the estimate after the subset simulation
  std::vector<analysis::SobolIndices> sobol;  ///< a design = "saltelli" campaign's, once every row is in
};

Stats Compute(const std::string& dir, double confidence) {
  const Ledger ledger(dir);
  Campaign campaign = StoredCampaign(ledger);
  const std::vector<Ledger::Row> rows = ledger.Rows();
  analysis::CampaignStatistics s = analysis::ComputeCampaignStatistics(campaign, rows, confidence);
  std::optional<SubsetSummary> subset;
  std::optional<ImportanceSummary> importance;
  if (campaign.estimator.Rare()) {
    subset = StoredSubsetEstimate(campaign, ledger);
    importance = StoredImportanceEstimate(campaign, ledger, *subset);
  }
  std::vector<analysis::SobolIndices> sobol = analysis::CampaignSobolIndices(campaign, rows, confidence);
  return {std::move(campaign), std::move(s), std::move(subset), std::move(importance), std::move(sobol)};
}

constexpr const char* kNotASample =
    "(a subset campaign's rows are points chosen level by level, not a random sample: their pass rates say nothing of the campaign's)\n";

using Json = nlohmann::ordered_json;

Json ProportionJson(const analysis::Proportion& p) { return IntervalJson(p.estimate, p.lower, p.upper); }

Json QuantileJson(const analysis::QuantileInterval& q) { return IntervalJson(q.estimate, q.lower, q.upper); }

// In these objects, as in IntervalJson, nlohmann writes a non-finite number as null.
Json SubsetJson(const Campaign& campaign, const SubsetSummary& e) {
  Json j{{"method", "subset"},
         {"requirement", campaign.requirements[static_cast<std::size_t>(campaign.estimator.requirement)].text},
         {"status", e.status},
         {"probability", e.probability},
         {"cov", e.cov},
         {"confidence", campaign.estimator.subset.confidence},
         {"lower", e.lower},
         {"upper", e.upper},
         {"trials", e.evaluations},
         {"monte_carlo_equivalent_trials", e.monte_carlo_equivalent},
         {"levels", Json::array()},
         {"failures", e.failures},
         {"most_probable_failure_trial", e.most_probable_failure >= 0 ? Json(e.most_probable_failure) : Json(nullptr)},
         {"most_probable_failure_norm_u", e.most_probable_failure >= 0 ? Json(e.most_probable_failure_norm) : Json(nullptr)}};
  for (const SubsetLevel& L : e.levels) {
    j["levels"].push_back({{"threshold", L.threshold}, {"probability", L.probability}, {"gamma", L.gamma}, {"cov", L.cov},
                           {"acceptance", L.acceptance}, {"trials_so_far", L.evaluations}});
  }
  return j;
}

std::string LowestMargins(const analysis::CampaignStatistics& s) {
  std::string out = "lowest margins (decades against a threshold > 0, else the metric's unit; over time, the robustness in the "
                    "signal's unit; -inf: did not finish)\n";
  for (const analysis::RequirementVerdict& v : s.requirements) {
    out += fmt::format("  {:<40} {:.4g} (trial {})\n", v.text, v.lowest_margin, v.lowest_margin_trial);
  }
  return out;
}

Json ImportanceJson(const ImportanceSummary& i) {
  Json centres = Json::array();
  for (std::size_t c = 0; c < i.density.centres.size(); ++c) {
    centres.push_back({{"weight", i.density.weights[c]}, {"u", std::vector<double>(i.density.centres[c].data(), i.density.centres[c].data() + i.density.centres[c].size())}});
  }
  return {{"status", i.status}, {"probability", i.probability}, {"cov", i.cov}, {"lower", i.lower},
          {"upper", i.upper}, {"trials", i.evaluations}, {"failures", i.failures},
          {"effective_sample_size", i.effective_sample_size}, {"monte_carlo_equivalent_trials", i.monte_carlo_equivalent},
          {"components", centres}};
}

Json SobolJson(const std::vector<analysis::SobolIndices>& all) {
  Json j = Json::array();
  for (const analysis::SobolIndices& s : all) {
    Json inputs = Json::array();
    for (const analysis::SobolIndex& x : s.inputs) {
      inputs.push_back({{"input", x.input},
                        {"first", x.first}, {"first_lower", x.first_lower}, {"first_upper", x.first_upper},
                        {"total", x.total}, {"total_lower", x.total_lower}, {"total_upper", x.total_upper}});
    }
    j.push_back({{"margin_of", s.output}, {"rows_per_matrix", s.rows}, {"variance", s.variance},
                 {"undefined", s.undefined.empty() ? Json(nullptr) : Json(s.undefined)}, {"inputs", inputs}});
  }
  return j;
}

std::string SobolText(const std::vector<analysis::SobolIndices>& all, double confidence) {
  std::string out = fmt::format("\nSobol' indices of each input on each requirement's margin (first order: Saltelli 2010; total: Jansen; "
                                "{:.0f}% bootstrap intervals)\n", 100 * confidence);
  for (const analysis::SobolIndices& s : all) {
    out += fmt::format("  {} (N = {} rows per matrix)\n", s.output, s.rows);
    if (!s.undefined.empty()) {
      out += "    undefined: " + s.undefined + "\n";
      continue;
    }
    for (const analysis::SobolIndex& x : s.inputs) {
      out += fmt::format("    {:<40} first {:6.3f} [{:6.3f}, {:6.3f}]  total {:6.3f} [{:6.3f}, {:6.3f}]\n", x.input, x.first, x.first_lower,
                         x.first_upper, x.total, x.total_lower, x.total_upper);
    }
  }
  return out;
}

}  // namespace

std::string CampaignStatsJson(const std::string& dir, double confidence) {
  const auto [campaign, s, subset, importance, sobol] = Compute(dir, confidence);
  Json j;
  j["campaign"] = campaign.name;
  j["trials"] = campaign.trials;
  j["recorded"] = s.n;
  j["confidence"] = confidence;
  j["passed"] = s.passed;
  j["pass_rate"] = s.n == 0 || subset ? Json(nullptr) : ProportionJson(s.pass);
  if (subset) j["estimate"] = SubsetJson(campaign, *subset);
  if (importance) j["importance"] = ImportanceJson(*importance);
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
  if (!sobol.empty()) j["sobol_indices"] = SobolJson(sobol);
  j["correlations"] = Json::array();
  j["failure_drivers"] = Json::array();
  for (const analysis::InputLink& l : s.links) {
    j["correlations"].push_back({{"rho", l.rho}, {"input", l.input}, {"target", l.target}});
    if (l.target == "failure") j["failure_drivers"].push_back({{"input", l.input}, {"rho", l.rho}});
  }
  return j.dump(2) + "\n";
}

std::string CampaignStatsText(const std::string& dir, double confidence) {
  const auto [campaign, s, subset, importance, sobol] = Compute(dir, confidence);
  std::string out = fmt::format("campaign {}: {} of {} trials recorded; confidence {:.0f}%\n", campaign.name, s.n,
                                campaign.trials, 100 * confidence);
  if (s.n == 0) return out;
  if (subset) {
    return out + SubsetReport(campaign, *subset, dir, importance) + kNotASample + LowestMargins(s);
  }
  out += fmt::format("pass rate {}/{} = {:.4f}, Clopper-Pearson interval [{:.4f}, {:.4f}]\n", s.passed, s.n, s.pass.estimate,
                     s.pass.lower, s.pass.upper);
  out += "\nrequirements\n";
  for (const analysis::RequirementVerdict& v : s.requirements) {
    out += fmt::format("  {:<40} met {}/{}: in at least {:.2f}% of cases with {:.0f}% confidence (interval [{:.4f}, {:.4f}])\n",
                       v.text, v.met, v.n, 100 * v.lower_bound, 100 * confidence, v.rate.lower, v.rate.upper);
  }
  out += fmt::format("  (0 failures in N trials proves 'met in >= 99%' at {:.0f}% confidence once N >= {})\n", 100 * confidence,
                     analysis::TrialsNeeded(0.99, confidence));
  out += LowestMargins(s);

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
  if (!sobol.empty()) out += SobolText(sobol, confidence);
  return out;
}

}  // namespace dasr
