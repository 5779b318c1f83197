#pragma once

#include <string>

namespace dasr {

/// `dasr fit DIR`: each trial's identified decay rates (a Ceres fit of its retained time series
/// where it has one, else the running estimate recorded during the trial), converted to the gain a
/// zero-order hold needs for that rate, fitted against the chosen gains per error channel:
/// k_hat = alpha k + beta with intervals. Stores the fits in the database; returns the table.
std::string FitCampaignText(const std::string& dir, double confidence);

/// `dasr fit DIR --json`: the same fits, stored the same way, as one JSON object (keys: README
/// "dasr fit --json"); numbers round-trip, a non-finite one is null.
std::string FitCampaignJson(const std::string& dir, double confidence);

}  // namespace dasr
