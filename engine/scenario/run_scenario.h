#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenario/metrics.h"
#include "scenario/scenario.h"

namespace dasr {

namespace stl {
class Formula;
}

struct RunOptions {
  bool record_series = false;   ///< keep one SeriesRow per control period
  double max_wall_time_s = 0.0; ///< wall-time budget; 0: none
  /// Requirements over time whose robustness the run computes online (stl/monitor.h); they must
  /// outlive the run.
  std::vector<const stl::Formula*> formulas;
};

enum class RunOutcome { kCompleted, kNumericalFailure, kTimedOut };
const char* ToString(RunOutcome outcome);

/// One sample at the end of a control period, against the desired pose at that instant. Vector
/// sizes follow the robot: n_a, n_b joints, n_w wheels.
struct SeriesRow {
  double t = 0.0;                                      ///< [s]
  Eigen::Vector3d ee_position_error = Eigen::Vector3d::Zero();  ///< p - p_d [m], in N
  Eigen::Vector3d ee_rotation_error_deg = Eigen::Vector3d::Zero();  ///< rotation vector of q_d^-1 q [deg], in D
  Vector6d V0 = Vector6d::Zero();                      ///< base twist [m/s; rad/s], in N
  Eigen::Vector3d base_position_error = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d base_rotation_error_deg = Eigen::Vector3d::Zero();  ///< [deg]
  /// sigma_min(J_m) at the start of the period, as the planner's damped inverse found it: exact below
  /// xi (the SVD ran), the lower bound 1/|J_m^-1|_F above (an LU solve, no SVD).
  double sigma_min_Jm_lower_bound = 0.0;
  double momentum_residual = 0.0;  ///< [N s, N m s]
  double sigma_min_JTwb = 0.0;     ///< exact smallest singular value of J_Tw^b at the start of the period [kg m]
  double joint_rate_error = 0.0;   ///< largest |joint rate - planner's command| at the end of the period, both arms [rad/s]
  Eigen::VectorXd theta_b;         ///< balance-arm joint angles at the end of the period [rad], n_b
  Eigen::VectorXd theta_dot_a, theta_dot_b;  ///< joint rates applied over the period [rad/s], n_a and n_b
  Eigen::VectorXd wheel_speeds;    ///< wheel speeds applied over the period [rad/s], n_w
  /// The momentum the planner used over the period, [P [N s]; L about N's origin [N m s]] in N: its
  /// filtered estimate F_hat, or the plant's exact momentum when the scenario's momentum is exact.
  Vector6d F_hat = Vector6d::Zero();
};

struct ScenarioResult {
  RunOutcome outcome = RunOutcome::kCompleted;
  std::string message;                  ///< the reason, when not completed
  std::string planner;
  int disturbances = 0;                 ///< how many pulses the scenario applies (Brief() then reports the base hold)
  ScenarioMetrics metrics;
  /// The robustness of each of RunOptions::formulas at time 0, in order; -infinity where the run did
  /// not complete.
  std::vector<double> robustness;
  std::vector<SeriesRow> series;
  /// One line: the planner, outcome, end-effector errors, singular interval, base errors, momentum
  /// residual and, with disturbances, the base hold time and what ended it.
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
