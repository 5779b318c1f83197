#pragma once

#include <cstdint>
#include <string>

#include "plant/mujoco_model.h"
#include "plant/plant.h"

namespace dasr {

/// The full-dynamics plant: the plant's robot as a MuJoCo 2.2.2 model (MujocoModelXml with its
/// servos), free-floating, no gravity, no contacts. Each control period holds the commanded rates,
/// after the options' lag and limits, as the velocity servos' set points (a zero-order hold: the
/// period is `substeps` MuJoCo steps of h / substeps, split where a pulse starts or ends); the
/// servos' torques, clamped at the motor limits, move the coupled multibody system, and the base moves
/// by its dynamics, not by eq. (6). Under the implicit integrator a motor whose servo would exceed its
/// limit over a step applies the limit as a constant torque for that step (Substep says why); the
/// explicit ones use MuJoCo's own clamp. A pulse is MuJoCo's xfrc_applied on the base body at C0.
///
/// momentum() is the initial momentum plus the impulses (as in KinematicPlant); MomentumResidual()
/// compares it with MuJoCo's own momentum of the state (mj_subtreeVel), so it measures how well the
/// integration conserves momentum. A MuJoCo warning in a step (a bad number in qpos, qvel or qacc,
/// after which MuJoCo resets its state; bad controls; a singular inertia) is reported by failure(),
/// and the plant steps no further. One instance per run and thread.
class DynamicPlant final : public Plant {
 public:
  /// Throws InputError if MuJoCo rejects the generated model or the options are invalid.
  DynamicPlant(const Robot& robot, PlantOptions options, const RobotState& initial, const Vector6d& F0);

  void Step(const Eigen::VectorXd& theta_dot_a, const Eigen::VectorXd& theta_dot_b,
            const Eigen::VectorXd& wheel_speeds, double h) override;
  void Measure(PlantMeasurement* out) const override;

  double time() const override { return time_; }
  const RobotState& state() const override { return state_; }
  const Vector6d& momentum() const override { return F_; }
  /// Full kinematics (per-body poses too) of the plant's robot at state().
  const Kinematics& kinematics() const override { return kin_; }
  /// The joint rates, wheel speeds and base twist at the end of the last step (MuJoCo's qvel).
  const RobotVelocity& velocity() const override { return velocity_; }
  /// Against MuJoCo's momentum at the end of the last step: P = m v_com and L = L_com + p_com x P
  /// from mj_subtreeVel; the largest |m_i v_i| from each body's centre-of-mass velocity.
  double MomentumResidual(double* largest_body_momentum = nullptr) const override;
  bool joint_rate_limited() const override { return joint_rate_limited_; }
  bool wheel_speed_limited() const override { return wheel_speed_limited_; }
  double torque_limited_s() const override { return torque_limited_s_; }
  const std::string& failure() const override { return failure_; }

  /// MuJoCo's momentum [P; L about N's origin] in N at the end of the last step.
  Vector6d MujocoMomentum() const;
  /// The set points the servos held over the last period (after lag and limits).
  const RobotVelocity& set_points() const { return set_points_; }

 private:
  // One MuJoCo step of `dt` [s] from time t with the pulses' wrench at its middle; adds the impulse to
  // F_ (the torque about N's origin from the base's positions at both ends) and the time at a torque
  // limit; false, with failure_ set, on a MuJoCo warning.
  bool Substep(double t, double dt);
  // state_, velocity_ and kin_ from qpos and qvel; MuJoCo's positions and velocities at that state.
  void ReadState();

  const Robot& robot_;
  PlantOptions options_;
  MujocoModel mj_;
  int n_a_, n_b_, n_w_;
  RobotState state_;
  Vector6d F_;
  RobotVelocity velocity_;
  RobotVelocity set_points_;
  Eigen::VectorXd set_point_;  // set_points_ stacked in actuator order [a; b; wheels]
  const bool implicit_servos_;  // the implicit integrator: the motors are switched step by step (Substep)
  Eigen::VectorXd units_, solved_;  // nu unit vectors of size nv, and M^-1 of them (ReadState)
  Eigen::VectorXd inverse_inertia_;  // (M^-1)_uu per motor at the last state read
  Kinematics kin_;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  bool joint_rate_limited_ = false;
  bool wheel_speed_limited_ = false;
  double torque_limited_s_ = 0.0;
  std::string failure_;
  CounterRng noise_;
};

}  // namespace dasr
