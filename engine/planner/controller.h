#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "math/damped_inverse.h"
#include "path/pose.h"
#include "planner/planner_options.h"
#include "robot/kinematics.h"
#include "robot/robot.h"
#include "robot/state.h"

namespace dasr {

/// What a controller sees at the start of a control period. Frames and units: notation.h.
struct PlannerInput {
  const Robot* robot = nullptr;                         ///< the planner's model (may differ from the plant's)
  const RobotState* measured = nullptr;                 ///< measured base pose and joint angles
  /// `robot`'s kinematics at `*measured` (poses, J0, Jm, the momentum map H0, Ha, Hb, Hw).
  const Kinematics* kinematics = nullptr;
  Eigen::Vector3d p_NE = Eigen::Vector3d::Zero();       ///< measured end-effector position [m]
  Eigen::Quaterniond q_NE = Eigen::Quaterniond::Identity();  ///< measured end-effector attitude
  Vector6d F = Vector6d::Zero();                        ///< momentum [P; L about N's origin] [N s; N m s]
  PoseAndTwist desired_ee;                              ///< desired E pose and twist, read at the period's start
  PoseAndTwist desired_base;                            ///< desired base pose (C0, B) and twist
  double t = 0.0;                                       ///< the period's start [s]
  double period = 1e-3;                                 ///< control period h [s]: the rates are held over it
  /// A hint for controllers that report sigma_min of J_Tw^b: its exact value is needed only below
  /// this [kg m] (the shipped planners use it; others may ignore it).
  double exact_balance_sigma_below = std::numeric_limits<double>::infinity();
};

/// What a controller returns for one period: rates to hold over it, and what it found on the way.
/// The harness sizes the three rate vectors (n_a, n_b, n_w) before the call; a controller that
/// leaves a different size, or a non-finite entry, fails its trial (numerical_failure).
struct PlannerCommand {
  Eigen::VectorXd theta_dot_a, theta_dot_b, wheel_speeds;  ///< [rad/s]; wheel speeds relative to B
  Vector6d V0_cmd = Vector6d::Zero();   ///< commanded base twist [m/s; rad/s], in N (diagnostic)
  Vector6d e_ee = Vector6d::Zero();     ///< end-effector pose error [m; MRP] (diagnostic)
  Vector6d e_base = Vector6d::Zero();   ///< base pose error [m; MRP] (diagnostic)
  /// sigma_min of J_m and of J_Tw^b and whether each was damped. A controller that leaves
  /// sigma_min NaN (as the harness sets it before the call) has the harness compute it exactly from
  /// the kinematics. The shipped planners report a lower bound 1/|J^-1|_F above xi
  /// (sigma_min_exact false) where their Gauss-Jordan shortcut served.
  DampedInverseInfo mission;
  DampedInverseInfo balance;
};

/// The system under test: called once per control period, in time order, by one thread. One
/// controller is made per run (per trial), so it may keep state from period to period; runs on
/// other threads have their own.
class Controller {
 public:
  virtual ~Controller() = default;
  /// The rates for the period starting at `in.t`. May throw: the trial then ends as a
  /// numerical_failure carrying the exception's message, and the campaign goes on.
  virtual void Plan(const PlannerInput& in, PlannerCommand* out) = 0;
};

/// One of a planner's own options ([planner.options] in a scenario, "planner.options.<name>" in a
/// campaign's dispersions).
struct PlannerOptionSpec {
  std::string name;          ///< letters, digits and '_'
  double default_value = 0.0;
  std::string unit;          ///< for people ("1/s", "rad", "" for none)
  std::string description;   ///< for people
  double min = -std::numeric_limits<double>::infinity();  ///< allowed range, inclusive
  double max = std::numeric_limits<double>::infinity();
};

/// Makes the controller for one run: `robot` is the planner's model (outlives the controller) and
/// `options` the scenario's [planner] table, own options included. Called from worker threads, so
/// it must not touch shared mutable state. A throw fails the trial (at load, for the nominal
/// scenario: an input error).
using ControllerFactory = std::function<std::unique_ptr<Controller>(const Robot& robot, const PlannerOptions& options)>;

/// A planner as the registry knows it.
struct PlannerDefinition {
  std::string description;                 ///< one line for `dasr list`
  std::vector<PlannerOptionSpec> options;  ///< its own options, in this order in PlannerOptions::options
  ControllerFactory make;
};

/// Registers a planner under `name` (letters, digits, '_', '-'), before dasr::Main or any scenario
/// is read. Throws std::invalid_argument for a malformed or taken name, a malformed option or a
/// missing factory. Thread-safe, but meant for main().
void RegisterPlanner(const std::string& name, PlannerDefinition definition);

/// The definition registered as `name`; throws InputError listing the known names if none is.
/// The shipped planners (pose_feedback, open_loop, dls, chiaverini, sdls) are always registered.
const PlannerDefinition& FindPlanner(const std::string& name);

/// The controller for one run of the planner `options.name` (FindPlanner, then its factory).
std::unique_ptr<Controller> MakeController(const Robot& robot, const PlannerOptions& options);

}  // namespace dasr
