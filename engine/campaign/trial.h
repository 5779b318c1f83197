#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "scenario/run_scenario.h"

namespace dasr {

/// A parameter's value as a trial applies it (flat, as parameters.h reads it).
struct AppliedValue {
  std::string parameter;
  Eigen::VectorXd value;
};

/// Sampling, the step before a trial: the values of every dispersion for trial `index`, a pure
/// function of (campaign seed, index, dispersion name). Dispersions of one parameter compose in
/// file order.
std::vector<AppliedValue> SampleTrial(const Campaign& campaign, std::int64_t index);

enum class TrialOutcome { kPass, kRequirementViolated, kNumericalFailure, kTimedOut };
const char* ToString(TrialOutcome outcome);

struct TrialRecord {
  std::int64_t index = 0;
  TrialOutcome outcome = TrialOutcome::kPass;
  std::string detail;       ///< the violated requirements, or the failure's reason
  std::string inputs_json;  ///< the as-applied values, {"parameter": value or [values]}
  ScenarioMetrics metrics;
  std::vector<SeriesRow> series;  ///< when asked for
};

/// A trial: a pure function of (base scenario, parameter values, requirements) to outcome and
/// metrics, callable on its own (worst-case search, rare-event sampling). A failing trial is a
/// result, never an exception. Thread-safe.
TrialRecord EvaluateTrial(const Scenario& base, const std::vector<AppliedValue>& values,
                          const std::vector<Requirement>& requirements, const RunOptions& options);

/// SampleTrial then EvaluateTrial with the campaign's budget.
TrialRecord RunTrial(const Campaign& campaign, std::int64_t index, bool record_series);

}  // namespace dasr
