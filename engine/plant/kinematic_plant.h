#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plant/plant.h"

namespace dasr {

/// The paper's kinematic plant: every commanded rate is met. Each Step holds the rates over one
/// control period; the base moves by eq. (6) with the plant's own robot, integrated by RK4 on
/// (p_NC0, q_NB, F) with stage quaternions normalised, joints at theta_k + theta_dot (t - t_k), and
/// the period split where a disturbance starts or ends. Allocation-free after construction. One
/// instance per thread.
class KinematicPlant final : public Plant {
 public:
  KinematicPlant(const Robot& robot, PlantOptions options, const RobotState& initial, const Vector6d& F0);

  /// Applies limits and lag to the commanded rates and advances by `h` seconds.
  void Step(const Eigen::VectorXd& theta_dot_a, const Eigen::VectorXd& theta_dot_b,
            const Eigen::VectorXd& wheel_speeds, double h) override;
  /// Fills `out` with the measurement at the current time (noise drawn by step count).
  void Measure(PlantMeasurement* out) const override;

  double time() const override { return time_; }
  std::int64_t steps() const { return steps_; }
  const RobotState& state() const override { return state_; }
  /// Momentum [P; L about N's origin]: the initial one plus every impulse applied so far.
  const Vector6d& momentum() const override { return F_; }
  /// Kinematics at the current state (plant robot): the momentum map, J0, Jm, the end-effector pose
  /// and the centres of mass. Its per-body poses are not kept (NaN): ComputeKinematics at state()
  /// gives them.
  const Kinematics& kinematics() const override { return kin_; }
  /// The rates applied over the last period, with the base twist now (eq. 6).
  const RobotVelocity& velocity() const override { return velocity_; }
  /// |momentum summed body by body from the motion now - momentum()| [N s, N m s]: the sum over the
  /// bodies' poses in B (the end state's own sweep, independent of the moved map kinematics() holds),
  /// turned to N.
  /// `largest_body_momentum`, if given, receives max_i |m_i v_i| now.
  double MomentumResidual(double* largest_body_momentum = nullptr) const override;
  /// Whether the last step's rates hit the joint-rate or wheel-speed limit.
  bool joint_rate_limited() const override { return joint_rate_limited_; }
  bool wheel_speed_limited() const override { return wheel_speed_limited_; }

 private:
  struct Derivative {
    Eigen::Vector3d p_dot;
    Eigen::Vector4d q_dot;  // (x, y, z, w) of q_NB
    Vector6d F_dot;
  };
  Derivative Evaluate(double t_offset, const Eigen::Vector3d& p, const Eigen::Quaterniond& q, const Vector6d& F,
                      const Vector6d& wrench, bool reuse_current);
  // Kinematics with the base at N's origin, unturned, and the joints `t_offset` [s] into the period:
  // one of two slots, computed only when neither holds that offset (RK4's two mid stages share one,
  // and the last stage's serves the next split's first and the end state). Inside the period the
  // joints' cos and sin come by angle addition from kin_'s (the period's start), and so at its end,
  // except every 16th period's end, where they are computed afresh, so that rounding carries over at
  // most 16 periods (a few ulp). Returns the slot, whose joints_momentum_ is filled with it.
  int JointsAt(double t_offset);
  // Sets `state`'s joints `t_offset` [s] into the period, at the held rates.
  void SetJoints(double t_offset, RobotState* state) const;
  void Integrate(double t0, double t1, double t_period_start);
  void UpdateBaseVelocity();

  const Robot& robot_;
  PlantOptions options_;
  RobotState state_;
  RobotState stage_;       // scratch for RK4 stages
  RobotState period_start_;
  Vector6d F_;
  RobotVelocity velocity_;
  Kinematics kin_;         // at state_, per-body poses NaN (MoveToBasePose does not move them)
  Kinematics joints_kin_[2];
  int end_slot_ = 0;       // the joints_kin_ of state_'s joints
  RobotVelocity velocity_B_;  // velocity_ with V0 in B
  Vector6d joints_momentum_[2];  // JointAndWheelMomentum of joints_kin_, in B about C0
  double joints_offset_[2];
  int joints_oldest_ = 0;
  double period_length_ = 0.0;            // [s]
  Eigen::VectorXd delta_a_, delta_b_;     // joint angle increments [rad], scratch for JointsAt
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  bool joint_rate_limited_ = false;
  bool wheel_speed_limited_ = false;
  CounterRng noise_;
};

}  // namespace dasr
