#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "math/damped_inverse.h"
#include "path/pose.h"
#include "planner/controller.h"
#include "robot/kinematics.h"
#include "robot/robot.h"
#include "robot/state.h"

namespace dasr {

/// The controllers dasr ships: the pose-feedback planner and the comparison planners that differ
/// from it only in their gains or mission-arm inverse (pose_feedback, open_loop, dls, chiaverini,
/// sdls), as the registry (planner/controller.h) registers them.
std::vector<std::pair<std::string, PlannerDefinition>> ShippedPlanners();

/// Per-thread scratch of one planner.
struct PlannerWorkspace {
  explicit PlannerWorkspace(const Robot& robot);
  PlannerWorkspace(const PlannerWorkspace&) = delete;  // `observed` may point into it
  PlannerWorkspace& operator=(const PlannerWorkspace&) = delete;
  Kinematics kin;
  /// What Plan() reads: `kin`, or the caller's kinematics named by the last Observe().
  const Kinematics* observed = nullptr;
  PlannerCommand command;
  /// The warm starts of the damped inverses of J_m and J_Tw^b from one period to the next; cold in a
  /// new workspace.
  DampedInverseState mission_inverse, balance_inverse;
  /// Where the Gauss-Jordan inverse served J_Tw^b, its exact sigma_min is computed only if the lower
  /// bound 1 / |J^-1|_F is below this [kg m]; otherwise `command.balance` keeps the bound
  /// (sigma_min_exact false). The rates are the same either way. The default, infinity, always gives
  /// the exact value. A caller that needs only the smallest value met sets its minimum so far: a
  /// period whose bound is not below it cannot lower it.
  double exact_balance_sigma_below = std::numeric_limits<double>::infinity();
};

/// The pose-feedback planner of paper eqs. (19)-(29) with ERRATA E1-E5, with the mission-arm
/// inverse and gains its options say (the shipped planners set them by name). Immutable; Plan() is
/// thread-safe with one workspace per thread and does not allocate.
class Planner {
 public:
  /// Throws InputError if options are invalid. `robot` is the planner's model and must outlive it.
  Planner(const Robot& robot, PlannerOptions options);

  /// Computes the planner's kinematics at the measured state into `ws->kin` (for a momentum
  /// estimate, say). Plan() requires it to have been called for `*input.measured`.
  const Kinematics& Observe(const RobotState& measured, PlannerWorkspace* ws) const;
  /// The same as Observe(measured, ws) when `kin` was computed by ComputeKinematics for the planner's
  /// own robot at `measured`: Plan() reads `kin` itself (bit-identical, and cheaper), so `kin` must
  /// stay unchanged until Plan() has returned.
  const Kinematics& Observe(const RobotState& measured, const Kinematics& kin, PlannerWorkspace* ws) const;
  /// The rates for one period, eqs. (19)-(29) with ERRATA E1-E5, into `ws->command`.
  const PlannerCommand& Plan(const PlannerInput& input, PlannerWorkspace* ws) const { return Plan(input, ws, &ws->command); }
  /// The same into `*out`, whose rate vectors must be sized for the robot (then nothing allocates).
  const PlannerCommand& Plan(const PlannerInput& input, PlannerWorkspace* ws, PlannerCommand* out) const;

 private:
  const Robot& robot_;
  PlannerOptions options_;
  // eq. (29)'s damped inverse in B, W^# for W = [J_k u_k] (the wheels' angular momentum per rad/s,
  // 3 x n_w): H_w^w = R_NB W in N, whose singular values are W's, so (R_NB W)^# = W^# R_NB^T
  // for every damping schedule of sigma; the robot's constant, formed once. n_w x 3.
  Eigen::Matrix<double, Eigen::Dynamic, 3> wheel_inverse_B_;
};

}  // namespace dasr
