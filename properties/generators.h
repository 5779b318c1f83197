#pragma once

#include <ostream>
#include <rapidcheck.h>

#include "robot/robot.h"
#include "robot/state.h"

namespace dasr::properties {

/// A double uniform on [lo, hi] on a grid of `steps` (bounded doubles from integer ranges:
/// rapidcheck's arbitrary<double> spans 1e16).
rc::Gen<double> InRange(double lo, double hi, int steps = 100000);

/// A physically valid robot around the reference one: masses x[0.7, 1.3], centre-of-mass vectors
/// moved by up to 2 cm, inertias scaled x[0.7, 1.3] and turned by up to 0.3 rad (so still symmetric
/// positive definite within the triangle inequality), joint axes tilted by up to 0.05 rad.
rc::Gen<RobotParams> GenRobotParams();

/// A state near the robot's initial one (joints +-0.4 rad, base moved and turned a little);
/// `near_singular`: the mission wrist joint 5 within 0.02 rad of zero.
rc::Gen<RobotState> GenState(const RobotParams& robot, bool near_singular);

/// Gains per axis in [0.5, 4] 1/s.
rc::Gen<Vector6d> GenGains();

}  // namespace dasr::properties

namespace dasr {
/// How rapidcheck prints generated robots and states in a counterexample.
void showValue(const RobotParams& robot, std::ostream& os);
void showValue(const RobotState& state, std::ostream& os);
}  // namespace dasr
