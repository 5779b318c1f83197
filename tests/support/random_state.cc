#include "support/random_state.h"

#include <numbers>

namespace dasr::testing {

RobotState RandomState(const Robot& robot, Regime regime, std::mt19937_64& rng) {
  RobotState state;
  state.theta_a = Eigen::VectorXd::Zero(robot.num_joints(ArmId::kMission));
  state.theta_b = Eigen::VectorXd::Zero(robot.num_joints(ArmId::kBalance));
  if (regime == Regime::kZero) return state;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  state.p_NC0 = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  state.q_NB = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
  for (Eigen::VectorXd* theta : {&state.theta_a, &state.theta_b}) {
    for (Eigen::Index i = 0; i < theta->size(); ++i) (*theta)[i] = std::numbers::pi * unit(rng);
  }
  if (regime == Regime::kNearSingular && state.theta_a.size() >= 5) state.theta_a[4] = 1e-6 * unit(rng);
  return state;
}

RobotVelocity RandomVelocity(const Robot& robot, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd stacked(robot.num_velocities());
  for (Eigen::Index i = 0; i < stacked.size(); ++i) stacked[i] = unit(rng);
  return RobotVelocity::FromStacked(robot, stacked);
}

}  // namespace dasr::testing
