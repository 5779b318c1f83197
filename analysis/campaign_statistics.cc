#include "analysis/campaign_statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <nlohmann/json.hpp>

#include "campaign/metrics.h"

namespace dasr::analysis {

CampaignStatistics ComputeCampaignStatistics(const Campaign& campaign, const std::vector<Ledger::Row>& rows,
                                             double confidence) {
  CampaignStatistics s;
  s.confidence = confidence;
  s.n = static_cast<std::int64_t>(rows.size());
  if (s.n == 0) return s;
  s.passed = std::count_if(rows.begin(), rows.end(), [](const Ledger::Row& r) { return r.outcome == "pass"; });
  s.pass = ClopperPearson(s.passed, s.n, confidence);
  std::vector<std::vector<double>> margins;
  for (const Ledger::Row& r : rows) margins.push_back(Ledger::MarginsOf(campaign, r));
  for (std::size_t k = 0; k < campaign.requirements.size(); ++k) {
    const Requirement& req = campaign.requirements[k];
    RequirementVerdict v{req.text, 0, s.n, {}, 0.0};
    for (std::size_t i = 0; i < rows.size(); ++i) {
      v.met += req.Met(rows[i].metrics, margins[i][k]) ? 1 : 0;
      if (margins[i][k] < v.lowest_margin || v.lowest_margin_trial < 0) {
        v.lowest_margin = margins[i][k];
        v.lowest_margin_trial = rows[i].trial;
      }
    }
    v.rate = ClopperPearson(v.met, s.n, confidence);
    v.lower_bound = LowerBound(v.met, s.n, confidence);
    s.requirements.push_back(v);
  }

  const auto& metrics = NumericMetrics();
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    MetricSummary summary;
    summary.name = metrics[m].name;
    for (const Ledger::Row& r : rows) {
      if (std::isfinite(r.metrics[m])) summary.values.push_back(r.metrics[m]);
    }
    if (summary.values.empty()) continue;
    summary.mean = StudentT(summary.values, confidence);
    summary.median = OrderStatisticInterval(summary.values, 0.5, confidence);
    summary.p95 = OrderStatisticInterval(summary.values, 0.95, confidence);
    s.metrics.push_back(std::move(summary));
  }

  // A vector input whose entries are equal in every trial (one draw for all, as gains usually are)
  // is that value; any other vector is its norm.
  std::map<std::string, std::vector<std::vector<double>>> raw;
  for (const Ledger::Row& r : rows) {
    const nlohmann::json parsed = nlohmann::json::parse(r.inputs);  // outlives the loop over its items
    for (const auto& [name, value] : parsed.items()) {
      std::vector<double>& v = raw[name].emplace_back();
      auto number = [](const nlohmann::json& x) { return x.is_number() ? x.get<double>() : std::nan(""); };  // null: non-finite
      if (value.is_array()) {
        for (const auto& x : value) v.push_back(number(x));
      } else {
        v.push_back(number(value));
      }
    }
  }
  for (const auto& [name, values] : raw) {
    const bool uniform = std::all_of(values.begin(), values.end(), [](const std::vector<double>& v) {
      return !v.empty() && std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); });
    });
    std::vector<double>& column = s.inputs[uniform ? name : name + " (norm)"];
    for (const std::vector<double>& v : values) {
      column.push_back(uniform ? v.front() : std::sqrt(std::inner_product(v.begin(), v.end(), v.begin(), 0.0)));
    }
  }
  std::vector<double> failed;
  for (const Ledger::Row& r : rows) failed.push_back(r.outcome == "pass" ? 0.0 : 1.0);
  for (const auto& [name, x] : s.inputs) {
    if (x.size() != rows.size()) continue;
    s.links.push_back({Spearman(x, failed), name, "failure"});
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      std::vector<double> a, b;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        if (std::isfinite(rows[i].metrics[m])) a.push_back(x[i]), b.push_back(rows[i].metrics[m]);
      }
      if (a.size() >= 3) s.links.push_back({Spearman(a, b), name, metrics[m].name});
    }
  }
  s.links.erase(std::remove_if(s.links.begin(), s.links.end(), [](const InputLink& l) { return !std::isfinite(l.rho); }),
                s.links.end());
  std::stable_sort(s.links.begin(), s.links.end(),
                   [](const InputLink& a, const InputLink& b) { return std::abs(a.rho) > std::abs(b.rho); });
  return s;
}

}  // namespace dasr::analysis
