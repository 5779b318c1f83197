#pragma once

#include <string>
#include <vector>

#include "planner/planner.h"
#include "robot/robot.h"
#include "robot/state.h"

namespace dasr::properties {

/// The planner and the plant on one robot (exact model, exact momentum) driving the end effector
/// and the base towards targets at rest, offset from where they start: the setting in which the
/// paper proves e_dot = -k e.
struct ClosedLoopCase {
  RobotParams robot;
  RobotState state;
  PlannerOptions planner;
  Eigen::Vector3d ee_position_offset = Eigen::Vector3d::Zero();  ///< target - start [m], in N
  Eigen::Vector3d ee_rotation_offset = Eigen::Vector3d::Zero();  ///< rotation vector [rad], in E
  Eigen::Vector3d base_position_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_rotation_offset = Eigen::Vector3d::Zero();
  double period = 1e-3;
  double duration = 1.0;
  /// A moving path: the end-effector target travels (line + slerp, quintic, REFERENCE.md) by these
  /// offsets over `path_duration` from where the offset target above starts; zero: at rest.
  Eigen::Vector3d path_position_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d path_rotation_offset = Eigen::Vector3d::Zero();
  double path_duration = 1.0;
};

/// Per control period: the time, |e| of the end effector and of the base ([m; MRP] 6-vectors), and
/// the smallest singular values of J_m and J_Tw^b the planner met.
struct ClosedLoopTrace {
  std::vector<double> t, ee_error, base_error, sigma_Jm, sigma_JTwb;
  double min_sigma_Jm = 0.0, min_sigma_JTwb = 0.0;
  double max_path_speed = 0.0;  ///< largest |v_d| + |w_d| of the end-effector path [m/s + rad/s]
};

/// delta(h): the floor that holding the rates over a period h sets on a moving path, h times the
/// path's largest speed (first order in h; zero on a path at rest).
double HoldingFloor(const ClosedLoopCase& c, const ClosedLoopTrace& trace);

ClosedLoopTrace RunClosedLoop(const ClosedLoopCase& c);

/// |e(t)| <= |e(0)| exp(-k (t - t0)) (1 + eps) + delta for every sample; on failure `why` says where.
bool DecaysAtLeastAt(const std::vector<double>& t, const std::vector<double>& error, double k, double eps,
                     double delta, std::string* why);

}  // namespace dasr::properties
