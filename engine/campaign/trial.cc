#include "campaign/trial.h"

#include <limits>

#include "campaign/metrics.h"
#include "campaign/input_space.h"
#include "campaign/parameters.h"
#include "campaign/sampling_design.h"

namespace dasr {

const char* ToString(TrialOutcome outcome) {
  switch (outcome) {
    case TrialOutcome::kPass: return "pass";
    case TrialOutcome::kRequirementViolated: return "requirement_violated";
    case TrialOutcome::kNumericalFailure: return "numerical_failure";
    case TrialOutcome::kTimedOut: return "timed_out";
  }
  return "?";
}

namespace {

// A trial that never ran has no metrics: NaN everywhere (NULL in the ledger), zero steps.
ScenarioMetrics UnrunMetrics() {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ScenarioMetrics m;
  for (double* x : {&m.max_position_error_m, &m.max_attitude_error_deg, &m.final_position_error_m,
                    &m.final_attitude_error_deg, &m.singular_time_s, &m.max_base_position_error_m,
                    &m.max_base_attitude_error_deg, &m.momentum_residual, &m.max_body_momentum, &m.peak_joint_rate_rad_s,
                    &m.peak_wheel_speed_rad_s, &m.min_sigma_Jm, &m.min_sigma_JTwb, &m.base_hold_s, &m.rate_ee_position,
                    &m.rate_ee_attitude, &m.rate_base_position, &m.rate_base_attitude}) {
    *x = kNaN;
  }
  m.base_hold_end = "not_run";
  return m;
}

}  // namespace

TrialRecord EvaluateTrial(const Campaign& campaign, const Eigen::VectorXd& u, bool record_series) {
  TrialRecord record;
  record.index = -1;
  record.u = u;
  TrialEdit edit(campaign.base);
  record.inputs_json = InputsJson(campaign.inputs.Apply(u, &edit));
  std::string why;
  Scenario scenario;
  const bool built = edit.Build(&scenario, &why);
  if (!built || !scenario.IsValid(&why)) {
    record.outcome = TrialOutcome::kNumericalFailure;
    record.detail = (built ? "sampled scenario is invalid: " : "sampled robot is not physical: ") + why;
    record.metrics = UnrunMetrics();
    return record;
  }
  RunOptions options;
  options.record_series = record_series;
  options.max_wall_time_s = campaign.max_trial_wall_time_s;
  ScenarioResult result = RunScenario(scenario, options);
  record.metrics = result.metrics;
  record.series = std::move(result.series);
  if (result.outcome == RunOutcome::kNumericalFailure) {
    record.outcome = TrialOutcome::kNumericalFailure;
    record.detail = result.message;
  } else if (result.outcome == RunOutcome::kTimedOut) {
    record.outcome = TrialOutcome::kTimedOut;
    record.detail = result.message;
  } else {
    for (const Requirement& r : campaign.requirements) {
      if (!r.HoldsFor(record.metrics)) record.detail += (record.detail.empty() ? "" : "; ") + r.text;
    }
    record.outcome = record.detail.empty() ? TrialOutcome::kPass : TrialOutcome::kRequirementViolated;
  }
  return record;
}

TrialRecord RunTrial(const Campaign& campaign, std::int64_t index, bool record_series) {
  Eigen::VectorXd u;
  campaign.design->Point(index, &u);
  TrialRecord record = EvaluateTrial(campaign, u, record_series);
  record.index = index;
  return record;
}

}  // namespace dasr
