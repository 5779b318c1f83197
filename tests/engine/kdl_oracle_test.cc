// J_m against Orocos KDL's chain Jacobian of the mission arm (tests/support/kdl_chain.cc).
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <random>

#include "robot/kinematics.h"
#include "robot/robot_file.h"
#include "support/agreement.h"
#include "support/kdl_chain.h"
#include "support/random_state.h"

namespace dasr {
namespace {

constexpr double kTolJacobian = 1e-12;

class KdlOracleTest : public ::testing::TestWithParam<testing::Regime> {};

TEST_P(KdlOracleTest, MissionArmJacobianAndPoseAgree) {
  const Robot robot = DefaultRobot();
  const int na = robot.num_joints(ArmId::kMission);
  std::mt19937_64 rng(11 + static_cast<int>(GetParam()));
  testing::Agreement jac("J_m vs KDL ChainJntToJacSolver (abs)", kTolJacobian);
  testing::Agreement pose("end-effector pose vs KDL ChainFkSolverPos (abs)", kTolJacobian);
  for (int trial = 0; trial < 20; ++trial) {
    const RobotState state = testing::RandomState(robot, GetParam(), rng);
    Kinematics kin(robot);
    ComputeKinematics(robot, state, &kin);

    const KDL::Chain chain = testing::MissionArmChain(robot, state);
    ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), na);
    KDL::JntArray q(na);
    for (int i = 0; i < na; ++i) q(i) = state.theta_a[i];
    KDL::Jacobian kdl_jac(na);
    ASSERT_GE(KDL::ChainJntToJacSolver(chain).JntToJac(q, kdl_jac), 0);
    KDL::Frame tip;
    ASSERT_GE(KDL::ChainFkSolverPos_recursive(chain).JntToCart(q, tip), 0);

    EXPECT_LT(jac((kdl_jac.data - kin.Jm).cwiseAbs().maxCoeff()), kTolJacobian) << "KDL\n" << kdl_jac.data << "\nours\n" << kin.Jm;
    for (int r = 0; r < 3; ++r) {
      EXPECT_LT(pose(std::abs(tip.p(r) - kin.p_NE[r])), kTolJacobian);
      for (int c = 0; c < 3; ++c) EXPECT_LT(pose(std::abs(tip.M(r, c) - kin.R_NE(r, c))), kTolJacobian);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Regimes, KdlOracleTest,
                         ::testing::Values(testing::Regime::kZero, testing::Regime::kNearSingular,
                                           testing::Regime::kRandom));

}  // namespace
}  // namespace dasr
