#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "robot/robot.h"

namespace dasr {

// Bounds on a robot's numbers, for TOML and URDF robots alike: they catch a slip of units or digits
// (1e308 kg, millimetres written as metres) long before a product of them overflows; the
// International Space Station is 4.2e5 kg and 110 m across.
inline constexpr double kMaxRobotMass = 1e9;                                              // [kg]
inline constexpr double kMaxRobotLength = 1e3;                                            // [m]
inline constexpr double kMaxRobotInertia = kMaxRobotMass * kMaxRobotLength * kMaxRobotLength;  // [kg m^2]

/// Parses and validates a robot file (format: campaigns/robots/paper.toml, README "Robot files").
/// Throws InputError naming `source`, the key and the value for unknown keys, missing fields, wrong
/// types, non-positive masses, inertia tensors that are not symmetric positive definite or break
/// the triangle inequality, zero-length axes, non-finite numbers and mismatched joint counts.
Robot ParseRobot(std::string_view text, const std::string& source);

class TomlReader;
/// Reads an [initial_state] table (base_position_m, base_attitude_euler_deg, mission_arm_joints_rad,
/// balance_arm_joints_rad) for a robot with the arms of `robot`.
InitialStateParams ReadInitialState(TomlReader& table, const RobotParams& robot);

/// Reads and parses the robot at `source` (a path, or a "builtin:" source): a URDF robot and its
/// sidecar (urdf_file.h) when `source` ends in ".urdf", else a TOML robot file. Appends the text of each file read (the robot file, then
/// for URDF the sidecar) to *texts unless it is null: what a campaign's hash covers.
Robot LoadRobotSource(const std::string& source, std::vector<std::string>* texts);

/// LoadRobotSource without the texts.
Robot LoadRobotFile(const std::string& source);

/// The built-in default robot: the paper's (campaigns/robots/paper.toml, compiled in).
Robot DefaultRobot();
inline constexpr const char* kDefaultRobotSource = "builtin:campaigns/robots/paper.toml";
/// Text of the built-in default robot file.
std::string DefaultRobotText();

}  // namespace dasr
