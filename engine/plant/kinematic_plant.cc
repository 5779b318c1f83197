#include "plant/kinematic_plant.h"

#include <cmath>
#include <limits>

#include "common/input_error.h"
#include "robot/momentum.h"

namespace dasr {

KinematicPlant::KinematicPlant(const Robot& robot, PlantOptions options, const RobotState& initial, const Vector6d& F0)
    : robot_(robot),
      options_(std::move(options)),
      state_(initial),
      stage_(initial),
      period_start_(initial),
      F_(F0),
      velocity_(RobotVelocity::Zero(robot)),
      kin_(robot),
      joints_kin_{Kinematics(robot), Kinematics(robot)},
      velocity_B_(RobotVelocity::Zero(robot)),
      joints_offset_{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()},
      delta_a_(initial.theta_a.size()),
      delta_b_(initial.theta_b.size()),
      noise_(options_.noise_seed, "plant.noise") {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError("plant: " + why);
  state_.q_NB.normalize();
  ComputeKinematics(robot_, state_, &kin_);
  for (std::vector<Eigen::Vector3d>* v : {&kin_.p_NCm, &kin_.p_NJ, &kin_.z_N}) {
    for (Eigen::Vector3d& x : *v) x.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  for (Eigen::Matrix3d& R : kin_.R_NL) R.setConstant(std::numeric_limits<double>::quiet_NaN());
  ComputeKinematicsInBaseFrame(robot_, state_.theta_a, state_.theta_b, &joints_kin_[end_slot_]);
  UpdateBaseVelocity();
}

void KinematicPlant::UpdateBaseVelocity() {
  velocity_.V0 = BaseVelocity(kin_, F_, velocity_);
  velocity_B_.V0 << kin_.R_NB.transpose() * velocity_.V0.head<3>(), kin_.R_NB.transpose() * velocity_.V0.tail<3>();
  velocity_B_.theta_dot_a = velocity_.theta_dot_a;  // same sizes: no allocation
  velocity_B_.theta_dot_b = velocity_.theta_dot_b;
  velocity_B_.wheel_speeds = velocity_.wheel_speeds;
}

namespace {

// The joints' cos and sin are computed afresh at the end of every this many periods (KinematicPlant::JointsAt).
constexpr std::int64_t kFreshTrigPeriods = 16;

}  // namespace

int KinematicPlant::JointsAt(double t_offset) {
  for (int i = 0; i < 2; ++i) {
    if (joints_offset_[i] == t_offset) return i;
  }
  const int slot = joints_oldest_;
  joints_oldest_ = 1 - slot;
  joints_offset_[slot] = t_offset;
  // The end of every kFreshTrigPeriods-th period directly, so that the angle additions' rounding
  // carries over at most that many periods.
  if (t_offset == period_length_ && steps_ % kFreshTrigPeriods == kFreshTrigPeriods - 1) {
    SetJoints(t_offset, &stage_);
    ComputeKinematicsInBaseFrame(robot_, stage_.theta_a, stage_.theta_b, &joints_kin_[slot]);
  } else {
    delta_a_ = t_offset * velocity_.theta_dot_a;
    delta_b_ = t_offset * velocity_.theta_dot_b;
    ComputeKinematicsInBaseFrame(robot_, kin_, delta_a_, delta_b_, &joints_kin_[slot]);
  }
  joints_momentum_[slot] = JointAndWheelMomentum(joints_kin_[slot], velocity_);  // the rates hold for the period
  return slot;
}

void KinematicPlant::SetJoints(double t_offset, RobotState* state) const {
  state->theta_a = period_start_.theta_a + t_offset * velocity_.theta_dot_a;
  state->theta_b = period_start_.theta_b + t_offset * velocity_.theta_dot_b;
}

KinematicPlant::Derivative KinematicPlant::Evaluate(double t_offset, const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                  const Vector6d& F, const Vector6d& wrench, bool reuse_current) {
  // eq. (6), the plant's own robot
  Vector6d V0;
  if (reuse_current) {
    V0 = BaseVelocity(kin_, F, velocity_);
  } else {
    const int slot = JointsAt(t_offset);
    V0 = BaseVelocityAtBasePose(joints_kin_[slot], joints_momentum_[slot], q.toRotationMatrix(), p, F);
  }
  Derivative d;
  d.p_dot = V0.head<3>();
  const Eigen::Vector3d w = V0.tail<3>();  // in N: q_dot = 1/2 [0, w] (x) q
  d.q_dot = 0.5 * (Eigen::Quaterniond(0.0, w.x(), w.y(), w.z()) * q).coeffs();
  d.F_dot.head<3>() = wrench.head<3>();
  d.F_dot.tail<3>() = wrench.tail<3>() + p.cross(wrench.head<3>());  // torque about N's origin
  return d;
}

void KinematicPlant::Integrate(double t0, double t1, double t_period_start) {
  const double h = t1 - t0;
  const Vector6d wrench = DisturbanceWrenchAt(options_.disturbances, 0.5 * (t0 + t1));
  const Eigen::Vector3d p = state_.p_NC0;
  const Eigen::Quaterniond q = state_.q_NB;
  const Vector6d F = F_;
  auto advance = [&q](const Eigen::Vector4d& dq, double dt) {
    Eigen::Quaterniond out;
    out.coeffs() = q.coeffs() + dt * dq;
    return out.normalized();
  };
  const double s0 = t0 - t_period_start;
  const Derivative k1 = Evaluate(s0, p, q, F, wrench, /*reuse_current=*/t0 == t_period_start);
  const Derivative k2 = Evaluate(s0 + h / 2, p + h / 2 * k1.p_dot, advance(k1.q_dot, h / 2), F + h / 2 * k1.F_dot,
                                 wrench, false);
  const Derivative k3 = Evaluate(s0 + h / 2, p + h / 2 * k2.p_dot, advance(k2.q_dot, h / 2), F + h / 2 * k2.F_dot,
                                 wrench, false);
  const Derivative k4 = Evaluate(s0 + h, p + h * k3.p_dot, advance(k3.q_dot, h), F + h * k3.F_dot, wrench, false);
  state_.p_NC0 = p + h / 6 * (k1.p_dot + 2 * k2.p_dot + 2 * k3.p_dot + k4.p_dot);
  state_.q_NB = advance(k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot, h / 6);
  F_ = F + h / 6 * (k1.F_dot + 2 * k2.F_dot + 2 * k3.F_dot + k4.F_dot);
  SetJoints(t1 - t_period_start, &state_);
}

void KinematicPlant::Step(const Eigen::VectorXd& theta_dot_a, const Eigen::VectorXd& theta_dot_b,
                 const Eigen::VectorXd& wheel_speeds, double h) {
  const ShapedRates shaped = ShapeRates(options_, theta_dot_a, theta_dot_b, wheel_speeds, h, &velocity_);
  joint_rate_limited_ = shaped.joint_rate_limited;
  wheel_speed_limited_ = shaped.wheel_speed_limited;

  period_start_ = state_;  // kin_ is at this state
  joints_offset_[0] = joints_offset_[1] = std::numeric_limits<double>::quiet_NaN();  // a new period's joints
  const double t_start = time_;
  const double t_end = static_cast<double>(steps_ + 1) * h;
  period_length_ = t_end - t_start;
  double t = t_start;
  while (t < t_end) {
    const double t_next = NextPulseEdge(options_.disturbances, t, t_end);  // split the period at a pulse's edges
    Integrate(t, t_next, t_start);
    t = t_next;
  }
  ++steps_;
  time_ = t_end;
  // The end state has the last stage's joint angles (one SetJoints for both): its kinematics are that
  // stage's, moved to the base pose.
  end_slot_ = JointsAt(period_length_);
  MoveToBasePose(robot_, joints_kin_[end_slot_], state_.q_NB.normalized().toRotationMatrix(), state_.p_NC0, &kin_);
  UpdateBaseVelocity();
}

void KinematicPlant::Measure(PlantMeasurement* out) const {
  dasr::Measure(options_, noise_, steps_, state_, kin_, velocity_.V0, out);
}

double KinematicPlant::MomentumResidual(double* largest_body_momentum) const {
  // In B about C0, then to N: P = R_NB P_B, L = R_NB L_B + p_NC0 x P.
  const Vector6d F_B = MomentumBodyByBody(robot_, joints_kin_[end_slot_], velocity_B_, largest_body_momentum);
  Vector6d F;
  F.head<3>() = kin_.R_NB * F_B.head<3>();
  F.tail<3>() = kin_.R_NB * F_B.tail<3>() + kin_.p_NC0.cross(F.head<3>());
  return (F - F_).norm();
}

}  // namespace dasr
