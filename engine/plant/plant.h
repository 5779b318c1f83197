#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/counter_rng.h"
#include "robot/kinematics.h"
#include "robot/robot.h"
#include "robot/state.h"

namespace dasr {

/// A rectangular force/torque pulse on the base centre of mass (paper Sec. 4.2, ERRATA G5).
/// Impulses are in N; the angular one is about C0, so about N's origin L changes by dL + p_NC0 x dP.
struct Disturbance {
  double start = 0.0;     ///< [s]
  double duration = 0.0;  ///< [s], > 0
  Eigen::Vector3d linear_impulse = Eigen::Vector3d::Zero();   ///< [N s]
  Eigen::Vector3d angular_impulse = Eigen::Vector3d::Zero();  ///< [N m s]
};

/// Which model turns the planner's rates into motion.
enum class PlantModel {
  kKinematic,  ///< every rate met exactly, the base by momentum conservation (the paper's model)
  kDynamic,    ///< MuJoCo multibody dynamics with velocity servos and motor torque limits (dynamic_plant.h)
};

/// MuJoCo's integrators (mjINT_*): semi-implicit Euler, RK4, implicit in velocity.
enum class Integrator { kEuler, kRk4, kImplicit };

/// The dynamic plant's servos and integration; read only with PlantModel::kDynamic.
struct ServoOptions {
  double gain = 1000.0;               ///< joint velocity servo kv [N m s/rad]: tau = kv (theta_dot_cmd - theta_dot)
  double wheel_gain = 1000.0;         ///< wheel motor velocity servo kv [N m s/rad]
  double joint_torque_limit = 0.0;    ///< |tau| bound of every joint motor, at the joint [N m]; 0: none
  double wheel_torque_limit = 0.0;    ///< |tau| bound of every wheel motor [N m]; 0: none
  double rotor_inertia = 0.0;         ///< each joint motor's rotor inertia [kg m^2], reflected by gear_ratio^2
  double gear_ratio = 1.0;            ///< joint motor gear ratio (> 0)
  Integrator integrator = Integrator::kImplicit;
  int substeps = 1;                   ///< MuJoCo steps per control period, in [1, kMaxSubsteps]
  static constexpr int kMaxSubsteps = 1000;
  /// Upper bounds, well inside MuJoCo's 1e10 (mjMAXVAL, beyond which it rejects a control or a state).
  static constexpr double kMaxGain = 1e9;          ///< [N m s/rad]
  static constexpr double kMaxTorque = 1e6;        ///< [N m]
  static constexpr double kMaxArmature = 1e3;      ///< rotor_inertia gear_ratio^2 [kg m^2]
};

/// The plant's options; every effect is off at its default (as in S1 and S2).
struct PlantOptions {
  PlantModel model = PlantModel::kKinematic;
  ServoOptions servo;
  double joint_rate_limit = 0.0;         ///< |theta_dot| bound [rad/s]; 0: none
  double wheel_speed_limit = 0.0;        ///< |w_c| bound [rad/s]; 0: none
  double actuator_time_constant = 0.0;   ///< first-order lag of every rate [s]; 0: none
  double base_position_noise = 0.0;      ///< std. dev. of the measured base position [m]
  double base_attitude_noise = 0.0;      ///< std. dev. per axis of the measured base attitude [rad]
  double ee_position_noise = 0.0;        ///< end-effector position [m]
  double ee_attitude_noise = 0.0;        ///< end-effector attitude [rad]
  std::uint64_t noise_seed = 0;
  std::vector<Disturbance> disturbances;

  bool IsValid(std::string* why) const;
};

const char* ToString(PlantModel model);
const char* ToString(Integrator integrator);

/// What the planner's sensors report at the start of a period.
struct PlantMeasurement {
  RobotState state;                    ///< base pose (with noise) and joints (exact encoders)
  Eigen::Vector3d p_NE = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_NE = Eigen::Quaterniond::Identity();
  Vector6d V0 = Vector6d::Zero();      ///< base twist at this instant
};

/// The free-floating robot the planner drives: each Step holds the commanded rates over one control
/// period. Implementations: KinematicPlant (the paper's model) and DynamicPlant (MuJoCo). One
/// instance per run and thread.
class Plant {
 public:
  virtual ~Plant() = default;

  /// Holds the commanded rates (after the options' lag and limits) for `h` seconds.
  virtual void Step(const Eigen::VectorXd& theta_dot_a, const Eigen::VectorXd& theta_dot_b,
                    const Eigen::VectorXd& wheel_speeds, double h) = 0;
  /// Fills `out` with the measurement at the current time (noise drawn by step count).
  virtual void Measure(PlantMeasurement* out) const = 0;

  virtual double time() const = 0;
  virtual const RobotState& state() const = 0;
  /// Momentum [P; L about N's origin] in N: the initial one plus every impulse applied so far.
  virtual const Vector6d& momentum() const = 0;
  /// Kinematics of the plant's robot at state(): the momentum map, J0, Jm, the end-effector pose and
  /// the centres of mass (the per-body poses may be NaN: ComputeKinematics at state() gives them).
  virtual const Kinematics& kinematics() const = 0;
  /// The joint rates and wheel speeds now (the kinematic plant: those applied over the last period),
  /// with the base twist [m/s; rad/s] in N.
  virtual const RobotVelocity& velocity() const = 0;
  /// |momentum summed body by body from the motion now - momentum()| [N s, N m s], found without
  /// the momentum map kinematics() holds; `largest_body_momentum`, if given, receives max_i |m_i v_i|.
  virtual double MomentumResidual(double* largest_body_momentum = nullptr) const = 0;
  /// Whether the last step's rates hit the joint-rate or wheel-speed limit.
  virtual bool joint_rate_limited() const = 0;
  virtual bool wheel_speed_limited() const = 0;
  /// Time [s] of the last step during which a joint or wheel motor was at its torque limit.
  virtual double torque_limited_s() const { return 0.0; }
  /// Why the last step cannot be trusted (a MuJoCo warning), or empty.
  virtual const std::string& failure() const;
  /// H0 numerically singular at the current state: the system's central inertia, whose 3x3 solve
  /// gives eq. (6) (momentum.h), has a reciprocal condition number (1-norm) below 1e-14, or is NaN.
  bool H0_singular() const;
};

/// The plant `options.model` names, for `robot` from `initial` with momentum `F0`.
std::unique_ptr<Plant> MakePlant(const Robot& robot, const PlantOptions& options, const RobotState& initial,
                                 const Vector6d& F0);

/// The actuators both plants share: a first-order lag towards the command (exact over a held
/// period of `h` s), then the rate and speed limits. Updates `applied`'s rates (the lag's state);
/// returns whether the joint-rate and the wheel-speed limit cut.
struct ShapedRates {
  bool joint_rate_limited = false;
  bool wheel_speed_limited = false;
};
ShapedRates ShapeRates(const PlantOptions& options, const Eigen::VectorXd& theta_dot_a,
                       const Eigen::VectorXd& theta_dot_b, const Eigen::VectorXd& wheel_speeds, double h,
                       RobotVelocity* applied);

/// The measurement both plants report: `state`, the end-effector pose of `kin` and the base twist
/// `V0`, with the options' sensor noise (drawn from `noise` by the step count `steps`).
void Measure(const PlantOptions& options, const CounterRng& noise, std::int64_t steps, const RobotState& state,
             const Kinematics& kin, const Vector6d& V0, PlantMeasurement* out);

/// The first time in (t, t_end) [s] where a pulse starts or ends (more than 1e-12 s inside), else
/// t_end: where both plants split an integration step.
double NextPulseEdge(const std::vector<Disturbance>& disturbances, double t, double t_end);

/// The wrench [force [N]; torque about C0 [N m]] in N of the pulses acting at `t` [s].
Vector6d DisturbanceWrenchAt(const std::vector<Disturbance>& disturbances, double t);

}  // namespace dasr
