// The same robot built as a MuJoCo 2.2.2 model from its parameters (engine/plant/mujoco_model.cc):
// centres of mass, the end-effector Jacobian and the momentum map from MuJoCo's mass matrix.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <memory>
#include <random>

#include "plant/mujoco_model.h"
#include "robot/kinematics.h"
#include "robot/robot_file.h"
#include "support/agreement.h"
#include "support/random_state.h"

namespace dasr {
namespace {

constexpr double kTolPosition = 1e-12;     // [m]
constexpr double kTolJacobian = 1e-12;     // absolute, entries are O(1)
constexpr double kTolMomentumMap = 1e-9;   // relative to the largest entry (MuJoCo re-diagonalises inertias)

void SetState(const Robot& robot, const RobotState& state, const mjModel* m, mjData* d) {
  SetMujocoPositions(state, d->qpos);
  const int n_joints = robot.num_joints(ArmId::kMission) + robot.num_joints(ArmId::kBalance);
  for (int k = 0; k < robot.num_wheels(); ++k) d->qpos[7 + n_joints + k] = 0.0;
  mj_forward(m, d);
}

class MujocoOracleTest : public ::testing::TestWithParam<testing::Regime> {};

TEST_P(MujocoOracleTest, CentresOfMassJacobianAndMomentumMapAgree) {
  const Robot robot = DefaultRobot();
  const MujocoModel mj = CompileMujocoModel(MujocoModelXml(robot), "the oracle's model");
  const mjModel* m = mj.model.get();
  mjData* d = mj.data.get();
  const int n = robot.num_velocities();
  ASSERT_EQ(m->nv, n);
  const int na = robot.num_joints(ArmId::kMission);
  const int nb = robot.num_joints(ArmId::kBalance);

  std::mt19937_64 rng(31 + static_cast<int>(GetParam()));
  testing::Agreement com("body centres of mass vs MuJoCo xipos [m]", kTolPosition);
  testing::Agreement jac("end-effector Jacobian vs MuJoCo mj_jacSite (abs)", kTolJacobian);
  testing::Agreement hmap("momentum map vs MuJoCo mass matrix (rel. to max entry)", kTolMomentumMap);
  for (int trial = 0; trial < 10; ++trial) {
    const RobotState state = testing::RandomState(robot, GetParam(), rng);
    SetState(robot, state, m, d);
    Kinematics kin(robot);
    ComputeKinematics(robot, state, &kin);

    // Centres of mass, body by body.
    auto com_of = [&](const std::string& name) {
      const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
      EXPECT_GE(id, 0) << name;
      return Eigen::Vector3d(d->xipos[3 * id], d->xipos[3 * id + 1], d->xipos[3 * id + 2]);
    };
    EXPECT_LT(com((com_of("base") - kin.p_NCm[0]).norm()), kTolPosition);
    for (int i = 0; i < na; ++i) {
      EXPECT_LT(com((com_of("a" + std::to_string(i + 1)) - kin.p_NCm[robot.body_index(ArmId::kMission, i)]).norm()),
                kTolPosition)
          << "mission link " << i + 1;
    }
    for (int i = 0; i < nb; ++i) {
      EXPECT_LT(com((com_of("b" + std::to_string(i + 1)) - kin.p_NCm[robot.body_index(ArmId::kBalance, i)]).norm()),
                kTolPosition)
          << "balance link " << i + 1;
    }

    // MuJoCo's velocity is T^-1 V with T = blkdiag(I, R_NB, I): its free joint turns in B.
    Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
    T.block<3, 3>(3, 3) = kin.R_NB;

    // End-effector Jacobian, [linear; angular] in N, against MuJoCo's site Jacobian.
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, n), jacr(3, n);
    mj_jacSite(m, d, jacp.data(), jacr.data(), mj_name2id(m, mjOBJ_SITE, "ee"));
    Eigen::MatrixXd J_mj(6, n);
    J_mj << jacp, jacr;
    Eigen::MatrixXd J_ours = Eigen::MatrixXd::Zero(6, n);
    J_ours.leftCols(6) = kin.J0;
    J_ours.middleCols(6, na) = kin.Jm;
    const Eigen::MatrixXd J_ours_mj = J_ours * T;
    EXPECT_LT(jac((J_ours_mj - J_mj).cwiseAbs().maxCoeff()), kTolJacobian) << "ours\n" << J_ours_mj << "\nMuJoCo\n" << J_mj;
    const double ee_err = (Eigen::Vector3d(d->site_xpos[0], d->site_xpos[1], d->site_xpos[2]) - kin.p_NE).norm();
    EXPECT_LT(com(ee_err), kTolPosition);

    // Momentum map: the free joint's rows of M qvel are [P in N; L about C0 in B].
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(n, n);
    mj_fullM(m, M.data(), d->qM);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, 6);  // [P; L_C0_B] -> [P; L about N's origin, in N]
    S.topLeftCorner(3, 3).setIdentity();
    S.block<3, 3>(3, 0) << 0, -state.p_NC0.z(), state.p_NC0.y(), state.p_NC0.z(), 0, -state.p_NC0.x(),
        -state.p_NC0.y(), state.p_NC0.x(), 0;
    S.block<3, 3>(3, 3) = kin.R_NB;
    const Eigen::MatrixXd H_mj = S * M.topRows(6) * T.inverse();
    Eigen::MatrixXd H_ours(6, n);
    H_ours << kin.H0, kin.Ha, kin.Hb, kin.Hw;
    const double scale = H_mj.cwiseAbs().maxCoeff();
    EXPECT_LT(hmap((H_ours - H_mj).cwiseAbs().maxCoeff() / scale), kTolMomentumMap)
        << "trial " << trial << "\nours\n" << H_ours << "\nMuJoCo\n" << H_mj;
  }
}

INSTANTIATE_TEST_SUITE_P(Regimes, MujocoOracleTest,
                         ::testing::Values(testing::Regime::kZero, testing::Regime::kNearSingular,
                                           testing::Regime::kRandom));

}  // namespace
}  // namespace dasr
