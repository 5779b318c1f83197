#include "robot/state.h"

namespace dasr {

RobotState RobotState::Initial(const Robot& robot) {
  const InitialStateParams& init = robot.params().initial_state;
  return RobotState{init.p_NC0, init.q_NB, init.theta_a, init.theta_b};
}

RobotVelocity RobotVelocity::Zero(const Robot& robot) {
  return RobotVelocity{Vector6d::Zero(), Eigen::VectorXd::Zero(robot.num_joints(ArmId::kMission)),
                       Eigen::VectorXd::Zero(robot.num_joints(ArmId::kBalance)),
                       Eigen::VectorXd::Zero(robot.num_wheels())};
}

RobotVelocity RobotVelocity::FromStacked(const Robot& robot, const Eigen::VectorXd& stacked) {
  const int na = robot.num_joints(ArmId::kMission);
  const int nb = robot.num_joints(ArmId::kBalance);
  return RobotVelocity{stacked.head<6>(), stacked.segment(6, na), stacked.segment(6 + na, nb),
                       stacked.tail(robot.num_wheels())};
}

Eigen::VectorXd RobotVelocity::Stacked() const {
  Eigen::VectorXd out(6 + theta_dot_a.size() + theta_dot_b.size() + wheel_speeds.size());
  out << V0, theta_dot_a, theta_dot_b, wheel_speeds;
  return out;
}

}  // namespace dasr
