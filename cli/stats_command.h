#pragma once

#include <string>

namespace dasr {

/// `dasr stats DIR`: pass rate and requirement verdicts with Clopper-Pearson intervals, each
/// metric's mean (Student-t) and median / 95th percentile (order-statistic bounds), and the
/// dispersed inputs most rank-correlated with the metrics and with failure. Returns the text.
std::string CampaignStatsText(const std::string& dir, double confidence);

/// `dasr stats DIR --json`: the same as one JSON object (keys: README "dasr stats --json"), every
/// correlation rather than the ten strongest; numbers round-trip, a non-finite one is null.
std::string CampaignStatsJson(const std::string& dir, double confidence);

}  // namespace dasr
