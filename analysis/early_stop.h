#pragma once

#include <memory>

#include "campaign/stop_rule.h"

namespace dasr {
struct Campaign;
}

namespace dasr::analysis {

/// The stop rule of a campaign's `[early_stop]`, judged on the first n trials only, n = check_every,
/// 2 check_every, ... (complete prefixes, so the stopping point is the same for any thread count or
/// order), with anytime-valid evidence (sequential.h), so that looking every check_every trials
/// costs no confidence: stop when the pass rate's confidence sequence at `confidence` is narrower
/// than `pass_rate_interval_width`, or when the watched requirement is proved (the mixture evidence
/// for "met rate > at_least" reaches 1 / (1 - confidence)) or refuted (the same for "< at_least").
/// Fits CampaignRunOptions::stop_rule.
std::unique_ptr<StopRule> MakeEarlyStopRule(const Campaign& campaign);

}  // namespace dasr::analysis
