#pragma once

#include <Eigen/Core>
#include <string>

#include "robot/robot.h"
#include "robot/state.h"

namespace dasr {

/// The mission arm's singular sets that campaign paths are generated through (issue 4):
/// the wrist (joint axes 4-6 coplanar, theta5 = 0 for the Z-Y-Z wrist), the elbow (the wrist centre
/// in line with joints 2 and 3) and the shoulder (the wrist centre over joint 1's axis).
enum class SingularFamily { kNone = 0, kWrist = 1, kElbow = 2, kShoulder = 3 };

/// "wrist", "elbow", "shoulder" (or "none"); throws std::invalid_argument for another name.
SingularFamily SingularFamilyFromName(const std::string& name);

/// How near `state` is to the family's singular set: the smallest singular value of the family's
/// sub-Jacobian (wrist: the angular columns of joints 4-6; elbow: the wrist centre's linear columns
/// of joints 2-3; shoulder: those of joints 1-3), in rad/rad or m/rad.
double SingularMeasure(const Robot& robot, const RobotState& state, SingularFamily family);

/// The joint that moves the arm across the family's set: wrist joint 5, elbow joint 3, shoulder
/// joint 2 (0-based indices 4, 2, 1).
int SingularKeyJoint(SingularFamily family);

/// The value of the key joint, nearest its value in `state`, at which SingularMeasure has its
/// closest approach to the set (a local minimum; zero where the set is reached exactly), found by
/// a scan over +-pi refined by golden-section search. Returns NaN if the family needs more joints
/// than the arm has.
double SingularKeyJointValue(const Robot& robot, const RobotState& state, SingularFamily family);

/// The path generator: the goal joints `goal` with the family's key joint set to its singular value
/// plus `offset` [rad]. A path from `initial` to it crosses the set (and goes |offset| beyond) when
/// `offset` has the sign of the way from the initial value to the set, or stops |offset| short of it.
Eigen::VectorXd CrossingGoalJoints(const Robot& robot, const RobotState& initial, const Eigen::VectorXd& goal,
                                   SingularFamily family, double offset);

}  // namespace dasr
