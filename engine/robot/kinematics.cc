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
      Hw(6, robot.num_wheels()) {}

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
    R_NL = TurnAboutOwnAxis(R_NL, link.axis, theta[i]);
    kin->R_NL[body] = R_NL;
    kin->p_NCm[body] = p_NJ + R_NL * link.a;
    p_NJ = kin->p_NCm[body] + R_NL * link.b;
  }
  return p_NJ;
}

// Mass, first moment and rotational inertia of a set of bodies about the base centre of mass C0,
// in N: m = sum m_i, h = sum m_i r_i, K = sum I_i + m_i [r_i]x^T [r_i]x with r_i = c_i - C0.
struct Composite {
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();

  void Add(double body_mass, const Eigen::Matrix3d& I_N, const Eigen::Vector3d& r) {
    m += body_mass;
    h += body_mass * r;
    K += I_N - body_mass * (r * r.transpose());
    K.diagonal().array() += body_mass * r.squaredNorm();
  }
  void Add(const Composite& other) {
    m += other.m;
    h += other.h;
    K += other.K;
  }
};

// One arm's joint columns of the momentum map, from the composites of its subtrees, inwards: joint j
// moves links i >= j with the twist (z_j about J_j), so with q = p_Jj - C0 and the subtree's (m, h, K),
// P = z_j x (h - m q) and L about C0 = K z_j - h x (z_j x q); L about N's origin adds C0 x P.
// Returns the whole arm's composite.
Composite ArmMomentumColumns(const Robot& robot, ArmId id, Kinematics* kin, Matrix6Xd* H) {
  Composite subtree;
  const Eigen::Vector3d& p0 = kin->p_NC0;
  for (int j = robot.num_joints(id) - 1; j >= 0; --j) {
    const int body = robot.body_index(id, j);
    kin->I_N[body] = kin->R_NL[body] * robot.body_inertia(body) * kin->R_NL[body].transpose();
    subtree.Add(robot.body_mass(body), kin->I_N[body], kin->p_NCm[body] - p0);
    const Eigen::Vector3d& z = kin->z_N[body];
    const Eigen::Vector3d q = kin->p_NJ[body] - p0;
    const Eigen::Vector3d P = z.cross(subtree.h - subtree.m * q);
    H->col(j).head<3>() = P;
    H->col(j).tail<3>() = subtree.K * z - subtree.h.cross(z.cross(q)) + p0.cross(P);
  }
  return subtree;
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

  // eq. (1): J0 carries the base twist to the end-effector; Jm column j = [z_j x (p_NE - p_NJj); z_j].
  kin->J0.setIdentity();
  kin->J0.topRightCorner<3, 3>() = -Skew(kin->p_NE - kin->p_NC0);
  for (int j = 0; j < robot.num_joints(ArmId::kMission); ++j) {
    const int body = robot.body_index(ArmId::kMission, j);
    kin->Jm.col(j).head<3>() = kin->z_N[body].cross(kin->p_NE - kin->p_NJ[body]);
    kin->Jm.col(j).tail<3>() = kin->z_N[body];
  }

  // eqs. (2)-(5) from the definition of momentum (ERRATA E4, E7), through the composites about C0.
  // A base twist moves every body rigidly (v_b = v0 + w0 x (c_b - C0), w_b = w0): with the system's
  // (M, h, K), P = M v0 + w0 x h, L about C0 = K w0 + h x v0; L about N's origin adds C0 x P.
  kin->I_N[0] = kin->R_NB * robot.body_inertia(0) * kin->R_NB.transpose();
  Composite system;
  system.Add(robot.body_mass(0), kin->I_N[0], Eigen::Vector3d::Zero());
  system.Add(ArmMomentumColumns(robot, ArmId::kMission, kin, &kin->Ha));
  system.Add(ArmMomentumColumns(robot, ArmId::kBalance, kin, &kin->Hb));
  const Eigen::Vector3d& p0 = kin->p_NC0;
  kin->H0.topLeftCorner<3, 3>() = system.m * Eigen::Matrix3d::Identity();
  kin->H0.topRightCorner<3, 3>() = -Skew(system.h);
  kin->H0.bottomLeftCorner<3, 3>() = Skew(system.h + system.m * p0);
  kin->H0.bottomRightCorner<3, 3>() = system.K - Skew(p0) * Skew(system.h);
  // Wheels: spin about R_NB u_k adds only angular momentum J_k R_NB u_k (ERRATA G6).
  for (int k = 0; k < robot.num_wheels(); ++k) {
    const WheelParams& wheel = robot.params().wheels[k];
    kin->Hw.col(k).head<3>().setZero();
    kin->Hw.col(k).tail<3>() = wheel.spin_inertia * (kin->R_NB * wheel.axis);
  }
  // Centre of mass, and the inertia about it (parallel axes): I_Scm = K - M [d]x^T [d]x, d = h / M.
  kin->mass = system.m;
  kin->p_C0Scm_N = system.h / system.m;
  kin->p_NScm = p0 + kin->p_C0Scm_N;
  const Eigen::Vector3d& d = kin->p_C0Scm_N;
  kin->I_Scm_N = system.K + system.m * (d * d.transpose());
  kin->I_Scm_N.diagonal().array() -= system.m * d.squaredNorm();
  kin->I_Scm_N_inverse = kin->I_Scm_N.inverse();  // closed form (cofactors) for 3x3
  return *kin;
}

}  // namespace dasr
