#pragma once

#include <Eigen/Core>
#include <string>
#include <variant>
#include <vector>

#include "robot/robot.h"
#include "scenario/scenario.h"

namespace dasr {

/// A trial's editable copy of a scenario: its robots as parameters, rebuilt into Robots once all
/// values are applied. "robot.*" parameters change the robot that both the planner and the plant use
/// (an exact model); "plant_robot.*" change only the plant's (model mismatch).
struct TrialEdit {
  explicit TrialEdit(const Scenario& base);
  /// Sets parameter `name` (which LocateParameter must accept) to `value`.
  void Apply(const std::string& name, const Eigen::VectorXd& value);
  /// The scenario with its robots rebuilt: the planner's from "robot.*" edits; the plant's from
  /// them too when the base scenario has one robot, then from "plant_robot.*" edits. With no
  /// plant_robot edit on a one-robot scenario, planner and plant share one Robot again.
  /// Returns false, with the reason, if a sampled robot is not physical (a mass <= 0, an inertia
  /// not positive definite or outside the triangle inequality, a non-finite vector).
  bool Build(Scenario* out, std::string* why) const;

  Scenario scenario;
  RobotParams robot;        ///< scratch for locating and reading robot parameters
  RobotParams plant_robot;
  bool shared_robot;        ///< the base scenario's planner and plant use one robot

 private:
  RobotParams base_robot_, base_plant_robot_;
  std::vector<std::pair<std::string, Eigen::VectorXd>> robot_edits_, plant_edits_;
};

/// Where a named parameter lives in a TrialEdit, and what it is.
using ParameterTarget = std::variant<double*, Eigen::Vector3d*, Vector6d*, Eigen::VectorXd*, Eigen::Matrix3d*>;

/// The parameter names a campaign may disperse (README "Campaign files"), e.g.
/// robot.base.mass_kg, robot.mission_arm.links[2].inertia_kgm2, plant_robot.balance_arm.links[1].a_m,
/// planner.k_e_per_s, disturbances[0].linear_impulse_Ns, path.goal.mission_arm_joints_rad[4].
/// Returns the target, or an empty string in *error naming why the name matches nothing.
bool LocateParameter(TrialEdit* edit, const std::string& name, ParameterTarget* target, std::string* error);

/// The physical dimension of a parameter from its unit suffix ("length", "angle", "mass", ...).
std::string ParameterDimension(const std::string& name);

/// Reads a target's value as a flat vector (a 3x3 matrix column by column) and writes one back.
Eigen::VectorXd ReadTarget(const ParameterTarget& target);
void WriteTarget(const ParameterTarget& target, const Eigen::VectorXd& value);

}  // namespace dasr
