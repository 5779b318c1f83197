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

/// Reads and parses the robot file at `path`.
Robot LoadRobotFile(const std::string& path);

/// The built-in default robot: the paper's (campaigns/robots/paper.toml, compiled in).
Robot DefaultRobot();
/// Text of the built-in default robot file, and the name its messages use.
std::string_view DefaultRobotText();
inline constexpr const char* kDefaultRobotSource = "builtin:campaigns/robots/paper.toml";

}  // namespace dasr
