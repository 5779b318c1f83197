#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot/robot.h"

namespace dasr {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Configuration of the free-floating robot: base pose in N and joint angles [rad].
struct RobotState {
  Eigen::Vector3d p_NC0 = Eigen::Vector3d::Zero();  ///< base centre of mass [m], in N
  Eigen::Quaterniond q_NB = Eigen::Quaterniond::Identity();
  Eigen::VectorXd theta_a;  ///< mission arm joints, size n_a
  Eigen::VectorXd theta_b;  ///< balance arm joints, size n_b

  /// The robot file's initial state (paper eqs. 30-31).
  static RobotState Initial(const Robot& robot);
};

/// A generalized velocity split in the order of REFERENCE.md:
/// [v0 (N) [m/s], w0 (N) [rad/s], theta_dot_a, theta_dot_b [rad/s], w_c (wheel speeds) [rad/s]].
struct RobotVelocity {
  Vector6d V0 = Vector6d::Zero();
  Eigen::VectorXd theta_dot_a;
  Eigen::VectorXd theta_dot_b;
  Eigen::VectorXd wheel_speeds;

  /// All zero, sized for `robot`.
  static RobotVelocity Zero(const Robot& robot);
  /// From the stacked vector of size robot.num_velocities().
  static RobotVelocity FromStacked(const Robot& robot, const Eigen::VectorXd& stacked);
  Eigen::VectorXd Stacked() const;
};

}  // namespace dasr
