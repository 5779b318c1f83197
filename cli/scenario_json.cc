#include "cli/scenario_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace dasr {

std::string ScenarioResultJson(const std::string& scenario_name, const ScenarioResult& result) {
  const ScenarioMetrics& m = result.metrics;
  nlohmann::ordered_json j;
  j["scenario"] = scenario_name;
  j["planner"] = result.planner;
  j["outcome"] = ToString(result.outcome);
  if (!result.message.empty()) j["message"] = result.message;
  j["steps"] = m.steps;
  j["max_position_error_m"] = m.max_position_error_m;
  j["max_attitude_error_deg"] = m.max_attitude_error_deg;
  j["final_position_error_m"] = m.final_position_error_m;
  j["final_attitude_error_deg"] = m.final_attitude_error_deg;
  if (m.singular_interval_s) {
    j["singular_interval_s"] = {m.singular_interval_s->first, m.singular_interval_s->second};
  } else {
    j["singular_interval_s"] = nullptr;
  }
  j["singular_time_s"] = m.singular_time_s;
  j["max_base_position_error_m"] = m.max_base_position_error_m;
  j["max_base_attitude_error_deg"] = m.max_base_attitude_error_deg;
  j["momentum_residual"] = m.momentum_residual;
  j["max_body_momentum_Ns"] = m.max_body_momentum;
  j["peak_joint_rate_rad_s"] = m.peak_joint_rate_rad_s;
  j["peak_wheel_speed_rad_s"] = m.peak_wheel_speed_rad_s;
  j["min_sigma_Jm"] = m.min_sigma_Jm;
  j["min_sigma_JTwb"] = m.min_sigma_JTwb;
  j["base_hold_s"] = m.base_hold_s;
  j["base_hold_end"] = m.base_hold_end;
  auto number_or_null = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); };
  j["rate_ee_position_per_s"] = number_or_null(m.rate_ee_position);
  j["rate_ee_attitude_per_s"] = number_or_null(m.rate_ee_attitude);
  j["rate_base_position_per_s"] = number_or_null(m.rate_base_position);
  j["rate_base_attitude_per_s"] = number_or_null(m.rate_base_attitude);
  return j.dump(2);
}

}  // namespace dasr
