#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenario/scenario.h"

namespace dasr {

struct RunOptions {
  bool record_series = false;   ///< keep one SeriesRow per control period
  double max_wall_time_s = 0.0; ///< wall-time budget; 0: none
};

enum class RunOutcome { kCompleted, kNumericalFailure, kTimedOut };
const char* ToString(RunOutcome outcome);

/// One sample at the end of a control period, against the desired pose at that instant.
struct SeriesRow {
  double t = 0.0;                                      ///< [s]
  Eigen::Vector3d ee_position_error = Eigen::Vector3d::Zero();  ///< p - p_d [m], in N
  Eigen::Vector3d ee_rotation_error_deg = Eigen::Vector3d::Zero();  ///< rotation vector of q_d^-1 q [deg], in D
  Vector6d V0 = Vector6d::Zero();                      ///< base twist [m/s; rad/s], in N
  Eigen::Vector3d base_position_error = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d base_rotation_error_deg = Eigen::Vector3d::Zero();  ///< [deg]
  double sigma_min_Jm = 0.0;       ///< at the start of the period (a lower bound when far from singular)
  double momentum_residual = 0.0;  ///< [N s, N m s]
};

/// Everything `dasr scenario --json` prints, and the campaign metrics (issue 4).
struct ScenarioMetrics {
  double max_position_error_m = 0.0;
  double max_attitude_error_deg = 0.0;
  double final_position_error_m = 0.0;
  double final_attitude_error_deg = 0.0;
  std::optional<std::pair<double, double>> singular_interval_s;  ///< [first, last] period start with sigma_min(J_m) < xi
  double singular_time_s = 0.0;
  double max_base_position_error_m = 0.0;
  double max_base_attitude_error_deg = 0.0;
  double momentum_residual = 0.0;       ///< largest |F body by body - (F0 + impulses)| [N s]
  double max_body_momentum = 0.0;       ///< largest |m_i v_i| of any body [N s]: the residual's scale
  double peak_joint_rate_rad_s = 0.0;   ///< over both arms, as applied
  double peak_wheel_speed_rad_s = 0.0;
  double min_sigma_Jm = 0.0;            ///< smallest met (exact whenever it is below xi)
  double min_sigma_JTwb = 0.0;          ///< of the balance arm's J_Tw^b
  double base_hold_s = 0.0;             ///< after the last disturbance (or t = 0): how long within tolerance
  std::string base_hold_end;            ///< horizon, never_held, balance_arm_singular, joint_rate_limit, wheel_speed_limit, drift
  /// Running estimates of the observed decay rates [1/s]: minus the least-squares slope of ln|e|
  /// over the 0.5 s that start 0.1 s after the arm last left the singular region (end effector) or
  /// after the last disturbance ended (base); NaN where there is no such window.
  double rate_ee_position = 0.0, rate_ee_attitude = 0.0, rate_base_position = 0.0, rate_base_attitude = 0.0;
  long long steps = 0;
};

struct ScenarioResult {
  RunOutcome outcome = RunOutcome::kCompleted;
  std::string message;                  ///< the reason, when not completed
  std::string planner;
  ScenarioMetrics metrics;
  std::vector<SeriesRow> series;
  std::string Brief() const;
};

/// Runs `scenario` from t = 0 to its horizon: at the start of each period the plant is measured and
/// the planner plans; the plant holds the rates over the period; errors are sampled at its end.
/// A numerical failure or an exhausted budget ends the run early and is reported, not thrown.
/// Throws InputError only for an invalid scenario. Thread-safe (no shared mutable state).
ScenarioResult RunScenario(const Scenario& scenario, const RunOptions& options = {});

/// The end-effector goal pose of the scenario's path, resolved with the planner's robot.
void ResolveGoal(const Scenario& scenario, Eigen::Vector3d* p_NE, Eigen::Quaterniond* q_NE);

}  // namespace dasr
