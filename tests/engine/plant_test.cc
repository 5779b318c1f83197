// The free-floating plant: impulses, conservation and the integrator's order.
#include "plant/kinematic_plant.h"

#include <gtest/gtest.h>

#include "robot/momentum.h"
#include "robot/robot_file.h"

namespace dasr {
namespace {

// Point masses on one line have no inertia about it: H0 is singular, and the plant says so.
TEST(Plant, H0IsSingularForPointMassesOnALineAndNotForThePaperRobot) {
  const Robot paper = DefaultRobot();
  EXPECT_FALSE(KinematicPlant(paper, PlantOptions{}, RobotState::Initial(paper), Vector6d::Zero()).H0_singular());
  RobotParams params;
  params.base_mass = 1.0;
  for (ArmParams* arm : {&params.mission_arm, &params.balance_arm}) {
    arm->b0 = Eigen::Vector3d(0.1, 0.0, 0.0);
    LinkParams link;
    link.mass = 1.0;
    link.a = link.b = Eigen::Vector3d(0.1, 0.0, 0.0);
    arm->links = {link, link};
  }
  params.initial_state.theta_a = params.initial_state.theta_b = Eigen::VectorXd::Zero(2);
  const Robot line(params);
  EXPECT_TRUE(KinematicPlant(line, PlantOptions{}, RobotState::Initial(line), Vector6d::Zero()).H0_singular());
}

TEST(Plant, APulseChangesMomentumByExactlyItsImpulse) {
  const Robot robot = DefaultRobot();
  PlantOptions options;
  Disturbance d;
  d.start = 0.0105;  // not on a period boundary: the plant splits the period there
  d.duration = 0.05;
  d.linear_impulse = Eigen::Vector3d(0.5, 0.25, 0.0);
  d.angular_impulse = Eigen::Vector3d(0.1, 0.0, 0.15);
  options.disturbances.push_back(d);
  const Eigen::VectorXd ra = Eigen::VectorXd::Constant(6, 0.1), rb = Eigen::VectorXd::Constant(3, -0.1),
                        rw = Eigen::VectorXd::Constant(3, 0.2);
  KinematicPlant plant(robot, options, RobotState::Initial(robot), Vector6d::Zero());
  Eigen::Vector3d p_mid = Eigen::Vector3d::Zero();
  Vector6d F_before = Vector6d::Zero();
  for (int k = 0; k < 100; ++k) {
    if (k == 10) F_before = plant.momentum();
    plant.Step(ra, rb, rw, 1e-3);
    if (plant.steps() == 35) p_mid = plant.state().p_NC0;  // t = 35 ms, the pulse's middle
  }
  EXPECT_EQ(F_before, Vector6d::Zero());
  EXPECT_LT((plant.momentum().head<3>() - d.linear_impulse).norm(), 1e-15);
  // About N's origin: dL + p_NC0 x dP, p_NC0 where the base is during the pulse.
  EXPECT_LT((plant.momentum().tail<3>() - (d.angular_impulse + p_mid.cross(d.linear_impulse))).norm(), 1e-5);
  // And the bodies carry it: momentum summed body by body from the motion equals it.
  double largest = 0.0;
  const double residual = plant.MomentumResidual(&largest);
  EXPECT_GT(largest, 0.1);
  EXPECT_LT(residual, 1e-12 * largest);
}

// After many periods (the joints' cos and sin come by angle addition, afresh every 16th period; the
// map is the base-frame sweep moved to the pose) the plant's kinematics equal a fresh sweep at its
// state, and its momentum check, summed in B, equals the body-by-body sum in N at that state.
TEST(Plant, KinematicsAndMomentumCheckAfterManyPeriodsEqualAFreshSweepAtTheState) {
  const Robot robot = DefaultRobot();
  const Eigen::VectorXd ra = (Eigen::VectorXd(6) << 0.3, -0.2, 0.4, 0.5, -0.3, 0.2).finished();
  const Eigen::VectorXd rb = (Eigen::VectorXd(3) << -0.2, 0.3, 0.1).finished(), rw = Eigen::VectorXd::Constant(3, 0.5);
  Vector6d F0;
  F0 << 0.3, -0.1, 0.2, 0.05, 0.1, -0.2;
  KinematicPlant plant(robot, PlantOptions{}, RobotState::Initial(robot), F0);
  for (int k = 0; k < 1000; ++k) {
    plant.Step(ra, rb, rw, 1e-3);
    if (k % 97 != 0 && k != 999) continue;
    Kinematics fresh(robot);
    ComputeKinematics(robot, plant.state(), &fresh);
    const Kinematics& kin = plant.kinematics();
    auto near = [k](const auto& a, const auto& b, const char* what) {
      EXPECT_LT((a - b).norm(), 1e-13 * (1.0 + b.norm())) << what << " after " << k + 1 << " periods";
    };
    near(kin.Jm, fresh.Jm, "Jm");
    near(kin.J0, fresh.J0, "J0");
    near(kin.H0, fresh.H0, "H0");
    near(kin.Ha, fresh.Ha, "Ha");
    near(kin.Hb, fresh.Hb, "Hb");
    near(kin.Hw, fresh.Hw, "Hw");
    near(kin.p_NE, fresh.p_NE, "p_NE");
    near(kin.R_NE, fresh.R_NE, "R_NE");
    near(kin.p_NScm, fresh.p_NScm, "p_NScm");
    double largest = 0.0, largest_N = 0.0;
    const double residual = plant.MomentumResidual(&largest);
    const Vector6d F_N = MomentumBodyByBody(robot, fresh, plant.velocity(), &largest_N);
    EXPECT_NEAR(largest, largest_N, 1e-13 * largest_N);
    EXPECT_LT(residual, 1e-13 * largest_N);
    EXPECT_LT((F_N - plant.momentum()).norm(), 1e-13 * largest_N);
    EXPECT_LT((plant.momentum() - F0).norm(), 1e-15);
  }
  // Per-body poses are not kept in the plant's kinematics (kinematics() says so): NaN, not stale values.
  EXPECT_TRUE(plant.kinematics().p_NCm[1].array().isNaN().all());
  EXPECT_TRUE(plant.kinematics().R_NL[0].array().isNaN().all());
}

TEST(Plant, BasePoseIntegrationIsFourthOrder) {
  const Robot robot = DefaultRobot();
  const Eigen::VectorXd ra = (Eigen::VectorXd(6) << 0.3, -0.2, 0.4, 0.5, -0.3, 0.2).finished();
  const Eigen::VectorXd rb = (Eigen::VectorXd(3) << -0.2, 0.3, 0.1).finished(), rw = Eigen::VectorXd::Constant(3, 0.5);
  auto final_pose = [&](double h) {
    KinematicPlant plant(robot, PlantOptions{}, RobotState::Initial(robot), Vector6d::Zero());
    const int steps = static_cast<int>(std::lround(0.8 / h));
    for (int k = 0; k < steps; ++k) plant.Step(ra, rb, rw, h);
    return plant.state();
  };
  const RobotState reference = final_pose(1e-4);
  auto error = [&](const RobotState& s) {
    return (s.p_NC0 - reference.p_NC0).norm() + s.q_NB.angularDistance(reference.q_NB);
  };
  const double e1 = error(final_pose(0.08)), e2 = error(final_pose(0.04));
  std::printf("measured: RK4 base-pose error %.3e at h = 0.08 s, %.3e at 0.04 s, ratio %.2f\n", e1, e2, e1 / e2);
  EXPECT_GT(e1 / e2, 12.0);  // 2^4 = 16 for a fourth-order method
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(Plant, LimitsAndLagShapeTheAppliedRates) {
  const Robot robot = DefaultRobot();
  PlantOptions options;
  options.joint_rate_limit = 0.5;
  options.wheel_speed_limit = 1.0;
  options.actuator_time_constant = 0.1;
  KinematicPlant plant(robot, options, RobotState::Initial(robot), Vector6d::Zero());
  const Eigen::VectorXd ra = Eigen::VectorXd::Constant(6, 2.0), rb = Eigen::VectorXd::Constant(3, 0.2),
                        rw = Eigen::VectorXd::Constant(3, -5.0);
  plant.Step(ra, rb, rw, 0.01);
  EXPECT_NEAR(plant.velocity().theta_dot_b[0], 0.2 * (1 - std::exp(-0.1)), 1e-15);  // lag, below the limit
  for (int k = 0; k < 200; ++k) plant.Step(ra, rb, rw, 0.01);
  EXPECT_DOUBLE_EQ(plant.velocity().theta_dot_a.maxCoeff(), 0.5);
  EXPECT_DOUBLE_EQ(plant.velocity().wheel_speeds.minCoeff(), -1.0);
  EXPECT_TRUE(plant.joint_rate_limited());
  EXPECT_TRUE(plant.wheel_speed_limited());
}

TEST(Plant, MeasurementNoiseIsDeterministicAndHasTheStatedSize) {
  const Robot robot = DefaultRobot();
  PlantOptions options;
  options.ee_position_noise = 1e-3;
  options.noise_seed = 42;
  KinematicPlant a(robot, options, RobotState::Initial(robot), Vector6d::Zero());
  KinematicPlant b(robot, options, RobotState::Initial(robot), Vector6d::Zero());
  const Eigen::VectorXd ra = Eigen::VectorXd::Zero(6), rb = Eigen::VectorXd::Zero(3), rw = Eigen::VectorXd::Zero(3);
  double sum2 = 0.0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    PlantMeasurement ma, mb;
    a.Measure(&ma);
    b.Measure(&mb);
    ASSERT_EQ(ma.p_NE, mb.p_NE);
    sum2 += (ma.p_NE - a.kinematics().p_NE).squaredNorm();
    a.Step(ra, rb, rw, 1e-3);
    b.Step(ra, rb, rw, 1e-3);
  }
  EXPECT_NEAR(std::sqrt(sum2 / (3 * n)), 1e-3, 0.05e-3);
}

}  // namespace
}  // namespace dasr
