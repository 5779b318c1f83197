#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "robot/robot.h"
#include "scenario/scenario.h"

namespace dasr {

/// Where a parameter lives in a trial's editable scenario, and what it is.
using ParameterTarget = std::variant<double*, Eigen::Vector3d*, Vector6d*, Eigen::VectorXd*, Eigen::Matrix3d*>;

/// Which model a parameter changes.
enum class ParameterModel {
  kRobot,         ///< "robot.*": the planner's robot, and the plant's when the scenario has one robot
  kPlantRobot,    ///< "plant_robot.*": the plant's robot only (model mismatch)
  kPlanner,       ///< the planner's options
  kPlant,         ///< the plant's options
  kDisturbance,   ///< a disturbance pulse
  kPath,          ///< the desired path
  kInitialState,  ///< the plant's initial state
};
const char* ToString(ParameterModel model);

/// One row of the parameter table: every parameter a campaign may disperse is one entry. `[i]` in
/// the pattern stands for an index counted from 0 (links, wheels, disturbances, joints).
struct ParameterSpec {
  std::string pattern;    ///< e.g. "robot.mission_arm.links[i].mass_kg"
  std::string dimension;  ///< the unit kind: "mass", "length", "angle", "time", "inertia", "rate", ...
  std::string meaning;    ///< for people
  int size;               ///< flat size: 1 scalar, 3 vector, 6 per-axis gains, 9 inertia (column by column); 0: an arm's joints
  ParameterModel model;
  /// Robot parameters (kRobot, kPlantRobot): the target in a robot's parameters, or nullopt with
  /// *error set when the index is out of range.
  std::function<std::optional<ParameterTarget>(RobotParams&, std::int64_t, std::string*)> in_robot;
  /// Every other parameter: the target in the scenario.
  std::function<std::optional<ParameterTarget>(Scenario&, std::int64_t, std::string*)> in_scenario;
};

/// A planner's own options are dispersed as "planner.options.<key>", one table entry for all.
inline constexpr const char* kPlannerOptionPrefix = "planner.options.";
inline constexpr const char* kPlannerOptionPattern = "planner.options.<key>";

/// The table, in the order `dasr run --list-parameters` prints it.
const std::vector<ParameterSpec>& ParameterTable();
/// The table as text (pattern, SI unit, size, what it changes, meaning): `dasr run --list-parameters`
/// and the README's parameter list.
std::string FormatParameterTable();
/// The table entry whose pattern `name` is an instance of ("robot.mission_arm.links[2].mass_kg" ->
/// "robot.mission_arm.links[i].mass_kg"), or nullptr; whether the index exists is not checked.
const ParameterSpec* FindParameterSpec(const std::string& name);
/// The SI unit of a dimension, for people ("kg", "kg m^2", "m", "rad", "s", "1/s", ...; "" for "1").
const char* SiUnit(const std::string& dimension);

class TrialEdit;

/// A parameter name bound to one table entry and index, once, at load time: a trial locates it
/// without parsing its name.
struct BoundParameter {
  const ParameterSpec* spec = nullptr;
  std::int64_t index = -1;  ///< the [i] of the pattern, or -1
  std::string name;         ///< as written, e.g. "robot.mission_arm.links[2].mass_kg"
  int size = 0;             ///< flat size: 1 scalar, 3 vector, 6 gains, 9 inertia, n joints
  /// Where it lives in `edit` (kRobot: in edit->robot; kPlantRobot: in edit->plant_robot).
  ParameterTarget Locate(TrialEdit* edit) const;
};

/// Binds `name` against the table and the scenario's sizes (links, wheels, disturbances, joints).
/// Returns nullopt, with *error saying why, when it matches nothing or its index is out of range.
std::optional<BoundParameter> BindParameter(const Scenario& base, const std::string& name, std::string* error);

/// A trial's editable copy of a scenario: its robots as parameters, rebuilt into Robots once all
/// values are applied. "robot.*" parameters change the robot that both the planner and the plant use
/// (an exact model); "plant_robot.*" change only the plant's (model mismatch).
class TrialEdit {
 public:
  explicit TrialEdit(const Scenario& base);
  /// The parameter's current value, flat (a 3x3 matrix column by column).
  Eigen::VectorXd Read(const BoundParameter& parameter);
  /// Sets the parameter to `value` (flat, of its size).
  void Apply(const BoundParameter& parameter, const Eigen::VectorXd& value);
  /// The scenario with its robots rebuilt: the planner's from "robot.*" edits; the plant's from
  /// them too when the base scenario has one robot, then from "plant_robot.*" edits. With no
  /// plant_robot edit on a one-robot scenario, planner and plant share one Robot again.
  /// Returns false, with the reason, if a sampled robot is not physical (a mass <= 0, an inertia
  /// not positive definite or outside the triangle inequality, a non-finite vector).
  bool Build(Scenario* out, std::string* why) const;

  Scenario scenario;
  RobotParams robot;        ///< the planner's robot's parameters as edited so far
  RobotParams plant_robot;  ///< the plant's

 private:
  bool shared_robot_;  ///< the base scenario's planner and plant use one robot
  RobotParams base_robot_, base_plant_robot_;
  std::vector<std::pair<BoundParameter, Eigen::VectorXd>> robot_edits_, plant_edits_;
};

/// Reads a target's value as a flat vector (a 3x3 matrix column by column) and writes one back.
Eigen::VectorXd ReadTarget(const ParameterTarget& target);
void WriteTarget(const ParameterTarget& target, const Eigen::VectorXd& value);

}  // namespace dasr
