#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/linear_fit.h"
#include "analysis/statistics.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"

namespace dasr {

/// One trial's identified decay rate of one error channel.
struct TrialRate {
  std::int64_t trial = 0;
  double k_hat = 0.0;    ///< identified rate [1/s]
  double se = 0.0;       ///< its standard error [1/s] (NaN for a running estimate)
  double quality = 0.0;  ///< RMS residual of ln|e| (NaN for a running estimate)
  std::string source;    ///< "ceres" (fit of the retained series) or "running estimate"
};

/// One error channel over a campaign: every trial's rate, and the rates (as the gain a zero-order
/// hold needs for them) against the chosen gains, k_hat = alpha k + beta.
struct ChannelRates {
  std::string channel;  ///< "end-effector position", ..., "base attitude"
  std::vector<TrialRate> trials;
  std::vector<double> k, k_hat;  ///< chosen gain and identified ZOH gain [1/s] of the trials in the fit
  std::vector<std::int64_t> k_trials;  ///< their trial indices
  int from_series = 0;                 ///< how many rates came from Ceres fits of retained series
  analysis::LineFit fit;               ///< valid when the gains vary
  analysis::MeanInterval k_hat_mean;   ///< with one gain (fit invalid, at least 3 trials): alpha = mean / k
};

/// Identifies each trial's rates (a Ceres fit of its retained time series where it has one, over
/// the same window as the running estimate recorded during the trial, else that estimate) and fits
/// them against the chosen gains per channel at `confidence`. Reads the ledger only.
std::vector<ChannelRates> IdentifyCampaignRates(const Ledger& ledger, const Campaign& campaign, double confidence);

}  // namespace dasr
