#include "analysis/verdict.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "analysis/sequential.h"
#include "analysis/statistics.h"
#include "campaign/trial.h"

namespace dasr::analysis {
namespace {

// A fraction as a percentage with two decimals, or as many more (up to eight) as it takes not to
// print a value beside `threshold` as if it were equal to it.
std::string Percent(double x, double threshold) {
  int digits = 2;
  while (digits < 8 && x != threshold &&
         fmt::format("{:.{}f}", 100 * x, digits) == fmt::format("{:.{}f}", 100 * threshold, digits)) {
    ++digits;
  }
  return fmt::format("{:.{}f}%", 100 * x, digits);
}

}  // namespace

const char* ToString(VerdictOutcome outcome) {
  switch (outcome) {
    case VerdictOutcome::kProved: return "PROVED";
    case VerdictOutcome::kNotProved: return "NOT PROVED";
    case VerdictOutcome::kRefuted: return "REFUTED";
  }
  return "?";
}

std::string CriterionVerdict::Brief() const {
  const std::string goal = fmt::format("{:g}%", 100 * at_least);
  const char* bound = anytime ? "anytime-valid lower bound" : "lower bound";
  std::string line = fmt::format("verdict: {}: {} — {}/{} {}, ", name, ToString(outcome), met, n, whole_trial ? "passed" : "met");
  switch (outcome) {
    case VerdictOutcome::kProved:
      return line + fmt::format("{} {} >= {}", bound, Percent(lower, at_least), goal);
    case VerdictOutcome::kRefuted:
      return line + fmt::format("{} {} < {}", anytime ? "anytime-valid upper bound" : "upper bound", Percent(upper, at_least), goal);
    case VerdictOutcome::kNotProved:
      break;
  }
  return line + fmt::format("{} {} < {} (upper bound {}): needs {} more {}", bound, Percent(lower, at_least), goal,
                            Percent(upper, at_least), more_needed, whole_trial ? "passing trials" : "trials that meet it");
}

bool Meets(const Campaign& campaign, const Criterion& criterion, const Ledger::Row& row) {
  if (!criterion.requirement) return row.outcome == ToString(TrialOutcome::kPass);
  const bool finished = row.outcome == ToString(TrialOutcome::kPass) || row.outcome == ToString(TrialOutcome::kRequirementViolated);
  if (!finished) return false;
  if (criterion.requirement->OverTime()) return Ledger::MarginsOf(campaign, row)[static_cast<std::size_t>(criterion.index)] > 0.0;
  return criterion.requirement->Holds(row.metrics[static_cast<std::size_t>(criterion.requirement->column)]);
}

std::vector<CriterionVerdict> JudgeVerdict(const Campaign& campaign, const std::vector<Ledger::Row>& rows) {
  std::vector<CriterionVerdict> verdicts;
  for (const Criterion& criterion : campaign.verdict) {
    CriterionVerdict v;
    v.whole_trial = !criterion.requirement;
    v.name = fmt::format("{} in >= {:g}% of trials at {:g}% confidence", v.whole_trial ? "all (the trial passes)" : criterion.text,
                         100 * criterion.at_least, 100 * criterion.confidence);
    v.at_least = criterion.at_least;
    v.confidence = criterion.confidence;
    v.n = static_cast<std::int64_t>(rows.size());
    v.met = std::count_if(rows.begin(), rows.end(), [&](const Ledger::Row& r) { return Meets(campaign, criterion, r); });
    // After an early stop, n itself was chosen by looking at the trials: only anytime-valid bounds
    // keep their confidence there.
    v.anytime = campaign.early_stop.enabled;
    v.lower = (v.anytime ? AnytimeLowerBound : LowerBound)(v.met, v.n, v.confidence);
    v.upper = (v.anytime ? AnytimeUpperBound : UpperBound)(v.met, v.n, v.confidence);
    if (v.lower >= v.at_least) {
      v.outcome = VerdictOutcome::kProved;
    } else if (v.upper < v.at_least) {
      v.outcome = VerdictOutcome::kRefuted;
    } else {
      v.more_needed = MoreSuccessesNeeded(v.met, v.n, v.at_least, v.confidence, v.anytime ? AnytimeLowerBound : LowerBound);
    }
    verdicts.push_back(std::move(v));
  }
  return verdicts;
}

int VerdictExitCode(const std::vector<CriterionVerdict>& verdicts) {
  const bool all_proved = std::all_of(verdicts.begin(), verdicts.end(),
                                      [](const CriterionVerdict& v) { return v.outcome == VerdictOutcome::kProved; });
  return all_proved ? 0 : 1;
}

}  // namespace dasr::analysis
