#include "campaign/trial.h"

#include <limits>
#include <nlohmann/json.hpp>

#include "campaign/metrics.h"
#include "campaign/input_space.h"
#include "campaign/parameters.h"
#include "campaign/sampling_design.h"
#include "common/input_error.h"
#include "scenario/metrics.h"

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

TrialRecord EvaluateTrial(const Campaign& campaign, const Eigen::VectorXd& u, bool record_series) {
  TrialRecord record;
  record.index = -1;
  record.u = u;
  TrialEdit edit(campaign.base);
  record.inputs_json = InputsJson(campaign.inputs.Apply(u, &edit));
  std::string why;
  Scenario scenario;
  const bool built = edit.Build(&scenario, &why);
  auto unrun = [&campaign, &record](std::string detail) {  // a trial that cannot run is a numerical failure
    record.outcome = TrialOutcome::kNumericalFailure;
    record.detail = std::move(detail);
    record.metrics = UnrunMetrics();
    record.margins = Margins(campaign, record.outcome, {}, {});
    return record;
  };
  if (!built || !scenario.IsValid(&why)) {
    return unrun((built ? "sampled scenario is invalid: " : "sampled robot is not physical: ") + why);
  }
  RunOptions options;
  options.record_series = record_series;
  options.max_wall_time_s = campaign.max_trial_wall_time_s;
  for (const Requirement& r : campaign.requirements) {
    if (r.OverTime()) options.formulas.push_back(r.formula.get());
  }
  ScenarioResult result;
  try {
    result = RunScenario(scenario, options);
  } catch (const InputError& e) {  // valid by the checks above, refused by the plant: MuJoCo's compiler
    return unrun(std::string("sampled robot is not physical: ") + e.what());
  }
  record.metrics = result.metrics;
  record.series = std::move(result.series);
  if (result.outcome == RunOutcome::kNumericalFailure) {
    record.outcome = TrialOutcome::kNumericalFailure;
    record.detail = result.message;
  } else if (result.outcome == RunOutcome::kTimedOut) {
    record.outcome = TrialOutcome::kTimedOut;
    record.detail = result.message;
  }
  std::vector<double> values, robustness;
  for (const MetricDef& m : NumericMetrics()) values.push_back(m.get(record.metrics));
  auto next = result.robustness.begin();
  for (const Requirement& r : campaign.requirements) robustness.push_back(r.OverTime() ? *next++ : 0.0);
  const bool completed = result.outcome == RunOutcome::kCompleted;
  record.margins = Margins(campaign, completed ? TrialOutcome::kPass : record.outcome, values, robustness);
  if (completed) {
    for (std::size_t k = 0; k < campaign.requirements.size(); ++k) {
      const Requirement& r = campaign.requirements[k];
      if (!r.Met(values, record.margins[k])) record.detail += (record.detail.empty() ? "" : "; ") + r.text;
    }
    record.outcome = record.detail.empty() ? TrialOutcome::kPass : TrialOutcome::kRequirementViolated;
  }
  return record;
}

std::vector<double> Margins(const Campaign& campaign, TrialOutcome outcome, const std::vector<double>& metrics,
                            const std::vector<double>& robustness) {
  const bool finished = outcome == TrialOutcome::kPass || outcome == TrialOutcome::kRequirementViolated;
  std::vector<double> margins;
  for (std::size_t k = 0; k < campaign.requirements.size(); ++k) {
    const Requirement& r = campaign.requirements[k];
    if (!finished) {
      margins.push_back(-std::numeric_limits<double>::infinity());
    } else {
      margins.push_back(r.OverTime() ? robustness.at(k) : r.Margin(metrics[static_cast<std::size_t>(r.column)]));
    }
  }
  return margins;
}

std::string MarginsJson(const std::vector<double>& margins) {
  return nlohmann::json(margins).dump();  // nlohmann writes a non-finite number as null
}

TrialRecord RunTrial(const Campaign& campaign, std::int64_t index, bool record_series) {
  Eigen::VectorXd u;
  campaign.design->Point(index, &u);
  TrialRecord record = EvaluateTrial(campaign, u, record_series);
  record.index = index;
  return record;
}

}  // namespace dasr
