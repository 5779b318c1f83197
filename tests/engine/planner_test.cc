// One planning step, checked through the plant: the error derivative that the planned rates
// actually produce (differenced over a tiny step of the free-floating plant) is -k e (eqs. 19, 24).
#include "planner/planner.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cstdio>
#include <random>

#include "path/pose.h"
#include "plant/kinematic_plant.h"
#include "robot/robot_file.h"

namespace dasr {
namespace {

struct StepResult {
  Vector6d e_ee, e_ee_dot, e_base, e_base_dot;
};

// Plans once at the initial state against offset targets (the planner made by name through the
// registry), then moves the plant by `dt`.
StepResult StepOnce(const PlannerOptions& options, double dt) {
  const Robot robot = DefaultRobot();
  const RobotState state = RobotState::Initial(robot);
  Kinematics kin(robot);
  ComputeKinematics(robot, state, &kin);

  PlannerInput in;
  in.measured = &state;
  in.p_NE = kin.p_NE;
  in.q_NE = Eigen::Quaterniond(kin.R_NE);
  in.desired_ee.p_NX = kin.p_NE + Eigen::Vector3d(0.01, -0.005, 0.002);
  in.desired_ee.q_NX = Eigen::Quaterniond(kin.R_NE) * Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, -1).normalized()));
  in.desired_ee.v_NX = Eigen::Vector3d(0.02, 0.01, -0.01);
  in.desired_ee.w_NX = Eigen::Vector3d(0.01, -0.03, 0.02);
  in.desired_base.p_NX = state.p_NC0 + Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  in.desired_base.q_NX = state.q_NB * Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d(0, 1, 1).normalized()));
  in.F = Vector6d::Zero();

  in.robot = &robot;
  in.kinematics = &kin;
  const std::unique_ptr<Controller> controller = MakeController(robot, options);  // by name, as a scenario does
  PlannerCommand cmd;
  controller->Plan(in, &cmd);
  EXPECT_FALSE(cmd.mission.damped) << "the initial state is outside the singular region";

  KinematicPlant plant(robot, PlantOptions{}, state, Vector6d::Zero());
  plant.Step(cmd.theta_dot_a, cmd.theta_dot_b, cmd.wheel_speeds, dt);
  PoseAndTwist ee_later = in.desired_ee;
  ee_later.p_NX += dt * in.desired_ee.v_NX;
  ee_later.q_NX = Eigen::Quaterniond(Eigen::AngleAxisd(dt * in.desired_ee.w_NX.norm(), in.desired_ee.w_NX.normalized())) *
                  in.desired_ee.q_NX;
  const Kinematics& after = plant.kinematics();
  StepResult r;
  r.e_ee = PoseError(kin.p_NE, Eigen::Quaterniond(kin.R_NE), in.desired_ee);
  r.e_ee_dot = (PoseError(after.p_NE, Eigen::Quaterniond(after.R_NE), ee_later) - r.e_ee) / dt;
  r.e_base = PoseError(state.p_NC0, state.q_NB, in.desired_base);
  r.e_base_dot = (PoseError(after.p_NC0, plant.state().q_NB, in.desired_base) - r.e_base) / dt;
  return r;
}

TEST(PoseFeedbackPlanner, ErrorsDecayAtTheirGainsThroughThePlant) {
  PlannerOptions options;
  options.k_e << 1.0, 2.0, 3.0, 1.5, 2.5, 0.5;  // per axis
  options.k_0 << 2.0, 1.0, 4.0, 3.0, 0.7, 1.1;
  const StepResult r = StepOnce(options, 1e-7);
  const Vector6d expected_ee = -options.k_e.cwiseProduct(r.e_ee);
  const Vector6d expected_base = -options.k_0.cwiseProduct(r.e_base);
  EXPECT_LT((r.e_ee_dot - expected_ee).norm(), 1e-4 * expected_ee.norm()) << r.e_ee_dot.transpose() << "\n" << expected_ee.transpose();
  EXPECT_LT((r.e_base_dot - expected_base).norm(), 1e-4 * expected_base.norm())
      << r.e_base_dot.transpose() << "\n" << expected_base.transpose();
}

TEST(PoseFeedbackPlanner, ThePrintedSignsOfEquations28And29BreakTheBaseLaw) {
  for (int which = 0; which < 2; ++which) {
    PlannerOptions options;
    (which == 0 ? options.printed_sign_eq28 : options.printed_sign_eq29) = true;
    const StepResult r = StepOnce(options, 1e-7);
    const Vector6d expected_base = -options.k_0.cwiseProduct(r.e_base);
    EXPECT_GT((r.e_base_dot - expected_base).norm(), 0.5 * expected_base.norm()) << "eq. " << (which == 0 ? 28 : 29);
  }
}

TEST(PoseFeedbackPlanner, OpenLoopFollowsTheDesiredTwistOnly) {
  const StepResult r = StepOnce(PlannerOptions::ForName("open_loop", PlannerOptions{}), 1e-7);
  EXPECT_LT(r.e_ee_dot.norm(), 1e-5);  // no feedback: the error does not move
  EXPECT_LT(r.e_base_dot.norm(), 1e-6);
}

// What the planner reports as sigma_min, against an SVD of the same matrices at the initial state,
// at random joint angles and base attitudes, and near the wrist singularity: J_Tw^b's is exact,
// J_m's exact below xi and otherwise exact or a lower bound.
TEST(PoseFeedbackPlanner, ReportsTheTrueSigmaMinOfJTwbAndABoundOnJmsAboveXi) {
  constexpr double kTolSigmaRelative = 1e-12;
  const Robot robot = DefaultRobot();
  const Planner planner(robot, PlannerOptions{});
  PlannerWorkspace ws(robot);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
  double worst = 0.0;
  int bounds = 0;
  for (int trial = 0; trial < 200; ++trial) {
    RobotState state = RobotState::Initial(robot);
    if (trial > 0) {
      for (Eigen::Index i = 0; i < state.theta_a.size(); ++i) state.theta_a[i] = angle(rng);
      for (Eigen::Index i = 0; i < state.theta_b.size(); ++i) state.theta_b[i] = angle(rng);
      state.q_NB = Eigen::Quaterniond(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(angle(rng), angle(rng), angle(rng)).normalized()));
      if (trial % 4 == 0) state.theta_a[4] = 1e-3 * angle(rng);  // near the wrist singularity: the SVD runs
    }
    const Kinematics& kin = planner.Observe(state, &ws);
    PlannerInput in;
    in.measured = &state;
    in.p_NE = kin.p_NE;
    in.q_NE = Eigen::Quaterniond(kin.R_NE);
    in.desired_ee.p_NX = kin.p_NE;
    in.desired_ee.q_NX = in.q_NE;
    in.desired_base.p_NX = state.p_NC0;
    in.desired_base.q_NX = state.q_NB;
    const PlannerCommand& cmd = planner.Plan(in, &ws);
    const Eigen::Matrix3d JTwb = kin.Hb.topRows<3>();
    const double svd_b = Eigen::JacobiSVD<Eigen::Matrix3d>(JTwb).singularValues()[2];
    EXPECT_TRUE(cmd.balance.sigma_min_exact);
    EXPECT_NEAR(cmd.balance.sigma_min, svd_b, kTolSigmaRelative * svd_b) << "trial " << trial;
    worst = std::max(worst, std::abs(cmd.balance.sigma_min - svd_b) / svd_b);
    const Eigen::Matrix<double, 6, 6> Jm = kin.Jm;
    const Eigen::Matrix<double, 6, 1> s_m = Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>(Jm).singularValues();
    const double svd_m = s_m[5];
    if (cmd.mission.sigma_min_exact) {
      // Below xi (and after a state below 1.1 xi) the one-sided Jacobi route serves: it agrees with the SVD
      // to their round-off, eps sigma_max.
      EXPECT_NEAR(cmd.mission.sigma_min, svd_m, kTolSigmaRelative * svd_m + 1e-14 * s_m[0]) << "trial " << trial;
    } else {
      ++bounds;
      EXPECT_GT(cmd.mission.sigma_min, PlannerOptions{}.xi);
      EXPECT_LE(cmd.mission.sigma_min, svd_m * (1 + kTolSigmaRelative)) << "trial " << trial;
    }
  }
  std::printf("agreement: planner sigma_min(J_Tw^b) vs JacobiSVD at 200 states: worst relative difference %.3e; "
              "%d of 200 J_m values were the lower bound\n", worst, bounds);
  EXPECT_GT(bounds, 0);
  EXPECT_LT(bounds, 200);
}

TEST(PlannerOptions, UnknownNamesAndBadGainsAreRejected) {
  EXPECT_THROW(PlannerOptions::ForName("magic", PlannerOptions{}), std::exception);
  PlannerOptions bad;
  bad.k_e[2] = -1.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("k_e"), std::string::npos);
}

}  // namespace
}  // namespace dasr
