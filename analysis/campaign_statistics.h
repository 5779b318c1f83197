#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "analysis/statistics.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"

namespace dasr::analysis {

/// One requirement over the recorded trials: how often it held, with a Clopper-Pearson interval
/// and the one-sided lower bound ("met in at least lower_bound of cases with `confidence`").
struct RequirementVerdict {
  std::string text;
  std::int64_t met = 0, n = 0;
  Proportion rate;
  double lower_bound = 0.0;
  /// The lowest margin over the trials (Requirement::Margin; -infinity where a trial did not finish)
  /// and the first trial that has it.
  double lowest_margin = std::numeric_limits<double>::infinity();
  std::int64_t lowest_margin_trial = -1;
};

/// One metric's finite values and their summaries.
struct MetricSummary {
  std::string name;
  std::vector<double> values;  ///< the finite values, in trial order
  MeanInterval mean;
  QuantileInterval median, p95;
};

/// Spearman's rank correlation of one dispersed input with one metric or with failure.
struct InputLink {
  double rho = 0.0;
  std::string input;   ///< the dispersion's parameter; "(norm)" appended for vectors
  std::string target;  ///< a metric's name, or "failure"
};

/// What `dasr stats` and the report say about a campaign's rows.
struct CampaignStatistics {
  double confidence = 0.9;
  std::int64_t n = 0, passed = 0;
  Proportion pass;
  std::vector<RequirementVerdict> requirements;
  std::vector<MetricSummary> metrics;  ///< NumericMetrics() order, metrics without finite values left out
  /// Each dispersed input per trial (row order): a scalar as it is, a vector by its norm.
  std::map<std::string, std::vector<double>> inputs;
  std::vector<InputLink> links;  ///< every finite correlation, strongest |rho| first
};

/// Computes the statistics of `rows` (a ledger's rows of `campaign`) at `confidence`.
CampaignStatistics ComputeCampaignStatistics(const Campaign& campaign, const std::vector<Ledger::Row>& rows,
                                             double confidence);

}  // namespace dasr::analysis
