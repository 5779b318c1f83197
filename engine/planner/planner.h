#pragma once

#include <limits>
#include <string>
#include <vector>

#include "math/damped_inverse.h"
#include "path/pose.h"
#include "robot/kinematics.h"
#include "robot/robot.h"
#include "robot/state.h"

namespace dasr {

/// How the mission arm's rates are solved from the commanded end-effector twist. The balance arm
/// and the wheels always use the paper's schedule (eq. 23 on J_Tw^b).
enum class MissionInverse {
  kPaperCosine,     ///< eqs. (22)-(23), ERRATA E3
  kConstantDamping, ///< Wampler (1986) DLS, lambda = lambda_m always
  kSmallestOnly,    ///< Chiaverini (1997): damping scheduled on, and applied to, the smallest sigma only
  kSdls,            ///< Buss & Kim (2005) selectively damped least squares (planner/sdls.h)
};

/// The pose-feedback planner of paper eqs. (19)-(29) with ERRATA E1-E5, and the comparison planners
/// that differ from it only in their gains or mission-arm inverse. Names: pose_feedback, open_loop
/// (k_e = k_0 = 0, ERRATA P3), dls, chiaverini, sdls.
struct PlannerOptions {
  std::string name = "pose_feedback";
  Vector6d k_e = Vector6d::Constant(2.0);  ///< end-effector gains [1/s], per axis [x y z, sigma_x..z]
  Vector6d k_0 = Vector6d::Constant(2.0);  ///< base gains [1/s]
  double xi = 0.05;                        ///< singular threshold, in J's units (REFERENCE.md)
  double lambda_m = 0.05;                  ///< largest damping
  MissionInverse mission_inverse = MissionInverse::kPaperCosine;
  double sdls_gamma_max = 0.7853981633974483;  ///< SDLS clamp on one period's joint step [rad] (pi/4)
  /// Test switches that restore the paper's printed (wrong) signs of eqs. (28) / (29), ERRATA E1 / E2.
  bool printed_sign_eq28 = false;
  bool printed_sign_eq29 = false;

  bool IsValid(std::string* why) const;
  /// `base` with the gains and inverse of the planner called `name`; throws InputError if unknown.
  static PlannerOptions ForName(const std::string& name, const PlannerOptions& base);
  static const std::vector<std::string>& Names();
  /// One line for people about the planner called `name` (`dasr list`); throws InputError if unknown.
  static const char* Describe(const std::string& name);
};

/// What the planner sees at the start of a control period.
struct PlannerInput {
  const RobotState* measured = nullptr;                 ///< measured base pose and joint angles
  Eigen::Vector3d p_NE = Eigen::Vector3d::Zero();       ///< measured end-effector position [m]
  Eigen::Quaterniond q_NE = Eigen::Quaterniond::Identity();  ///< measured end-effector attitude
  Vector6d F = Vector6d::Zero();                        ///< momentum [P; L about N's origin] it uses
  PoseAndTwist desired_ee;                              ///< read at the start of the period
  PoseAndTwist desired_base;
  double period = 1e-3;                                 ///< control period [s] (SDLS's step)
};

/// The planner's output: rates to hold over the period, and what it found on the way.
struct PlannerCommand {
  Eigen::VectorXd theta_dot_a, theta_dot_b, wheel_speeds;  ///< [rad/s]
  Vector6d V0_cmd = Vector6d::Zero();   ///< commanded base twist -J_e^-1 k_0 e_0 (+ desired), in N
  Vector6d e_ee = Vector6d::Zero();     ///< end-effector pose error [m; MRP]
  Vector6d e_base = Vector6d::Zero();   ///< base pose error [m; MRP]
  /// sigma_min of J_m and whether it was damped. sigma_min is exact where an SVD ran (always below xi)
  /// and otherwise the lower bound 1/|J_m^-1|_F, above xi (sigma_min_exact false; SDLS: always exact).
  DampedInverseInfo mission;
  /// sigma_min of J_Tw^b [kg m]: exact (the SVD's below xi, SmallestSingularValue3 where the
  /// Gauss-Jordan inverse served), except where PlannerWorkspace::exact_balance_sigma_below says the
  /// lower bound will do.
  DampedInverseInfo balance;
};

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

/// Immutable; Plan() is thread-safe with one workspace per thread and does not allocate.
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
  /// The rates for one period, eqs. (19)-(29) with ERRATA E1-E5.
  const PlannerCommand& Plan(const PlannerInput& input, PlannerWorkspace* ws) const;

 private:
  const Robot& robot_;
  PlannerOptions options_;
  // eq. (29)'s damped inverse in B, W^# for W = [J_k u_k] (the wheels' angular momentum per rad/s,
  // 3 x n_w): H_w^w = R_NB W in N, whose singular values are W's, so (R_NB W)^# = W^# R_NB^T
  // for every damping schedule of sigma; the robot's constant, formed once. n_w x 3.
  Eigen::Matrix<double, Eigen::Dynamic, 3> wheel_inverse_B_;
};

}  // namespace dasr
