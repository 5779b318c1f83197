#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "analysis/linear_fit.h"
#include "analysis/statistics.h"
#include "campaign/campaign.h"
#include "campaign/ledger.h"

namespace dasr::analysis {

/// One trial's identified decay rate of one error channel.
struct TrialRate {
  std::int64_t trial = 0;
  double k_hat = 0.0;    ///< identified rate [1/s]
  double se = 0.0;       ///< its standard error [1/s] (NaN for a running estimate)
  double quality = 0.0;  ///< RMS residual of ln|e| (NaN for a running estimate)
  std::string source;    ///< "ceres" (fit of the retained series) or "running estimate"
};

/// The four error channels a campaign identifies rates of: end-effector and base, position and
/// attitude. One table for the rate fits and the report's figures.
struct ErrorChannel {
  const char* name;           ///< "end-effector position", ...
  const char* series_column;  ///< the error's norm in a retained series (scenario/series_csv.h)
  const char* axis_label;     ///< for a figure of that column
  const char* rate_metric;    ///< the running estimate recorded in every trial
  const char* window;         ///< its decay window: columns WINDOW_start_s, WINDOW_end_s and the text WINDOW
  const char* gain_key;       ///< the dispersed parameter that holds the chosen gain
  int gain_axis;              ///< which axis of that 6-vector
  bool end_effector;
};
const std::vector<ErrorChannel>& ErrorChannels();

/// One error channel over a campaign: every trial's rate, and the rates (as the gain a zero-order
/// hold needs for them) against the chosen gains, k_hat = alpha k + beta.
struct ChannelRates {
  std::string channel;  ///< ErrorChannel::name
  std::vector<TrialRate> trials;
  std::vector<double> k, k_hat;  ///< chosen gain and identified ZOH gain [1/s] of the trials in the fit
  int from_series = 0;           ///< how many rates came from Ceres fits of retained series
  int windows = 0;               ///< trials with a decay window
  std::map<std::string, int> no_window;  ///< trials without one, by the reason their rows give
  /// Spearman's rho of the identified rates with each dispersed input that should not set them (a
  /// disturbance's start or duration); |rho| > 0.8 means the window measures the input, not the decay.
  std::vector<std::pair<std::string, double>> unrelated;
  /// kLine: the gains vary and `fit` holds the line; kOneGain: one gain k = k[0] in at least 3
  /// trials, `ratio` holds alpha = mean k_hat / k with its interval; kNoWindows: fewer than 3 rates.
  enum class Kind { kNoWindows, kOneGain, kLine } kind = Kind::kNoWindows;
  LineFit fit;
  double ratio = 0, ratio_lower = 0, ratio_upper = 0;
};

/// Identifies each trial's rates over the decay window its row records (scenario/decay_window.h): a
/// Ceres fit of its retained time series where it has one, else the running estimate over the same
/// window, recorded during the trial; and fits them against the chosen gains per channel at
/// `confidence`. `rows` are the ledger's; reads its retained series, each once.
std::vector<ChannelRates> IdentifyCampaignRates(const Ledger& ledger, const std::vector<Ledger::Row>& rows,
                                                const Campaign& campaign, double confidence);

}  // namespace dasr::analysis
