#pragma once

#include <string>

#include "robot/robot.h"

namespace dasr::testing {

/// The robot as a MuJoCo 2.2.2 MJCF model, generated from its parameters with no use of dasr's
/// kinematics: a free base body (its frame B, origin at C0), one nested body per link with a hinge
/// about the link's axis at the joint, zero gravity. Each wheel is a child body of the base with a
/// hinge about its axis and a rotor inertia that is subtracted from the base's, so that the locked
/// system has exactly the robot's mass properties. Body names: "base", "a1".."a<n_a>",
/// "b1".."b<n_b>", "w1"..; the site "ee" is the end-effector. Degrees of freedom come in dasr's order,
/// with the free joint's angular velocity in B (MuJoCo's layout).
std::string MujocoModelXml(const Robot& robot);

}  // namespace dasr::testing
