#include "robot/momentum.h"

#include <algorithm>
#include <cassert>

namespace dasr {

Vector6d MomentumFromMap(const Kinematics& kin, const RobotVelocity& velocity) {
  return kin.H0 * velocity.V0 + kin.Ha * velocity.theta_dot_a + kin.Hb * velocity.theta_dot_b +
         kin.Hw * velocity.wheel_speeds;
}

namespace {

// Adds one arm's bodies: velocities propagate outwards, w_NLi = w_NL(i-1) + z_i theta_dot_i and the
// joint point moves with the parent, so v_NCi = v_NJi + w_NLi x (p_NCi - p_NJi).
void AddArm(const Robot& robot, ArmId id, const Kinematics& kin, const RobotVelocity& velocity,
            const Eigen::VectorXd& theta_dot, Vector6d* F, double* largest) {
  const Eigen::Vector3d v0 = velocity.V0.head<3>();
  Eigen::Vector3d w = velocity.V0.tail<3>();
  const ArmParams& arm = robot.arm(id);
  // Velocity of J1, a point fixed in the base.
  Eigen::Vector3d p_prev = kin.p_NC0;
  Eigen::Vector3d v_prev = v0;
  double largest_here = *largest;  // a local: through the pointer, each maximum waits for the last store
  for (int i = 0; i < static_cast<int>(arm.links.size()); ++i) {
    const int body = robot.body_index(id, i);
    const Eigen::Vector3d v_NJ = v_prev + w.cross(kin.p_NJ[body] - p_prev);
    w += kin.z_N[body] * theta_dot[i];
    const Eigen::Vector3d& c = kin.p_NCm[body];
    const Eigen::Vector3d v_NC = v_NJ + w.cross(c - kin.p_NJ[body]);
    const double m = robot.body_mass(body);
    F->head<3>() += m * v_NC;
    F->tail<3>() += kin.R_NL[body] * (robot.body_inertia(body) * (kin.R_NL[body].transpose() * w)) + m * c.cross(v_NC);
    largest_here = std::max(largest_here, m * v_NC.norm());
    p_prev = kin.p_NJ[body];
    v_prev = v_NJ;
  }
  *largest = largest_here;
}

}  // namespace

Vector6d MomentumBodyByBody(const Robot& robot, const Kinematics& kin, const RobotVelocity& velocity,
                            double* largest_body_momentum) {
  Vector6d F = Vector6d::Zero();
  double largest = robot.body_mass(0) * velocity.V0.head<3>().norm();
  const Eigen::Vector3d v0 = velocity.V0.head<3>();
  const Eigen::Vector3d w0 = velocity.V0.tail<3>();
  F.head<3>() += robot.body_mass(0) * v0;
  F.tail<3>() += kin.R_NB * (robot.body_inertia(0) * (kin.R_NB.transpose() * w0)) + robot.body_mass(0) * kin.p_NC0.cross(v0);
  AddArm(robot, ArmId::kMission, kin, velocity, velocity.theta_dot_a, &F, &largest);
  AddArm(robot, ArmId::kBalance, kin, velocity, velocity.theta_dot_b, &F, &largest);
  if (largest_body_momentum != nullptr) *largest_body_momentum = largest;
  for (int k = 0; k < robot.num_wheels(); ++k) {
    const WheelParams& wheel = robot.params().wheels[k];
    F.tail<3>() += wheel.spin_inertia * velocity.wheel_speeds[k] * (kin.R_NB * wheel.axis);
  }
  return F;
}

namespace {

// V0 from the base's share `G` of the momentum (F minus the joints' and wheels' share) about N's
// origin, in N: H0 V0 = G with P = M v0 + w0 x h and L = K w0 + h x v0 + C0 x P (kinematics.cc);
// eliminating v0 = P / M - w0 x d (d = h / M) leaves I_Scm w0 = L_C0 - d x P, L_C0 = L - C0 x P.
// The base twist is returned as its two halves, not a Vector6d assembled from them: the callers read
// the halves, and a vector stored in pieces of 16 and 8 bytes and reloaded across them stalls.
void SolveBaseTwist(const Kinematics& kin, const Eigen::Vector3d& P, const Eigen::Vector3d& L_C0, Eigen::Vector3d* v0,
                    Eigen::Vector3d* w0) {
  const Eigen::Vector3d& d = kin.p_C0Scm_N;
  *w0 = kin.I_Scm_N_inverse * (L_C0 - d.cross(P));
  *v0 = P / kin.mass - w0->cross(d);
}

}  // namespace

Vector6d JointAndWheelMomentum(const Kinematics& kin, const RobotVelocity& velocity) {
  Vector6d G = Vector6d::Zero();
  auto add = [&G](const Matrix6Xd& H, const Eigen::VectorXd& rates) {
    for (Eigen::Index j = 0; j < H.cols(); ++j) G += H.col(j) * rates[j];
  };
  add(kin.Ha, velocity.theta_dot_a);
  add(kin.Hb, velocity.theta_dot_b);
  add(kin.Hw, velocity.wheel_speeds);
  return G;
}

Vector6d BaseVelocity(const Kinematics& kin, const Vector6d& F, const RobotVelocity& velocity) {
  const Vector6d G = F - JointAndWheelMomentum(kin, velocity);
  const Eigen::Vector3d P = G.head<3>();
  Eigen::Vector3d v0, w0;
  SolveBaseTwist(kin, P, G.tail<3>() - kin.p_NC0.cross(P), &v0, &w0);
  Vector6d V0;
  V0 << v0, w0;
  return V0;
}

Vector6d BaseVelocityAtBasePose(const Kinematics& kin_B, const Vector6d& joints_B, const Eigen::Matrix3d& R_NB,
                                const Eigen::Vector3d& p_NC0, const Vector6d& F) {
  assert(kin_B.p_NC0.isZero() && kin_B.R_NB.isIdentity());
  const Eigen::Vector3d P_B = R_NB.transpose() * F.head<3>() - joints_B.head<3>();
  const Eigen::Vector3d L_B = R_NB.transpose() * (F.tail<3>() - p_NC0.cross(F.head<3>())) - joints_B.tail<3>();
  Eigen::Vector3d v0_B, w0_B;
  SolveBaseTwist(kin_B, P_B, L_B, &v0_B, &w0_B);
  Vector6d V0;
  V0 << R_NB * v0_B, R_NB * w0_B;
  return V0;
}

}  // namespace dasr
