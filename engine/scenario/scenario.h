#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/planner.h"
#include "plant/plant.h"
#include "robot/robot.h"
#include "robot/state.h"

namespace dasr {

/// Where the desired end-effector path ends (REFERENCE.md): either joint angles of the mission arm
/// (forward kinematics of the planner's robot with the base at its initial pose) followed by a turn
/// in the end-effector frame, or a pose in N.
struct PathGoal {
  bool from_joints = true;
  Eigen::VectorXd mission_arm_joints;                  ///< [rad], when from_joints
  Eigen::Vector3d turn_axis_E = Eigen::Vector3d::UnitX();
  double turn_angle = 0.0;                             ///< [rad] about turn_axis_E, after the joints
  Eigen::Vector3d p_NE = Eigen::Vector3d::Zero();      ///< when !from_joints
  Eigen::Quaterniond q_NE = Eigen::Quaterniond::Identity();
  /// The path generator (path/singular_crossing.h), with from_joints: 0 none, 1 wrist, 2 elbow,
  /// 3 shoulder (a number, so that a campaign can choose it), and the key joint's offset [rad] from
  /// the singular set.
  double crossing_family = 0.0;
  double crossing_offset = 0.0;
};

/// How the planner knows the momentum F (REFERENCE.md S1, S2).
enum class MomentumKnowledge {
  kExact,      ///< read from the plant
  kEstimated,  ///< first-order filter of H V from the previous period's measured V0 and commanded rates
};

/// One experiment: robot, initial state, desired path, planner, plant and timing. Plain data;
/// scenario_file.h reads it from TOML, and a campaign changes its fields trial by trial.
struct Scenario {
  std::string name;
  std::string source;                           ///< where it was read from
  std::shared_ptr<const Robot> robot;           ///< the planner's model
  std::vector<std::string> robot_texts;         ///< the robot files' texts as read (a campaign's hash covers them)
  std::shared_ptr<const Robot> plant_robot;     ///< the plant's robot (== robot unless given)
  RobotState initial;                           ///< of the plant; the planner measures it
  Vector6d initial_momentum = Vector6d::Zero(); ///< [P; L about N's origin]
  PathGoal goal;
  double path_duration = 10.0;                  ///< T [s]
  PlannerOptions planner;
  MomentumKnowledge momentum = MomentumKnowledge::kExact;
  double momentum_filter_time_constant = 0.2;   ///< [s], kEstimated; 0: no filter (the previous period's H V)
  PlantOptions plant;
  double control_period = 1e-3;                 ///< h [s]
  double horizon = 20.0;                        ///< [s]
  /// The most control steps (horizon / control_period) a scenario may ask for: 10^8, 28 hours at
  /// 1 kHz. Checked before the step count becomes an integer (and sizes a recorded series).
  static constexpr long long kMaxSteps = 100'000'000;
  /// The most control periods a recorded time series may cover: 10^6 (a SeriesRow is about 0.5 kB,
  /// so 0.5 GB; 1000 s at 1 kHz).
  static constexpr long long kMaxSeriesSteps = 1'000'000;
  double base_hold_position_tolerance = 1e-3;   ///< [m], for the hold metric (ERRATA P1)
  double base_hold_attitude_tolerance = 0.1 * 3.14159265358979323846 / 180.0;  ///< [rad]

  /// Checks what the file reader cannot: sizes against the robots, timing.
  bool IsValid(std::string* why) const;
};

}  // namespace dasr
