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
  /// Requirement::Margin of each of campaign.requirements, in order; -infinity for every one where the
  /// trial did not finish (numerical failure, timed out).
  std::vector<double> margins;
  std::vector<SeriesRow> series;  ///< when asked for
};

/// A trial: the one entry point every sampler calls (Monte Carlo, designs, rare-event and search
/// algorithms). A pure function of (campaign, u) to outcome and metrics, u in R^d a point of the
/// campaign's input space (d = campaign.inputs.dimension(), independent standard normals), run
/// with the campaign's wall-time budget. A failing trial is a result, never an exception; a u of
/// the wrong size or with a non-finite entry throws std::invalid_argument. Thread-safe. The
/// record's index is -1: the caller names it.
TrialRecord EvaluateTrial(const Campaign& campaign, const Eigen::VectorXd& u, bool record_series);

/// The margin of each of campaign.requirements for a trial with `outcome` and numeric metrics
/// `metrics` (NumericMetrics() order; unread where it did not finish): Requirement::Margin of its
/// metric, or for a requirement over time its robustness, robustness[k] (one entry per requirement,
/// read only for those over time); -infinity for every one where it did not finish (numerical
/// failure, timed out). What TrialRecord::margins holds, and what a ledger written before margins
/// were stored gets from its rows.
std::vector<double> Margins(const Campaign& campaign, TrialOutcome outcome, const std::vector<double>& metrics,
                            const std::vector<double>& robustness);

/// A trial's margins as a JSON array in requirement order, each the shortest text that reads back to
/// the same double; -infinity (did not finish, or the metric undefined) as null.
std::string MarginsJson(const std::vector<double>& margins);

/// Trial `index` of the campaign: its design's point u, then EvaluateTrial.
TrialRecord RunTrial(const Campaign& campaign, std::int64_t index, bool record_series);

}  // namespace dasr
