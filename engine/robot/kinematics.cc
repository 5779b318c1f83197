#include "robot/kinematics.h"

#include <cassert>
#include <cmath>

#include "math/so3.h"

namespace dasr {

Kinematics::Kinematics(const Robot& robot)
    : R_NL(robot.num_bodies()),
      p_NCm(robot.num_bodies()),
      p_NJ(robot.num_bodies()),
      z_N(robot.num_bodies(), Eigen::Vector3d::Zero()),
      cos_q(robot.num_bodies(), 1.0),
      sin_q(robot.num_bodies(), 0.0),
      Jm(6, robot.num_joints(ArmId::kMission)),
      Ha(6, robot.num_joints(ArmId::kMission)),
      Hb(6, robot.num_joints(ArmId::kBalance)),
      Hw(6, robot.num_wheels()) {}

namespace {

// Poses of one arm's links: R_NLi = R_NL(i-1) Rot(u_i, theta_i), p_NCi = p_NJi + R_NLi a_i,
// p_NJ(i+1) = p_NCi + R_NLi b_i (REFERENCE.md, Geometry). Returns the point after the last b.
// in_B: kin->R_NB is the identity, and the turn by it is skipped.
// The joint angles' cos and sin are kin->cos_q, sin_q.
Eigen::Vector3d ArmPoses(const Robot& robot, ArmId id, bool in_B, Kinematics* kin) {
  const ArmParams& arm = robot.arm(id);
  const Eigen::Matrix3d R_NM = in_B ? robot.R_BM(id) : Eigen::Matrix3d(kin->R_NB * robot.R_BM(id));
  const Eigen::Matrix3d* R_parent = &R_NM;  // each link's frame is written once, in place, and read from there
  Eigen::Vector3d p_NJ = kin->p_NC0 + R_NM * arm.b0;
  for (int i = 0; i < static_cast<int>(arm.links.size()); ++i) {
    const LinkParams& link = arm.links[i];
    const int body = robot.body_index(id, i);
    Eigen::Matrix3d& R_NL = kin->R_NL[body];
    kin->z_N[body] = *R_parent * link.axis;
    kin->p_NJ[body] = p_NJ;
    TurnAboutOwnAxis(*R_parent, link.axis, kin->cos_q[body], kin->sin_q[body], &R_NL);
    kin->p_NCm[body] = p_NJ + R_NL * link.a;
    p_NJ = kin->p_NCm[body] + R_NL * link.b;
    R_parent = &R_NL;
  }
  return p_NJ;
}

// cos and sin of one arm's joint angles, into kin->cos_q, sin_q.
void SetTrig(const Robot& robot, ArmId id, const Eigen::VectorXd& theta, Kinematics* kin) {
  assert(theta.size() == robot.num_joints(id));
  for (int i = 0; i < robot.num_joints(id); ++i) {
    const int body = robot.body_index(id, i);
    const double angle = theta[i];  // a local: the compiler joins cos and sin into one sincos
    kin->cos_q[body] = std::cos(angle);
    kin->sin_q[body] = std::sin(angle);
  }
}

// cos and sin of one arm's joint angles theta + delta from start's cos and sin of theta:
// cos(theta + d) = cos theta cos d - sin theta sin d, sin(theta + d) = sin theta cos d + cos theta sin d.
void SetTrigByAngleAddition(const Robot& robot, ArmId id, const Kinematics& start, const Eigen::VectorXd& delta,
                            Kinematics* kin) {
  assert(delta.size() == robot.num_joints(id));
  for (int i = 0; i < robot.num_joints(id); ++i) {
    const int body = robot.body_index(id, i);
    const double d = delta[i], d2 = d * d;
    double cos_d, sin_d;
    if (std::abs(d) <= 1e-2) {  // next terms d^9 / 9! and d^10 / 10!: below 1e-22 relative
      // Horner's form with the reciprocals folded at compile time: multiplications, no divisions.
      sin_d = d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
      cos_d = 1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
    } else {
      cos_d = std::cos(d);
      sin_d = std::sin(d);
    }
    const double c = start.cos_q[body], s = start.sin_q[body];
    kin->cos_q[body] = c * cos_d - s * sin_d;
    kin->sin_q[body] = s * cos_d + c * sin_d;
  }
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
// P = z_j x (h - m q) and L about C0 = K z_j - h x (z_j x q) (Sweep moves L to N's origin).
// Returns the whole arm's composite.
Composite ArmMomentumColumns(const Robot& robot, ArmId id, Kinematics* kin, Matrix6Xd* H) {
  Composite subtree;
  const Eigen::Vector3d& p0 = kin->p_NC0;
  for (int j = robot.num_joints(id) - 1; j >= 0; --j) {
    const int body = robot.body_index(id, j);
    const Eigen::Matrix3d& R_NL = kin->R_NL[body];
    subtree.Add(robot.body_mass(body), R_NL * robot.body_inertia(body) * R_NL.transpose(), kin->p_NCm[body] - p0);
    const Eigen::Vector3d& z = kin->z_N[body];
    const Eigen::Vector3d q = kin->p_NJ[body] - p0;
    const Eigen::Vector3d P = z.cross(subtree.h - subtree.m * q);
    H->col(j).head<3>() = P;
    H->col(j).tail<3>() = subtree.K * z - subtree.h.cross(z.cross(q));
  }
  return subtree;
}

// eq. (1): J0 carries the base twist to the end effector (from kin's p_NE, p_NC0), and Jm column j =
// [z_j x (p_E - p_Jj); z_j] from the poses of `poses` (kin itself, or the base-frame sweep it was
// moved from), turned by *R_NB unless that is null.
void SetJacobians(const Robot& robot, const Kinematics& poses, const Eigen::Matrix3d* R_NB, Kinematics* kin) {
  kin->J0.setIdentity();
  kin->J0.topRightCorner<3, 3>() = -Skew(kin->p_NE - kin->p_NC0);
  for (int j = 0; j < robot.num_joints(ArmId::kMission); ++j) {
    const int body = robot.body_index(ArmId::kMission, j);
    const Eigen::Vector3d& z = poses.z_N[body];
    const Eigen::Vector3d v = z.cross(poses.p_NE - poses.p_NJ[body]);
    if (R_NB == nullptr) {
      kin->Jm.col(j) << v, z;
    } else {
      kin->Jm.col(j) << *R_NB * v, *R_NB * z;
    }
  }
}

// The centre of mass C0 + h / M from the system's composite (kin->mass, h_C0_N, I_SC0_N), and the
// inertia about it (parallel axes): I_Scm = K - M [d]x^T [d]x, d = h / M.
void SetCentreOfMassTerms(Kinematics* kin) {
  const double m = kin->mass;
  kin->p_C0Scm_N = kin->h_C0_N / m;
  kin->p_NScm = kin->p_NC0 + kin->p_C0Scm_N;
  const Eigen::Vector3d& d = kin->p_C0Scm_N;
  kin->I_Scm_N = kin->I_SC0_N + m * (d * d.transpose());
  kin->I_Scm_N.diagonal().array() -= m * d.squaredNorm();
  kin->I_Scm_N_inverse = kin->I_Scm_N.inverse();  // closed form (cofactors) for 3x3
}

// H0 of eq. (4) from the system's composite, eqs. (2)-(5) from the definition of momentum (ERRATA
// E4, E7): a base twist moves every body rigidly (v_b = v0 + w0 x (c_b - C0), w_b = w0), so
// P = M v0 + w0 x h, L about C0 = K w0 + h x v0, and L about N's origin adds C0 x P.
void SetBaseMomentumBlock(Kinematics* kin) {
  const double m = kin->mass;
  const Eigen::Vector3d& h = kin->h_C0_N;
  const Eigen::Vector3d& p0 = kin->p_NC0;
  kin->H0.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  kin->H0.topRightCorner<3, 3>() = -Skew(h);
  kin->H0.bottomLeftCorner<3, 3>() = Skew(h + m * p0);
  kin->H0.bottomRightCorner<3, 3>() = kin->I_SC0_N - Skew(p0) * Skew(h);
}

// The sweep: poses outwards, composites and the joints' and wheels' momentum columns inwards, and
// the centre-of-mass terms; with `all`, also J0, Jm (eq. 1) and H0.
// The joint angles' cos and sin are set (kin->cos_q, sin_q).
void Sweep(const Robot& robot, const Eigen::Matrix3d& R_NB, const Eigen::Vector3d& p_NC0, bool all, Kinematics* kin) {
  assert(kin->Jm.cols() == robot.num_joints(ArmId::kMission));
  kin->R_NB = R_NB;
  kin->p_NC0 = p_NC0;
  kin->R_NL[0] = R_NB;
  kin->p_NCm[0] = p_NC0;
  kin->p_NJ[0] = p_NC0;
  // The plant's sweeps are in B at C0 (R_NB = 1, p_NC0 = 0): there the turns by R_NB and the move of
  // L from C0 to N's origin are identities, skipped.
  const bool in_B = (p_NC0.array() == 0.0).all() && R_NB == Eigen::Matrix3d::Identity();
  kin->p_NE = ArmPoses(robot, ArmId::kMission, in_B, kin);
  kin->R_NE = kin->R_NL[robot.body_index(ArmId::kMission, robot.num_joints(ArmId::kMission) - 1)];
  ArmPoses(robot, ArmId::kBalance, in_B, kin);

  // eqs. (2)-(5) through the composites about C0.
  Composite system;
  system.Add(robot.body_mass(0), in_B ? robot.body_inertia(0) : Eigen::Matrix3d(R_NB * robot.body_inertia(0) * R_NB.transpose()),
             Eigen::Vector3d::Zero());
  system.Add(ArmMomentumColumns(robot, ArmId::kMission, kin, &kin->Ha));
  system.Add(ArmMomentumColumns(robot, ArmId::kBalance, kin, &kin->Hb));
  if (!in_B) {
    for (Matrix6Xd* H : {&kin->Ha, &kin->Hb}) {
      for (Eigen::Index j = 0; j < H->cols(); ++j) H->col(j).tail<3>() += p_NC0.cross(H->col(j).head<3>());
    }
  }
  kin->mass = system.m;
  kin->h_C0_N = system.h;
  kin->I_SC0_N = system.K;
  SetCentreOfMassTerms(kin);
  // Wheels: spin about R_NB u_k adds only angular momentum J_k R_NB u_k (ERRATA G6).
  for (int k = 0; k < robot.num_wheels(); ++k) {
    const WheelParams& wheel = robot.params().wheels[k];
    kin->Hw.col(k).head<3>().setZero();
    kin->Hw.col(k).tail<3>() = wheel.spin_inertia * (R_NB * wheel.axis);
  }
  if (all) {
    SetJacobians(robot, *kin, nullptr, kin);
    SetBaseMomentumBlock(kin);
  }
}

}  // namespace

const Kinematics& ComputeKinematics(const Robot& robot, const RobotState& state, Kinematics* kin) {
  SetTrig(robot, ArmId::kMission, state.theta_a, kin);
  SetTrig(robot, ArmId::kBalance, state.theta_b, kin);
  Sweep(robot, state.q_NB.normalized().toRotationMatrix(), state.p_NC0, /*all=*/true, kin);
  return *kin;
}

const Kinematics& ComputeKinematicsInBaseFrame(const Robot& robot, const Eigen::VectorXd& theta_a,
                                               const Eigen::VectorXd& theta_b, Kinematics* kin) {
  SetTrig(robot, ArmId::kMission, theta_a, kin);
  SetTrig(robot, ArmId::kBalance, theta_b, kin);
  Sweep(robot, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), /*all=*/false, kin);
  return *kin;
}

const Kinematics& ComputeKinematicsInBaseFrame(const Robot& robot, const Kinematics& start,
                                               const Eigen::VectorXd& delta_a, const Eigen::VectorXd& delta_b,
                                               Kinematics* kin) {
  SetTrigByAngleAddition(robot, ArmId::kMission, start, delta_a, kin);
  SetTrigByAngleAddition(robot, ArmId::kBalance, start, delta_b, kin);
  Sweep(robot, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), /*all=*/false, kin);
  return *kin;
}

const Kinematics& MoveToBasePose(const Robot& robot, const Kinematics& kin_B, const Eigen::Matrix3d& R_NB,
                                 const Eigen::Vector3d& p_NC0, Kinematics* kin) {
  assert(kin_B.p_NC0.isZero() && kin_B.R_NB.isIdentity());
  assert(kin->R_NL.size() == kin_B.R_NL.size() && kin->Ha.cols() == kin_B.Ha.cols());
  const Eigen::Matrix3d& R = R_NB;
  kin->R_NB = R;
  kin->p_NC0 = p_NC0;
  kin->cos_q = kin_B.cos_q;  // same sizes: no allocation
  kin->sin_q = kin_B.sin_q;
  kin->p_NE = p_NC0 + R * kin_B.p_NE;
  kin->R_NE = R * kin_B.R_NE;

  // Joint columns: P turns; L about C0 turns, and about N's origin adds C0 x P.
  auto move_columns = [&](const Matrix6Xd& H_B, Matrix6Xd* H) {
    for (Eigen::Index j = 0; j < H_B.cols(); ++j) {
      const Eigen::Vector3d P = R * H_B.col(j).head<3>();
      H->col(j).head<3>() = P;
      H->col(j).tail<3>() = R * H_B.col(j).tail<3>() + p_NC0.cross(P);
    }
  };
  move_columns(kin_B.Ha, &kin->Ha);
  move_columns(kin_B.Hb, &kin->Hb);
  move_columns(kin_B.Hw, &kin->Hw);
  kin->mass = kin_B.mass;
  kin->h_C0_N = R * kin_B.h_C0_N;
  kin->I_SC0_N = R * kin_B.I_SC0_N * R.transpose();
  SetCentreOfMassTerms(kin);
  SetJacobians(robot, kin_B, &R, kin);
  SetBaseMomentumBlock(kin);
  return *kin;
}

}  // namespace dasr
