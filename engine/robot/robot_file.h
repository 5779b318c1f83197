#pragma once

#include <string>
#include <string_view>

#include "robot/robot.h"

namespace dasr {

/// Parses and validates a robot file (format: campaigns/robots/paper.toml, README "Robot files").
/// Throws InputError naming `source`, the key and the value for unknown keys, missing fields, wrong
/// types, non-positive masses, inertia tensors that are not symmetric positive definite or break
/// the triangle inequality, zero-length axes, non-finite numbers and mismatched joint counts.
Robot ParseRobot(std::string_view text, const std::string& source);

class TomlReader;
/// Reads an [initial_state] table (base_position_m, base_attitude_euler_deg, mission_arm_joints_rad,
/// balance_arm_joints_rad) for a robot with the arms of `robot`.
InitialStateParams ReadInitialState(TomlReader& table, const RobotParams& robot);

/// Reads and parses the robot file at `source` (a path, or a "builtin:" source).
Robot LoadRobotFile(const std::string& source);

/// The built-in default robot: the paper's (campaigns/robots/paper.toml, compiled in).
Robot DefaultRobot();
inline constexpr const char* kDefaultRobotSource = "builtin:campaigns/robots/paper.toml";
/// Text of the built-in default robot file.
std::string DefaultRobotText();

}  // namespace dasr
