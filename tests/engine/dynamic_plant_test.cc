// The full-dynamics plant (issue 19): its MuJoCo model against engine/robot's momentum map, momentum
// conservation per integrator, the impulse of a pulse, stability against the servo gain, torque
// limits, and the convergence of S1 to the kinematic plant's metrics as the servos stiffen.
#include "plant/dynamic_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "robot/momentum.h"
#include "robot/robot_file.h"
#include "scenario/run_scenario.h"
#include "scenario/scenario_file.h"
#include "support/random_state.h"

namespace dasr {
namespace {

// S1 on the dynamic plant with servo gain `kv` (joints and wheels), the integrator and substeps.
Scenario DynamicS1(double kv, Integrator integrator = Integrator::kImplicit, int substeps = 1) {
  Scenario s = LoadScenario("S1");
  s.plant.model = PlantModel::kDynamic;
  s.plant.servo.gain = kv;
  s.plant.servo.wheel_gain = kv;
  s.plant.servo.integrator = integrator;
  s.plant.servo.substeps = substeps;
  return s;
}

// "1.234e-05": for RecordProperty, which the closing notes quote.
std::string Sci(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3e", x);
  return text;
}

PlantOptions DynamicOptions(Integrator integrator, int substeps) {
  PlantOptions options;
  options.model = PlantModel::kDynamic;
  options.servo.integrator = integrator;
  options.servo.substeps = substeps;
  return options;
}

TEST(DynamicPlant, ItsModelCarriesTheRobotsMomentumAtRandomStates) {
  // The plant starts with the base moving by eq. (6) of engine/robot for a random momentum; MuJoCo's
  // own momentum of that motion (its subtree sums) must be the same momentum.
  const Robot robot = DefaultRobot();
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (testing::Regime regime : {testing::Regime::kZero, testing::Regime::kNearSingular, testing::Regime::kRandom}) {
    for (int trial = 0; trial < 5; ++trial) {
      const RobotState state = testing::RandomState(robot, regime, rng);
      Vector6d F0;
      for (int i = 0; i < 6; ++i) F0[i] = 10.0 * u(rng);
      const DynamicPlant plant(robot, DynamicOptions(Integrator::kImplicit, 1), state, F0);
      EXPECT_LT(plant.MomentumResidual(), 1e-9 * F0.norm()) << "regime " << static_cast<int>(regime) << " trial " << trial;
      // And the state it reports is the one it was given.
      EXPECT_LT((plant.state().p_NC0 - state.p_NC0).norm(), 1e-15);
      EXPECT_LT((plant.state().theta_a - state.theta_a).norm(), 1e-15);
    }
  }
}

TEST(DynamicPlant, Rk4ConservesMomentumOverA20SecondRunToOnePartInABillion) {
  // S1 without impulses: the total momentum stays zero; the residual is relative to the largest body
  // momentum the run met. RK4 at kv = 100 needs a few steps per 1-ms period to be stable (at 1 ms the
  // limit is near 50); kv = 1000 needs 40, which is 10 times slower and conserves as well.
  const ScenarioResult r = RunScenario(DynamicS1(100.0, Integrator::kRk4, 4));
  ASSERT_EQ(r.outcome, RunOutcome::kCompleted) << r.message;
  const double relative = r.metrics.momentum_residual / r.metrics.max_body_momentum_Ns;
  RecordProperty("rk4_relative_momentum_residual", Sci(relative));
  EXPECT_LT(relative, 1e-9) << r.metrics.momentum_residual << " of " << r.metrics.max_body_momentum_Ns;
}

TEST(DynamicPlant, TheImplicitIntegratorsMomentumDriftIsFirstOrderInTheStep) {
  // MuJoCo's implicit integrator is Euler in position: its momentum drift falls with the step, once.
  const ScenarioResult one = RunScenario(DynamicS1(1000.0, Integrator::kImplicit, 1));
  const ScenarioResult four = RunScenario(DynamicS1(1000.0, Integrator::kImplicit, 4));
  ASSERT_EQ(one.outcome, RunOutcome::kCompleted) << one.message;
  ASSERT_EQ(four.outcome, RunOutcome::kCompleted) << four.message;
  const double order = std::log(one.metrics.momentum_residual / four.metrics.momentum_residual) / std::log(4.0);
  RecordProperty("implicit_momentum_residual_1ms_4", Sci(one.metrics.momentum_residual) + " " + Sci(four.metrics.momentum_residual));
  EXPECT_NEAR(order, 1.0, 0.2) << one.metrics.momentum_residual << " " << four.metrics.momentum_residual;
}

TEST(DynamicPlant, APulseChangesMujocosMomentumByExactlyItsImpulse) {
  Scenario s = LoadScenario("S2");  // a 50-ms pulse at t = 6 s, off the 1-ms grid of RK4 substeps below
  s.plant.model = PlantModel::kDynamic;
  s.plant.servo.integrator = Integrator::kRk4;
  s.plant.servo.gain = s.plant.servo.wheel_gain = 20.0;
  s.plant.disturbances[0].start = 0.0105;
  s.plant.disturbances[0].duration = 0.0302;
  s.horizon = 0.1;
  const Robot& robot = *s.plant_robot;
  DynamicPlant plant(robot, s.plant, s.initial, Vector6d::Zero());
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(6, 0.01), b = Eigen::VectorXd::Constant(3, -0.01);
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(3, 0.1);
  for (int k = 0; k < 100; ++k) plant.Step(a, b, w, 1e-3);
  const Disturbance& d = s.plant.disturbances[0];
  EXPECT_LT((plant.momentum().head<3>() - d.linear_impulse).norm(), 1e-15);
  EXPECT_LT((plant.MujocoMomentum() - plant.momentum()).norm(), 1e-9 * d.linear_impulse.norm());
  EXPECT_TRUE(plant.failure().empty());
}

TEST(DynamicPlant, Rk4At1msDivergesAtKv1000AndTheImplicitIntegratorHolds) {
  // The anchor: the servos' stiffness kv / I of the wrist beats RK4's stability bound at 1 ms.
  // The run ends as a numerical failure naming MuJoCo's warning, not as a crash.
  Scenario rk4 = DynamicS1(1000.0, Integrator::kRk4, 1);
  rk4.horizon = 0.5;
  const ScenarioResult diverged = RunScenario(rk4);
  EXPECT_EQ(diverged.outcome, RunOutcome::kNumericalFailure);
  EXPECT_NE(diverged.message.find("MuJoCo"), std::string::npos) << diverged.message;
  Scenario implicit = DynamicS1(1000.0, Integrator::kImplicit, 1);
  implicit.horizon = 0.5;
  const ScenarioResult held = RunScenario(implicit);
  EXPECT_EQ(held.outcome, RunOutcome::kCompleted) << held.message;
  EXPECT_LT(held.metrics.max_joint_rate_error_rad_s, 1e-3);
}

TEST(DynamicPlant, ATorqueLimitIsReachedAndSlowsTheJoints) {
  Scenario free = DynamicS1(1000.0);
  free.horizon = 2.0;
  Scenario limited = free;
  limited.plant.servo.joint_torque_limit = 0.02;  // [N m]
  const ScenarioResult a = RunScenario(free), b = RunScenario(limited);
  ASSERT_EQ(a.outcome, RunOutcome::kCompleted) << a.message;
  ASSERT_EQ(b.outcome, RunOutcome::kCompleted) << b.message;
  EXPECT_EQ(a.metrics.torque_limited_s, 0.0);
  EXPECT_GT(b.metrics.torque_limited_s, 0.01);
  EXPECT_GT(b.metrics.max_joint_rate_error_rad_s, 10.0 * a.metrics.max_joint_rate_error_rad_s);
}

TEST(DynamicPlant, AMotorAtItsLimitConvergesToRk4sClampedMotion) {
  // Under the implicit integrator a motor past its limit is a constant torque for the step (Substep).
  // The reference: RK4 with 64 steps per period (its stable limit at kv = 2000 is about 18 us), which
  // takes no derivative and leaves the clamp to MuJoCo at every stage. The implicit runs approach it
  // at first order in the step, and at the default single step the time at the limit is within 5%:
  // a motor leaves its limit once its joint reaches the set point instead of chattering at +-limit.
  auto limited = [](Integrator integrator, int substeps) {
    Scenario s = DynamicS1(2000.0, integrator, substeps);
    s.plant.servo.wheel_gain = 1000.0;
    s.plant.servo.joint_torque_limit = 0.05;  // [N m]: S1 asks for 0.1 to 0.2
    s.horizon = 3.0;
    const ScenarioResult r = RunScenario(s);
    EXPECT_EQ(r.outcome, RunOutcome::kCompleted) << r.message;
    return r.metrics;
  };
  const ScenarioMetrics rk4 = limited(Integrator::kRk4, 64), one = limited(Integrator::kImplicit, 1),
                        ten = limited(Integrator::kImplicit, 10);
  EXPECT_GT(rk4.torque_limited_s, 1.0);
  const double error_one = std::abs(one.max_position_error_m / rk4.max_position_error_m - 1.0);
  const double error_ten = std::abs(ten.max_position_error_m / rk4.max_position_error_m - 1.0);
  RecordProperty("relative_error_1_10_steps", Sci(error_one) + " " + Sci(error_ten));
  EXPECT_LT(error_one, 1e-2);
  EXPECT_GT(error_one / error_ten, 5.0);  // first order: 10 for a tenth of the step
  EXPECT_NEAR(one.torque_limited_s, rk4.torque_limited_s, 0.05 * rk4.torque_limited_s);
  EXPECT_NEAR(ten.torque_limited_s, rk4.torque_limited_s, 0.01 * rk4.torque_limited_s);
}

TEST(DynamicPlant, S1ConvergesToTheKinematicPlantAsTheServosStiffen) {
  // The error against the kinematic plant's metrics falls as 1/kv (order 1 per decade of kv).
  const ScenarioResult kin = RunScenario(LoadScenario("S1"));
  double previous_ee = 0.0, previous_base = 0.0;
  for (double kv : {100.0, 1000.0, 10000.0}) {
    const ScenarioResult dyn = RunScenario(DynamicS1(kv));
    ASSERT_EQ(dyn.outcome, RunOutcome::kCompleted) << dyn.message;
    const double ee = std::abs(dyn.metrics.max_position_error_m - kin.metrics.max_position_error_m);
    const double base = std::abs(dyn.metrics.max_base_position_error_m - kin.metrics.max_base_position_error_m);
    RecordProperty("kv_" + std::to_string(static_cast<int>(kv)), Sci(ee) + " " + Sci(base));
    if (previous_ee > 0.0) {
      EXPECT_NEAR(std::log10(previous_ee / ee), 1.0, 0.15) << "kv " << kv;
      EXPECT_NEAR(std::log10(previous_base / base), 1.0, 0.15) << "kv " << kv;
    }
    previous_ee = ee;
    previous_base = base;
    EXPECT_LT(ee, 0.1 * kin.metrics.max_position_error_m);
  }
  EXPECT_LT(previous_ee, 1e-6);   // [m] at kv = 10^4
  EXPECT_LT(previous_base, 1e-7); // [m]
}

TEST(DynamicPlant, ThePrintedSignOfEquation28StillMakesTheBaseDrift) {
  Scenario printed = DynamicS1(1000.0);
  printed.planner.printed_sign_eq28 = true;
  const ScenarioResult wrong = RunScenario(printed);
  const ScenarioResult right = RunScenario(DynamicS1(1000.0));
  EXPECT_GT(wrong.metrics.max_base_position_error_m, 0.02);   // as on the kinematic plant (ERRATA E1)
  EXPECT_GT(wrong.metrics.max_base_attitude_error_deg, 15.0);
  EXPECT_LT(right.metrics.max_base_position_error_m, 1e-5);
}

TEST(DynamicPlant, RunsAreBitIdentical) {
  Scenario s = LoadScenario("S2");
  s.plant.model = PlantModel::kDynamic;
  s.horizon = 7.0;
  RunOptions options;
  options.record_series = true;
  const ScenarioResult a = RunScenario(s, options), b = RunScenario(s, options);
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t i = 0; i < a.series.size(); ++i) {
    ASSERT_EQ(a.series[i].ee_position_error, b.series[i].ee_position_error) << i;
    ASSERT_EQ(a.series[i].V0, b.series[i].V0) << i;
  }
  EXPECT_EQ(a.metrics.momentum_residual, b.metrics.momentum_residual);
}

}  // namespace
}  // namespace dasr
