#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/ledger.h"

namespace dasr::analysis {

/// What the trials say of one acceptance criterion.
enum class VerdictOutcome { kProved, kNotProved, kRefuted };
/// "PROVED", "NOT PROVED", "REFUTED".
const char* ToString(VerdictOutcome outcome);

/// One criterion of a campaign's `[verdict]` judged over its recorded trials.
struct CriterionVerdict {
  std::string name;  ///< "final_position_error_m < 1e-6 in >= 99% of trials at 90% confidence"
  VerdictOutcome outcome = VerdictOutcome::kNotProved;
  std::int64_t met = 0, n = 0;
  double at_least = 0.0, confidence = 0.0;
  double lower = 0.0, upper = 1.0;  ///< one-sided Clopper-Pearson bounds at `confidence` (fractions)
  bool anytime = false;             ///< the bounds are anytime-valid (sequential.h): the campaign has an [early_stop]
  std::int64_t more_needed = 0;     ///< not proved: further trials, every one meeting it, that would prove it
  bool whole_trial = false;         ///< the criterion is "all": the trial passes
  /// The line `dasr run` prints: "verdict: NAME: OUTCOME — met/n met, the bound against at_least, ...".
  std::string Brief() const;
};

/// Whether trial `row` of `campaign` meets `criterion`: finished (pass or requirement_violated) and its
/// requirement held (over time: its stored margin > 0), or, for "all", passed.
bool Meets(const Campaign& campaign, const Criterion& criterion, const Ledger::Row& row);

/// Judges every criterion of `campaign.verdict` over `rows` (its ledger's rows: the campaign's
/// trials, up to an early stop): proved when the lower bound >= at_least, refuted when the upper
/// bound < at_least, else not proved.
std::vector<CriterionVerdict> JudgeVerdict(const Campaign& campaign, const std::vector<Ledger::Row>& rows);

/// 0 if every verdict is proved (or there are none), else 1: what `dasr run` exits with.
int VerdictExitCode(const std::vector<CriterionVerdict>& verdicts);

}  // namespace dasr::analysis
