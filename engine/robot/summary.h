#pragma once

#include <string>

#include "robot/robot.h"

namespace dasr {

/// A human-readable summary of `robot`: each body's mass, the total mass, the wheels and the
/// end-effector pose at the initial state. With `paper_column`, the initial pose is set beside the
/// paper's eqs. (32)-(33) and their difference.
std::string FormatRobotSummary(const Robot& robot, const std::string& source, bool paper_column);

}  // namespace dasr
