#pragma once

#include <string>
#include <string_view>

#include "robot/robot.h"

namespace dasr {

/// The sidecar of a URDF robot: "model.urdf" -> "model.dasr.toml" in the same folder (disk or
/// "builtin:" source). It says what a URDF cannot: the base link, each arm's end link, which joints
/// are reaction wheels, and the initial state (README "Robots from URDF").
std::string SidecarPathOf(const std::string& urdf_source);

/// Converts a URDF robot (text read by urdfdom) and its sidecar (TOML: base_link, [mission_arm]
/// end_link, [balance_arm] end_link, wheels, [initial_state], optional name) to dasr's model.
/// B has the base link's orientation and its origin at the base centre of mass C0; each arm is the
/// chain of revolute/continuous joints from the base link to its end link, fixed joints composed in;
/// links fixed to a body are lumped into it, and wheel links into the base as if locked (ERRATA G6).
/// The mission arm's end link must be parallel to the last arm link's frame L_n (E = L_n). Throws
/// InputError naming `urdf_source` and the element (link, joint) or `sidecar_source` and the key,
/// for everything robot_file.h's ParseRobot rejects and for a tree that does not match the sidecar.
/// Thread-safe (urdfdom's parses are serialised).
Robot ParseUrdfRobot(std::string_view urdf_text, std::string_view sidecar_text, const std::string& urdf_source,
                     const std::string& sidecar_source);

/// `robot` as URDF text (numbers {:.17g}): link frames are the L_i (origin J_i), the base link's
/// origin is C0, each arm hangs on a massless fixed "mount" link turned by mount_angle about z_B,
/// the end links "a_ee" and "b_ee" sit at the points after the last b; wheels are massless thin
/// discs (WheelParams::DiscInertia), and the base link carries base_inertia minus those, so that
/// ParseUrdfRobot of the pair gives `robot` back (exactly for the paper robot). Throws InputError if
/// that base link's inertia would not be a body's (a wheel heavier than the base can hold).
std::string RobotUrdf(const Robot& robot);

/// The sidecar for RobotUrdf(robot) saved as `urdf_file_name` (named in its header comment).
std::string RobotUrdfSidecar(const Robot& robot, const std::string& urdf_file_name);

/// Writes RobotUrdf(robot) to `urdf_path` (which must end in ".urdf") and its sidecar to
/// SidecarPathOf(urdf_path), each through a temporary file in the same folder renamed into place,
/// so that neither is ever half-written. Throws InputError naming the path it cannot write.
void WriteRobotUrdf(const Robot& robot, const std::string& urdf_path);

}  // namespace dasr
