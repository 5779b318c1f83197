#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "scenario/run_scenario.h"

namespace dasr {

enum class TrialOutcome { kPass, kRequirementViolated, kNumericalFailure, kTimedOut };
const char* ToString(TrialOutcome outcome);

struct TrialRecord {
  std::int64_t index = 0;
  TrialOutcome outcome = TrialOutcome::kPass;
  std::string detail;       ///< the violated requirements, or the failure's reason
  std::string inputs_json;  ///< the as-applied values, {"parameter": value or [values]}
  Eigen::VectorXd u;        ///< the point of the input space it ran (campaign.inputs), standard normal
  ScenarioMetrics metrics;
  std::vector<SeriesRow> series;  ///< when asked for
};

/// A trial: the one entry point every sampler calls (Monte Carlo, designs, rare-event and search
/// algorithms). A pure function of (campaign, u) to outcome and metrics, u in R^d a point of the
/// campaign's input space (d = campaign.inputs.dimension(), independent standard normals), run
/// with the campaign's wall-time budget. A failing trial is a result, never an exception; a u of
/// the wrong size or with a non-finite entry throws std::invalid_argument. Thread-safe. The
/// record's index is -1: the caller names it.
TrialRecord EvaluateTrial(const Campaign& campaign, const Eigen::VectorXd& u, bool record_series);

/// Trial `index` of the campaign: its design's point u, then EvaluateTrial.
TrialRecord RunTrial(const Campaign& campaign, std::int64_t index, bool record_series);

}  // namespace dasr
