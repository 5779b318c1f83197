#pragma once

#include <vector>

#include "robot/robot.h"
#include "robot/state.h"

namespace dasr::testing {

/// The state reached from `state` after moving at the constant generalized velocity `velocity`
/// for `t` seconds: base translated by v0 t and turned by exp(w0 t) (w0 in N), joints by theta_dot t.
RobotState Advance(const RobotState& state, const RobotVelocity& velocity, double t);

/// Every body's velocity and the end-effector's, by central differences of forward kinematics
/// (positions and rotation matrices at t = +-h), with no use of any Jacobian. All in N.
struct DifferencedVelocities {
  std::vector<Eigen::Vector3d> v_NCm;  ///< per body centre of mass [m/s]
  std::vector<Eigen::Vector3d> w;      ///< per body [rad/s]
  Eigen::Vector3d v_NE;
  Eigen::Vector3d w_NE;
};
DifferencedVelocities DifferenceVelocities(const Robot& robot, const RobotState& state,
                                           const RobotVelocity& velocity, double h);

/// Momentum [P; L about N's origin] summed body by body from differenced velocities, plus the
/// wheels' spin R_NB I_c w_c (REFERENCE.md's definition of F).
Vector6d DifferencedMomentum(const Robot& robot, const RobotState& state, const RobotVelocity& velocity, double h);

}  // namespace dasr::testing
