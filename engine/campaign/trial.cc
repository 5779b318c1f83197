#include "campaign/trial.h"

#include <nlohmann/json.hpp>

#include "campaign/metrics.h"
#include "campaign/parameters.h"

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

std::vector<AppliedValue> SampleTrial(const Campaign& campaign, std::int64_t index) {
  TrialEdit edit(campaign.base);
  std::vector<AppliedValue> values;
  for (const Dispersion& d : campaign.dispersions) {
    ParameterTarget target;
    std::string why;
    LocateParameter(&edit, d.parameter, &target, &why);  // bound at load time
    const Eigen::VectorXd value = d.Sample(campaign.seed, static_cast<std::uint64_t>(index), ReadTarget(target));
    WriteTarget(target, value);  // a later dispersion of the same parameter composes on this one
    auto same = std::find_if(values.begin(), values.end(), [&d](const AppliedValue& v) { return v.parameter == d.parameter; });
    if (same != values.end()) same->value = value;
    else values.push_back({d.parameter, value});
  }
  return values;
}

namespace {

std::string InputsJson(const std::vector<AppliedValue>& values) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const AppliedValue& v : values) {
    if (v.value.size() == 1) j[v.parameter] = v.value[0];
    else j[v.parameter] = std::vector<double>(v.value.data(), v.value.data() + v.value.size());
  }
  return j.dump();
}

}  // namespace

TrialRecord EvaluateTrial(const Scenario& base, const std::vector<AppliedValue>& values,
                          const std::vector<Requirement>& requirements, const RunOptions& options) {
  TrialRecord record;
  record.inputs_json = InputsJson(values);
  TrialEdit edit(base);
  for (const AppliedValue& v : values) edit.Apply(v.parameter, v.value);
  std::string why;
  Scenario scenario;
  const bool built = edit.Build(&scenario, &why);
  if (!built || !scenario.IsValid(&why)) {
    record.outcome = TrialOutcome::kNumericalFailure;
    record.detail = (built ? "sampled scenario is invalid: " : "sampled robot is not physical: ") + why;
    record.metrics = UnrunMetrics();
    return record;
  }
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
    for (const Requirement& r : requirements) {
      if (!r.HoldsFor(record.metrics)) record.detail += (record.detail.empty() ? "" : "; ") + r.text;
    }
    record.outcome = record.detail.empty() ? TrialOutcome::kPass : TrialOutcome::kRequirementViolated;
  }
  return record;
}

TrialRecord RunTrial(const Campaign& campaign, std::int64_t index, bool record_series) {
  RunOptions options;
  options.record_series = record_series;
  options.max_wall_time_s = campaign.max_trial_wall_time_s;
  TrialRecord record = EvaluateTrial(campaign.base, SampleTrial(campaign, index), campaign.requirements, options);
  record.index = index;
  return record;
}

}  // namespace dasr
