#pragma once

#include <memory>

#include "campaign/stop_rule.h"

namespace dasr {
struct Campaign;
}

namespace dasr::analysis {

/// The stop rule of a campaign's `[early_stop]`, judged on the first n trials only, n = check_every,
/// 2 check_every, ... (complete prefixes, so the stopping point is the same for any thread count or
/// order): stop when the pass rate's two-sided Clopper-Pearson interval at `confidence` is narrower
/// than `pass_rate_interval_width`, or when the watched requirement is proved (one-sided lower bound
/// >= at_least) or refuted (one-sided upper bound < at_least). Fits CampaignRunOptions::stop_rule.
std::unique_ptr<StopRule> MakeEarlyStopRule(const Campaign& campaign);

}  // namespace dasr::analysis
