#include "campaign/metrics.h"

#include <limits>

namespace dasr {

const std::vector<MetricDef>& NumericMetrics() {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  static const std::vector<MetricDef> metrics = {
      {"max_position_error_m", [](const ScenarioMetrics& m) { return m.max_position_error_m; }},
      {"max_attitude_error_deg", [](const ScenarioMetrics& m) { return m.max_attitude_error_deg; }},
      {"final_position_error_m", [](const ScenarioMetrics& m) { return m.final_position_error_m; }},
      {"final_attitude_error_deg", [](const ScenarioMetrics& m) { return m.final_attitude_error_deg; }},
      {"singular_start_s", [](const ScenarioMetrics& m) { return m.singular_interval_s ? m.singular_interval_s->first : kNaN; }},
      {"singular_end_s", [](const ScenarioMetrics& m) { return m.singular_interval_s ? m.singular_interval_s->second : kNaN; }},
      {"singular_time_s", [](const ScenarioMetrics& m) { return m.singular_time_s; }},
      {"max_base_position_error_m", [](const ScenarioMetrics& m) { return m.max_base_position_error_m; }},
      {"max_base_attitude_error_deg", [](const ScenarioMetrics& m) { return m.max_base_attitude_error_deg; }},
      {"momentum_residual", [](const ScenarioMetrics& m) { return m.momentum_residual; }},
      {"max_body_momentum_Ns", [](const ScenarioMetrics& m) { return m.max_body_momentum; }},
      {"peak_joint_rate_rad_s", [](const ScenarioMetrics& m) { return m.peak_joint_rate_rad_s; }},
      {"peak_wheel_speed_rad_s", [](const ScenarioMetrics& m) { return m.peak_wheel_speed_rad_s; }},
      {"min_sigma_Jm", [](const ScenarioMetrics& m) { return m.min_sigma_Jm; }},
      {"min_sigma_JTwb", [](const ScenarioMetrics& m) { return m.min_sigma_JTwb; }},
      {"base_hold_s", [](const ScenarioMetrics& m) { return m.base_hold_s; }},
      {"steps", [](const ScenarioMetrics& m) { return static_cast<double>(m.steps); }},
      {"rate_ee_position_per_s", [](const ScenarioMetrics& m) { return m.rate_ee_position; }},
      {"rate_ee_attitude_per_s", [](const ScenarioMetrics& m) { return m.rate_ee_attitude; }},
      {"rate_base_position_per_s", [](const ScenarioMetrics& m) { return m.rate_base_position; }},
      {"rate_base_attitude_per_s", [](const ScenarioMetrics& m) { return m.rate_base_attitude; }},
  };
  return metrics;
}

const MetricDef* FindMetric(const std::string& name) {
  for (const MetricDef& m : NumericMetrics()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

int MetricIndex(const std::string& name) {
  const MetricDef* m = FindMetric(name);
  return m == nullptr ? -1 : static_cast<int>(m - NumericMetrics().data());
}

}  // namespace dasr
