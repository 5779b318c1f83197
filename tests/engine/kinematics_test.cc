// Kinematics and momentum map against computations that share none of their code: the paper's
// printed initial pose, central differences of forward kinematics, and momentum summed body by body.
#include "robot/kinematics.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "math/so3.h"
#include "robot/momentum.h"
#include "robot/robot_file.h"
#include "support/agreement.h"
#include "support/finite_difference.h"
#include "support/random_state.h"

namespace dasr {
namespace {

using testing::Regime;

constexpr double kTolPaperPose = 1e-5;  // REFERENCE.md: theta_a0 reproduces eqs. 32-33 to about 1e-6
constexpr double kTolJacobian = 1e-7;   // relative, central differences with h = 1e-5
constexpr double kFdStep = 1e-5;
constexpr double kDegToRad = std::numbers::pi / 180.0;

double RelativeError(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected) {
  return (actual - expected).norm() / expected.norm();
}

TEST(PaperRobot, InitialEndEffectorPoseMatchesEquations32And33) {
  const Robot robot = DefaultRobot();
  Kinematics kin(robot);
  ComputeKinematics(robot, RobotState::Initial(robot), &kin);
  const Eigen::Vector3d P_e0(0.7864, 0.3012, 0.4807);
  EXPECT_LT((kin.p_NE - P_e0).cwiseAbs().maxCoeff(), kTolPaperPose) << kin.p_NE.transpose();
  // Compare rotations, not angle triples, so that wrapping cannot hide or fake a difference.
  const Eigen::Matrix3d R_paper = RotationFromEuler(Eigen::Vector3d(0.0, -23.75, 179.0) * kDegToRad);
  const double angle = Eigen::AngleAxisd(R_paper.transpose() * kin.R_NE).angle();
  EXPECT_LT(angle, kTolPaperPose) << "rotation between ours and the paper's: " << angle << " rad";
}

TEST(PaperRobot, TotalMassAndSystemCentreOfMass) {
  const Robot robot = DefaultRobot();
  EXPECT_DOUBLE_EQ(robot.total_mass(), 438.0);
  std::mt19937_64 rng(7);
  const RobotState state = testing::RandomState(robot, Regime::kRandom, rng);
  Kinematics kin(robot);
  ComputeKinematics(robot, state, &kin);
  // H0's linear block is M [I, -[r_0g]x] with r_0g from C0 to the system centre of mass (ERRATA E7).
  const Eigen::Matrix3d expected = -robot.total_mass() * Skew(kin.p_NScm - kin.p_NC0);
  EXPECT_LT((kin.H0.topRightCorner<3, 3>() - expected).norm(), 1e-12 * expected.norm());
}

class KinematicsRegimeTest : public ::testing::TestWithParam<Regime> {};

// Each column k of [J0 Jm] and of H is the end-effector twist / momentum that the unit velocity e_k
// produces; both are recovered by differencing poses along e_k.
TEST_P(KinematicsRegimeTest, JacobiansAndMomentumMapMatchCentralDifferences) {
  const Robot robot = DefaultRobot();
  const int n = robot.num_velocities();
  const int na = robot.num_joints(ArmId::kMission);
  std::mt19937_64 rng(2024 + static_cast<int>(GetParam()));
  testing::Agreement jm("J_m vs central differences (relative)", kTolJacobian);
  testing::Agreement j0("J_0 vs central differences (relative)", kTolJacobian);
  testing::Agreement h("H vs differenced body-by-body momentum (relative)", kTolJacobian);
  for (int trial = 0; trial < 10; ++trial) {
    const RobotState state = testing::RandomState(robot, GetParam(), rng);
    Kinematics kin(robot);
    ComputeKinematics(robot, state, &kin);
    Eigen::MatrixXd J_fd(6, 6 + na), H_fd(6, n), H(6, n);
    H << kin.H0, kin.Ha, kin.Hb, kin.Hw;
    for (int k = 0; k < n; ++k) {
      const RobotVelocity e_k = RobotVelocity::FromStacked(robot, Eigen::VectorXd::Unit(n, k));
      const testing::DifferencedVelocities d = testing::DifferenceVelocities(robot, state, e_k, kFdStep);
      if (k < 6 + na) J_fd.col(k) << d.v_NE, d.w_NE;
      H_fd.col(k) = testing::DifferencedMomentum(robot, state, e_k, kFdStep);
    }
    EXPECT_LT(jm(RelativeError(kin.Jm, J_fd.rightCols(na))), kTolJacobian)
        << "trial " << trial << "\nours\n" << kin.Jm << "\ndifferenced\n" << J_fd.rightCols(na);
    EXPECT_LT(j0(RelativeError(kin.J0, J_fd.leftCols(6))), kTolJacobian)
        << "trial " << trial << "\nours\n" << kin.J0 << "\ndifferenced\n" << J_fd.leftCols(6);
    EXPECT_LT(h(RelativeError(H, H_fd)), kTolJacobian) << "trial " << trial << "\nours\n" << H << "\ndifferenced\n" << H_fd;
  }
}

TEST_P(KinematicsRegimeTest, MomentumThroughHEqualsMomentumSummedBodyByBody) {
  const Robot robot = DefaultRobot();
  std::mt19937_64 rng(99 + static_cast<int>(GetParam()));
  for (int trial = 0; trial < 20; ++trial) {
    const RobotState state = testing::RandomState(robot, GetParam(), rng);
    const RobotVelocity velocity = testing::RandomVelocity(robot, rng);
    Kinematics kin(robot);
    ComputeKinematics(robot, state, &kin);
    const Vector6d via_H = MomentumFromMap(kin, velocity);
    const Vector6d summed = MomentumBodyByBody(robot, kin, velocity);
    EXPECT_LT((via_H - summed).norm(), 1e-12 * summed.norm()) << via_H.transpose() << "\n" << summed.transpose();
  }
}

// eq. (6) inverts eq. (4): the base velocity that it returns reproduces the momentum it was given.
TEST_P(KinematicsRegimeTest, BaseVelocityOfEquation6InvertsEquation4) {
  const Robot robot = DefaultRobot();
  std::mt19937_64 rng(5 + static_cast<int>(GetParam()));
  for (int trial = 0; trial < 20; ++trial) {
    const RobotState state = testing::RandomState(robot, GetParam(), rng);
    RobotVelocity velocity = testing::RandomVelocity(robot, rng);
    Kinematics kin(robot);
    ComputeKinematics(robot, state, &kin);
    const Vector6d F = MomentumBodyByBody(robot, kin, velocity);
    const Vector6d V0_true = velocity.V0;
    velocity.V0.setConstant(1e3);  // must be ignored
    const Vector6d V0 = BaseVelocity(kin, F, velocity);
    EXPECT_LT((V0 - V0_true).norm(), 1e-11 * V0_true.norm()) << V0.transpose() << "\n" << V0_true.transpose();
  }
}

// The plant's RK4 stages solve eq. (6) from kinematics taken with the base at N's origin, unturned,
// and the stage's base pose applied afterwards: the same base velocity as at the posed state.
TEST_P(KinematicsRegimeTest, BaseVelocityFromTheBaseFrameEqualsTheOneAtThePose) {
  const Robot robot = DefaultRobot();
  std::mt19937_64 rng(11 + static_cast<int>(GetParam()));
  for (int trial = 0; trial < 20; ++trial) {
    RobotState state = testing::RandomState(robot, GetParam(), rng);
    state.p_NC0 += Eigen::Vector3d(3.0, -2.0, 1.5) * trial;  // also away from N's origin
    const RobotVelocity velocity = testing::RandomVelocity(robot, rng);
    Kinematics kin(robot), kin_B(robot);
    ComputeKinematics(robot, state, &kin);
    ComputeKinematicsInBaseFrame(robot, state.theta_a, state.theta_b, &kin_B);
    const Vector6d F = MomentumBodyByBody(robot, kin, velocity);
    const Vector6d V0 = BaseVelocityAtBasePose(kin_B, JointAndWheelMomentum(kin_B, velocity),
                                               state.q_NB.normalized().toRotationMatrix(), state.p_NC0, F);
    EXPECT_LT((V0 - velocity.V0).norm(), 1e-11 * velocity.V0.norm()) << V0.transpose() << "\n" << velocity.V0.transpose();
    EXPECT_LT((V0 - BaseVelocity(kin, F, velocity)).norm(), 1e-11 * velocity.V0.norm());
  }
}

// MoveToBasePose (turn and shift the base-frame kinematics) against a fresh sweep at the pose: every
// field the planner, the plant and the metrics read, to round-off relative to its own size (the
// per-body poses it does not move).
TEST_P(KinematicsRegimeTest, MovingTheBaseFrameKinematicsToThePoseEqualsComputingThemThere) {
  const Robot robot = DefaultRobot();
  std::mt19937_64 rng(23 + static_cast<int>(GetParam()));
  for (int trial = 0; trial < 20; ++trial) {
    RobotState state = testing::RandomState(robot, GetParam(), rng);
    state.p_NC0 += Eigen::Vector3d(3.0, -2.0, 1.5) * trial;
    Kinematics expected(robot), kin_B(robot), moved(robot);
    ComputeKinematics(robot, state, &expected);
    ComputeKinematicsInBaseFrame(robot, state.theta_a, state.theta_b, &kin_B);
    MoveToBasePose(robot, kin_B, state.q_NB.normalized().toRotationMatrix(), state.p_NC0, &moved);
    auto near = [](const auto& a, const auto& b, const char* what) {
      EXPECT_LT((a - b).norm(), 1e-13 * (1.0 + b.norm())) << what << "\n" << a << "\n" << b;
    };
    for (int b = 0; b < robot.num_bodies(); ++b) {
      EXPECT_EQ(moved.cos_q[b], kin_B.cos_q[b]);
      EXPECT_EQ(moved.sin_q[b], kin_B.sin_q[b]);
    }
    near(moved.R_NB, expected.R_NB, "R_NB");
    near(moved.p_NC0, expected.p_NC0, "p_NC0");
    near(moved.p_NE, expected.p_NE, "p_NE");
    near(moved.R_NE, expected.R_NE, "R_NE");
    near(moved.p_NScm, expected.p_NScm, "p_NScm");
    near(moved.p_C0Scm_N, expected.p_C0Scm_N, "p_C0Scm_N");
    EXPECT_EQ(moved.mass, expected.mass);
    near(moved.h_C0_N, expected.h_C0_N, "h_C0_N");
    near(moved.I_SC0_N, expected.I_SC0_N, "I_SC0_N");
    near(moved.J0, expected.J0, "J0");
    near(moved.Jm, expected.Jm, "Jm");
    near(moved.H0, expected.H0, "H0");
    near(moved.Ha, expected.Ha, "Ha");
    near(moved.Hb, expected.Hb, "Hb");
    near(moved.Hw, expected.Hw, "Hw");
    near(moved.I_Scm_N, expected.I_Scm_N, "I_Scm_N");
    near(moved.I_Scm_N_inverse, expected.I_Scm_N_inverse, "I_Scm_N_inverse");
  }
}

// The angle-addition overload (the plant's RK4 stages inside a period) against a sweep at theta + delta,
// for the deltas of a control period (Taylor branch) and larger ones (sincos branch).
TEST_P(KinematicsRegimeTest, BaseFrameKinematicsByAngleAdditionEqualTheSweepAtTheSummedAngles) {
  const Robot robot = DefaultRobot();
  std::mt19937_64 rng(31 + static_cast<int>(GetParam()));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double scale : {1e-6, 5e-4, 1e-2, 0.3}) {
    const RobotState state = testing::RandomState(robot, GetParam(), rng);
    Eigen::VectorXd delta_a(state.theta_a.size()), delta_b(state.theta_b.size());
    for (Eigen::Index i = 0; i < delta_a.size(); ++i) delta_a[i] = scale * unit(rng);
    for (Eigen::Index i = 0; i < delta_b.size(); ++i) delta_b[i] = scale * unit(rng);
    Kinematics start(robot), added(robot), expected(robot);
    ComputeKinematics(robot, state, &start);
    ComputeKinematicsInBaseFrame(robot, start, delta_a, delta_b, &added);
    ComputeKinematicsInBaseFrame(robot, state.theta_a + delta_a, state.theta_b + delta_b, &expected);
    for (int b = 0; b < robot.num_bodies(); ++b) {
      EXPECT_NEAR(added.cos_q[b], expected.cos_q[b], 1e-15) << scale << " body " << b;
      EXPECT_NEAR(added.sin_q[b], expected.sin_q[b], 1e-15) << scale << " body " << b;
      EXPECT_LT((added.R_NL[b] - expected.R_NL[b]).norm(), 1e-14) << scale << " body " << b;
      EXPECT_LT((added.p_NCm[b] - expected.p_NCm[b]).norm(), 1e-14) << scale << " body " << b;
    }
    EXPECT_LT((added.Ha - expected.Ha).norm(), 1e-12 * expected.Ha.norm()) << scale;
    EXPECT_LT((added.Hb - expected.Hb).norm(), 1e-12 * expected.Hb.norm()) << scale;
    EXPECT_LT((added.I_Scm_N - expected.I_Scm_N).norm(), 1e-13 * expected.I_Scm_N.norm()) << scale;
  }
}

INSTANTIATE_TEST_SUITE_P(Regimes, KinematicsRegimeTest,
                         ::testing::Values(Regime::kZero, Regime::kNearSingular, Regime::kRandom),
                         [](const ::testing::TestParamInfo<Regime>& info) {
                           switch (info.param) {
                             case Regime::kZero: return std::string("Zero");
                             case Regime::kNearSingular: return std::string("NearSingular");
                             default: return std::string("Random");
                           }
                         });

// The coordinate-axis shortcut of TurnAboutOwnAxis against Eigen's angle-axis matrix, and any other
// axis (a negative or oblique one) through Rodrigues' matrix.
TEST(Kinematics, TurningAFrameAboutItsOwnAxisMatchesTheAngleAxisRotation) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-4.0, 4.0);
  const Eigen::Matrix3d R = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d::UnitX().eval(), Eigen::Vector3d::UnitY().eval(),
                                      Eigen::Vector3d::UnitZ().eval(), (-Eigen::Vector3d::UnitY()).eval(),
                                      Eigen::Vector3d(1.0, 2.0, -2.0).normalized()}) {
    for (int i = 0; i < 10; ++i) {
      const double a = angle(rng);
      const Eigen::Matrix3d expected = R * Eigen::AngleAxisd(a, axis).toRotationMatrix();
      Eigen::Matrix3d turned;
      TurnAboutOwnAxis(R, axis, std::cos(a), std::sin(a), &turned);
      EXPECT_LT((turned - expected).norm(), 2e-15) << axis.transpose() << " " << a;
    }
  }
}

TEST(Kinematics, WristSingularityAtTheta5Zero) {
  // REFERENCE.md: the Z-Y-Z wrist is singular when theta5 = 0 (axes 4 and 6 line up).
  const Robot robot = DefaultRobot();
  RobotState state = RobotState::Initial(robot);
  state.theta_a[4] = 0.0;
  Kinematics kin(robot);
  ComputeKinematics(robot, state, &kin);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(kin.Jm);
  EXPECT_LT(svd.singularValues().minCoeff(), 1e-12);
  state.theta_a[4] = 0.5;
  ComputeKinematics(robot, state, &kin);
  EXPECT_GT(Eigen::JacobiSVD<Eigen::MatrixXd>(kin.Jm).singularValues().minCoeff(), 1e-2);
}

}  // namespace
}  // namespace dasr
