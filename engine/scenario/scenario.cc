#include "scenario/scenario.h"

#include <cmath>

namespace dasr {

bool Scenario::IsValid(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (robot == nullptr || plant_robot == nullptr) return fail("no robot");
  for (const Robot* r : {robot.get(), plant_robot.get()}) {
    if (initial.theta_a.size() != r->num_joints(ArmId::kMission) ||
        initial.theta_b.size() != r->num_joints(ArmId::kBalance)) {
      return fail("initial joint angles do not match the robot " + r->name());
    }
  }
  if (robot->num_wheels() != plant_robot->num_wheels()) return fail("planner and plant robots differ in wheel count");
  if (goal.from_joints && goal.mission_arm_joints.size() != robot->num_joints(ArmId::kMission)) {
    return fail("path goal joint angles do not match the mission arm");
  }
  if (!(goal.crossing_family == 0 || goal.crossing_family == 1 || goal.crossing_family == 2 || goal.crossing_family == 3)) {
    return fail("path crossing family must be 0 (none), 1 (wrist), 2 (elbow) or 3 (shoulder)");
  }
  if (!std::isfinite(goal.crossing_offset)) return fail("path crossing offset must be finite");
  if (!(control_period > 0.0) || !std::isfinite(control_period)) return fail("control period must be > 0");
  if (!(horizon >= control_period) || !std::isfinite(horizon)) return fail("horizon must be >= the control period");
  if (horizon / control_period > static_cast<double>(kMaxSteps)) {
    return fail("horizon must be at most " + std::to_string(kMaxSteps) + " control periods");
  }
  if (!(path_duration > 0.0)) return fail("path duration must be > 0");
  if (!(momentum_filter_time_constant >= 0.0) || !std::isfinite(momentum_filter_time_constant)) {
    return fail("momentum filter time constant must be >= 0 and finite");
  }
  std::string sub;
  if (!planner.IsValid(&sub)) return fail("planner: " + sub);
  if (!plant.IsValid(&sub)) return fail("plant: " + sub);
  return true;
}

}  // namespace dasr
