#pragma once

#include <random>

#include "robot/robot.h"
#include "robot/state.h"

namespace dasr::testing {

/// The three input regimes of every kinematics test (manif's habit).
enum class Regime {
  kZero,          ///< base at N's origin, identity attitude, every joint zero
  kNearSingular,  ///< random, but the mission wrist joint 5 within 1e-6 rad of zero
  kRandom,        ///< random base pose, joints uniform in [-pi, pi]
};

/// A state of `robot` in `regime`, from `rng`.
RobotState RandomState(const Robot& robot, Regime regime, std::mt19937_64& rng);

/// A generalized velocity with entries uniform in [-1, 1] (SI units).
RobotVelocity RandomVelocity(const Robot& robot, std::mt19937_64& rng);

}  // namespace dasr::testing
