#include "support/finite_difference.h"

#include "math/so3.h"
#include "robot/kinematics.h"

namespace dasr::testing {

RobotState Advance(const RobotState& state, const RobotVelocity& velocity, double t) {
  RobotState out = state;
  out.p_NC0 += t * velocity.V0.head<3>();
  const Eigen::Vector3d w = velocity.V0.tail<3>();
  if (w.norm() > 0.0) out.q_NB = Eigen::Quaterniond(Eigen::AngleAxisd(t * w.norm(), w.normalized())) * state.q_NB;
  out.theta_a += t * velocity.theta_dot_a;
  out.theta_b += t * velocity.theta_dot_b;
  return out;
}

DifferencedVelocities DifferenceVelocities(const Robot& robot, const RobotState& state,
                                           const RobotVelocity& velocity, double h) {
  Kinematics plus(robot), minus(robot), here(robot);
  ComputeKinematics(robot, Advance(state, velocity, h), &plus);
  ComputeKinematics(robot, Advance(state, velocity, -h), &minus);
  ComputeKinematics(robot, state, &here);
  auto omega = [h](const Eigen::Matrix3d& Rp, const Eigen::Matrix3d& Rm, const Eigen::Matrix3d& R) {
    return Vee((Rp - Rm) / (2.0 * h) * R.transpose());
  };
  DifferencedVelocities out;
  for (int b = 0; b < robot.num_bodies(); ++b) {
    out.v_NCm.push_back((plus.p_NCm[b] - minus.p_NCm[b]) / (2.0 * h));
    out.w.push_back(omega(plus.R_NL[b], minus.R_NL[b], here.R_NL[b]));
  }
  out.v_NE = (plus.p_NE - minus.p_NE) / (2.0 * h);
  out.w_NE = omega(plus.R_NE, minus.R_NE, here.R_NE);
  return out;
}

Vector6d DifferencedMomentum(const Robot& robot, const RobotState& state, const RobotVelocity& velocity, double h) {
  const DifferencedVelocities d = DifferenceVelocities(robot, state, velocity, h);
  Kinematics kin(robot);
  ComputeKinematics(robot, state, &kin);
  Vector6d F = Vector6d::Zero();
  for (int b = 0; b < robot.num_bodies(); ++b) {
    const double m = robot.body_mass(b);
    const Eigen::Matrix3d I_N = kin.R_NL[b] * robot.body_inertia(b) * kin.R_NL[b].transpose();
    F.head<3>() += m * d.v_NCm[b];
    F.tail<3>() += I_N * d.w[b] + m * kin.p_NCm[b].cross(d.v_NCm[b]);
  }
  for (int k = 0; k < robot.num_wheels(); ++k) {
    const WheelParams& wheel = robot.params().wheels[k];
    F.tail<3>() += wheel.spin_inertia * velocity.wheel_speeds[k] * (kin.R_NB * wheel.axis);
  }
  return F;
}

}  // namespace dasr::testing
