#include "scenario/run_scenario.h"

#include <cmath>
#include <fmt/format.h>

#include "common/input_error.h"
#include "path/singular_crossing.h"
#include "scenario/scenario_run.h"

namespace dasr {
const char* ToString(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kCompleted: return "completed";
    case RunOutcome::kNumericalFailure: return "numerical_failure";
    case RunOutcome::kTimedOut: return "timed_out";
  }
  return "?";
}

std::string ScenarioResult::Brief() const {
  const ScenarioMetrics& m = metrics;
  std::string singular = "none";
  if (m.singular_interval_s) singular = fmt::format("[{:.3f}, {:.3f}] s", m.singular_interval_s->first, m.singular_interval_s->second);
  std::string hold;
  if (disturbances > 0) {
    hold = fmt::format("; base held {:.2f} s after the last disturbance (ended: {})", m.base_hold_s, m.base_hold_end);
  }
  return fmt::format(
      "{} {}: max/final end-effector error {:.4e} / {:.4e} m, {:.4f} / {:.4e} deg; singular {}; base max {:.3e} m, "
      "{:.4f} deg; momentum residual {:.2e}{}{}",
      planner, ToString(outcome), m.max_position_error_m, m.final_position_error_m, m.max_attitude_error_deg,
      m.final_attitude_error_deg, singular, m.max_base_position_error_m, m.max_base_attitude_error_deg,
      m.momentum_residual, hold, message.empty() ? "" : " (" + message + ")");
}

void ResolveGoal(const Scenario& scenario, Eigen::Vector3d* p_NE, Eigen::Quaterniond* q_NE) {
  const PathGoal& goal = scenario.goal;
  if (!goal.from_joints) {
    *p_NE = goal.p_NE;
    *q_NE = goal.q_NE.normalized();
    return;
  }
  RobotState at_goal = scenario.initial;
  const auto family = static_cast<SingularFamily>(std::lround(goal.crossing_family));
  at_goal.theta_a = CrossingGoalJoints(*scenario.robot, scenario.initial, goal.mission_arm_joints, family, goal.crossing_offset);
  Kinematics kin(*scenario.robot);
  ComputeKinematics(*scenario.robot, at_goal, &kin);
  *p_NE = kin.p_NE;
  // q_goal = q(theta_goal) (x) Rot(axis_E, angle): a turn about the end-effector's own axis.
  *q_NE = (Eigen::Quaterniond(kin.R_NE) * Eigen::Quaterniond(Eigen::AngleAxisd(goal.turn_angle, goal.turn_axis_E)))
              .normalized();
}

ScenarioResult RunScenario(const Scenario& scenario, const RunOptions& options) {
  std::string why;
  if (!scenario.IsValid(&why)) throw InputError(scenario.source + ": " + why);
  return ScenarioRun(scenario, options).Run();
}

}  // namespace dasr
