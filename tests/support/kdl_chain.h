#pragma once

#include <kdl/chain.hpp>

#include "robot/robot.h"
#include "robot/state.h"

namespace dasr::testing {

/// The mission arm as an Orocos KDL chain rooted in N, with the base frozen at `state`'s pose:
/// a fixed segment from N to joint 1 (R_NB R_z(mount)), then one revolute segment per link whose
/// tip is the next joint (a_i + b_i in L_i). Built from the parameters only.
KDL::Chain MissionArmChain(const Robot& robot, const RobotState& state);

}  // namespace dasr::testing
