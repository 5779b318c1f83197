#include "robot/kinematics.h"

#include <cassert>

#include "math/so3.h"

namespace dasr {

Kinematics::Kinematics(const Robot& robot)
    : R_NL(robot.num_bodies()),
      p_NCm(robot.num_bodies()),
      p_NJ(robot.num_bodies()),
      z_N(robot.num_bodies(), Eigen::Vector3d::Zero()),
      I_N(robot.num_bodies()),
      Jm(6, robot.num_joints(ArmId::kMission)),
      Ha(6, robot.num_joints(ArmId::kMission)),
      Hb(6, robot.num_joints(ArmId::kBalance)),
      Hw(6, robot.num_wheels()),
      H0_lu(6) {}

namespace {

// Poses of one arm's links: R_NLi = R_NL(i-1) Rot(u_i, theta_i), p_NCi = p_NJi + R_NLi a_i,
// p_NJ(i+1) = p_NCi + R_NLi b_i (REFERENCE.md, Geometry). Returns the point after the last b.
Eigen::Vector3d ArmPoses(const Robot& robot, ArmId id, const Eigen::VectorXd& theta, Kinematics* kin) {
  const ArmParams& arm = robot.arm(id);
  Eigen::Matrix3d R_NL = kin->R_NB * robot.R_BM(id);
  Eigen::Vector3d p_NJ = kin->p_NC0 + R_NL * arm.b0;
  for (int i = 0; i < static_cast<int>(arm.links.size()); ++i) {
    const LinkParams& link = arm.links[i];
    const int body = robot.body_index(id, i);
    kin->z_N[body] = R_NL * link.axis;
    kin->p_NJ[body] = p_NJ;
    R_NL = R_NL * RotationAboutAxis(link.axis, theta[i]);
    kin->R_NL[body] = R_NL;
    kin->p_NCm[body] = p_NJ + R_NL * link.a;
    p_NJ = kin->p_NCm[body] + R_NL * link.b;
  }
  return p_NJ;
}

// Adds one arm's joint columns to the momentum map: joint j moves every link i >= j of its arm
// with v_i = z_j x (c_i - p_Jj), w_i = z_j; P += m_i v_i, L += I_i^N w_i + m_i c_i x v_i.
void ArmMomentumColumns(const Robot& robot, ArmId id, const Kinematics& kin, Matrix6Xd* H) {
  const int n = robot.num_joints(id);
  H->setZero();
  for (int i = 0; i < n; ++i) {
    const int body = robot.body_index(id, i);
    const double m = robot.body_mass(body);
    const Eigen::Matrix3d& I_N = kin.I_N[body];
    const Eigen::Vector3d& c = kin.p_NCm[body];
    for (int j = 0; j <= i; ++j) {
      const int joint_body = robot.body_index(id, j);
      const Eigen::Vector3d& z = kin.z_N[joint_body];
      const Eigen::Vector3d v = z.cross(c - kin.p_NJ[joint_body]);
      H->col(j).head<3>() += m * v;
      H->col(j).tail<3>() += I_N * z + m * c.cross(v);
    }
  }
}

}  // namespace

const Kinematics& ComputeKinematics(const Robot& robot, const RobotState& state, Kinematics* kin) {
  assert(state.theta_a.size() == robot.num_joints(ArmId::kMission));
  assert(state.theta_b.size() == robot.num_joints(ArmId::kBalance));
  assert(kin->Jm.cols() == robot.num_joints(ArmId::kMission));
  kin->R_NB = state.q_NB.normalized().toRotationMatrix();
  kin->p_NC0 = state.p_NC0;
  kin->R_NL[0] = kin->R_NB;
  kin->p_NCm[0] = state.p_NC0;
  kin->p_NJ[0] = state.p_NC0;

  kin->p_NE = ArmPoses(robot, ArmId::kMission, state.theta_a, kin);
  kin->R_NE = kin->R_NL[robot.body_index(ArmId::kMission, robot.num_joints(ArmId::kMission) - 1)];
  ArmPoses(robot, ArmId::kBalance, state.theta_b, kin);

  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int b = 0; b < robot.num_bodies(); ++b) moment += robot.body_mass(b) * kin->p_NCm[b];
  kin->p_NScm = moment / robot.total_mass();

  // eq. (1): J0 carries the base twist to the end-effector; Jm column j = [z_j x (p_NE - p_NJj); z_j].
  kin->J0.setIdentity();
  kin->J0.topRightCorner<3, 3>() = -Skew(kin->p_NE - kin->p_NC0);
  for (int j = 0; j < robot.num_joints(ArmId::kMission); ++j) {
    const int body = robot.body_index(ArmId::kMission, j);
    kin->Jm.col(j).head<3>() = kin->z_N[body].cross(kin->p_NE - kin->p_NJ[body]);
    kin->Jm.col(j).tail<3>() = kin->z_N[body];
  }

  // eqs. (2)-(5) from the definition of momentum (ERRATA E4, E7): a base twist moves every body
  // rigidly, v_b = v0 + w0 x (c_b - C0), w_b = w0.
  kin->H0.setZero();
  for (int b = 0; b < robot.num_bodies(); ++b) {
    const double m = robot.body_mass(b);
    const Eigen::Vector3d& c = kin->p_NCm[b];
    kin->I_N[b] = kin->R_NL[b] * robot.body_inertia(b) * kin->R_NL[b].transpose();
    const Eigen::Matrix3d& I_N = kin->I_N[b];
    const Eigen::Vector3d r = c - kin->p_NC0;
    kin->H0.topLeftCorner<3, 3>().diagonal().array() += m;
    kin->H0.topRightCorner<3, 3>() -= m * Skew(r);
    kin->H0.bottomLeftCorner<3, 3>() += m * Skew(c);
    // I_N - m [c]x [r]x, with [c]x [r]x = r c^T - (c . r) I.
    kin->H0.bottomRightCorner<3, 3>() += I_N - m * (r * c.transpose());
    kin->H0.bottomRightCorner<3, 3>().diagonal().array() += m * c.dot(r);
  }
  ArmMomentumColumns(robot, ArmId::kMission, *kin, &kin->Ha);
  ArmMomentumColumns(robot, ArmId::kBalance, *kin, &kin->Hb);
  // Wheels: spin about R_NB u_k adds only angular momentum J_k R_NB u_k (ERRATA G6).
  for (int k = 0; k < robot.num_wheels(); ++k) {
    const WheelParams& wheel = robot.params().wheels[k];
    kin->Hw.col(k).head<3>().setZero();
    kin->Hw.col(k).tail<3>() = wheel.spin_inertia * (kin->R_NB * wheel.axis);
  }
  kin->H0_lu.compute(kin->H0);
  return *kin;
}

}  // namespace dasr
