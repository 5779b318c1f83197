// Scenario files: the shipped ones load with REFERENCE.md's values; malformed ones are rejected
// naming the file, the key and the value.
#include "scenario/scenario_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/builtin_files.h"
#include "common/input_error.h"
#include "support/input_error_matcher.h"

namespace dasr {
namespace {

TEST(ScenarioFile, ShippedScenariosCarryTheReferenceValues) {
  const Scenario s1 = LoadScenario("S1");
  EXPECT_EQ(s1.name, "S1");
  EXPECT_DOUBLE_EQ(s1.control_period, 1e-3);
  EXPECT_DOUBLE_EQ(s1.horizon, 20.0);
  EXPECT_DOUBLE_EQ(s1.path_duration, 10.0);
  EXPECT_EQ(s1.planner.k_e, Vector6d::Constant(2.0));
  EXPECT_DOUBLE_EQ(s1.planner.xi, 0.05);
  EXPECT_EQ(s1.momentum, MomentumKnowledge::kExact);
  // theta_a_goal = theta_a0 + [0.15, 0.1, 0, 0, 0, 0] with theta5 = +0.5 (REFERENCE.md S1)
  Eigen::VectorXd expected = s1.initial.theta_a;
  expected[0] += 0.15;
  expected[1] += 0.1;
  expected[4] = 0.5;
  EXPECT_LT((s1.goal.mission_arm_joints - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_DOUBLE_EQ(s1.goal.turn_angle, 0.01);

  const Scenario s2 = LoadScenario("S2");
  EXPECT_EQ(s2.momentum, MomentumKnowledge::kEstimated);
  EXPECT_DOUBLE_EQ(s2.momentum_filter_time_constant, 0.2);
  ASSERT_EQ(s2.plant.disturbances.size(), 1u);
  EXPECT_DOUBLE_EQ(s2.plant.disturbances[0].start, 6.0);
  EXPECT_DOUBLE_EQ(s2.plant.disturbances[0].duration, 0.05);
  EXPECT_EQ(s2.plant.disturbances[0].linear_impulse, Eigen::Vector3d(0.5, 0.25, 0.0));
  EXPECT_EQ(s2.plant.disturbances[0].angular_impulse, Eigen::Vector3d(0.1, 0.0, 0.15));
}

TEST(ScenarioFile, FilesOnDiskAndBuiltInsAgree) {
  const std::string dir = std::string(DASR_SOURCE_DIR) + "/campaigns/scenarios/";
  const Scenario disk = LoadScenario(dir + "S2.toml");
  const Scenario builtin = LoadScenario("S2");
  EXPECT_EQ(disk.goal.mission_arm_joints, builtin.goal.mission_arm_joints);
  EXPECT_EQ(disk.robot->params().base_inertia, builtin.robot->params().base_inertia);
}

using testing::MalformedCase;
class BadScenarioTest : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(BadScenarioTest, IsRejectedNamingFileKeyAndValue) {
  const MalformedCase& c = GetParam();
  std::string text = testing::EditOnce(ReadSource("builtin:campaigns/scenarios/S2.toml"), c);
  // Written to a temporary folder, with the robot named by its absolute path.
  const std::string path = (std::filesystem::temp_directory_path() / ("dasr_bad_scenario_" + c.name + ".toml")).string();
  const std::size_t robot = text.find("../robots/paper.toml");
  if (robot != std::string::npos) text.replace(robot, 20, std::string(DASR_SOURCE_DIR) + "/campaigns/robots/paper.toml");
  testing::ExpectFileRejected(path, text, [](const std::string& p) { LoadScenario(p); }, c);
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, BadScenarioTest,
    ::testing::Values(
        MalformedCase{"unknown_key", "horizon_s = 20.0", "horizon_s = 20.0\nhorizon_min = 3", {"horizon_min", "unknown key"}},
        MalformedCase{"unknown_planner", "name = \"pose_feedback\"", "name = \"magic\"",
                    {"planner.name", "expected one of", "pose_feedback", "magic"}},
        MalformedCase{"wrong_type_gain", "k_e_per_s = 2.0", "k_e_per_s = \"fast\"", {"planner.k_e_per_s", "fast"}},
        MalformedCase{"negative_gain", "k_0_per_s = 2.0", "k_0_per_s = [2, 2, -2, 2, 2, 2]", {"planner.k_0_per_s", ">= 0"}},
        MalformedCase{"gain_length", "k_0_per_s = 2.0", "k_0_per_s = [2, 2]", {"planner.k_0_per_s", "expected 6 numbers"}},
        MalformedCase{"goal_joints", "mission_arm_joints_rad = [-0.360817, 1.045017, 0.161162, -0.281598, 0.5, -2.476864]",
                    "mission_arm_joints_rad = [0.1, 0.2]", {"path.goal.mission_arm_joints_rad", "expected 6"}},
        MalformedCase{"zero_period", "control_period_s = 0.001", "control_period_s = 0.0", {"control_period_s", "> 0"}},
        MalformedCase{"horizon_short", "horizon_s = 20.0", "horizon_s = 0.0001", {"horizon_s", "at least control_period_s"}},
        // More steps than a run could hold (1e15 at 1 kHz): refused at load, before the step count is an integer.
        MalformedCase{"horizon_too_long", "horizon_s = 20.0", "horizon_s = 1e12",
                      {"horizon_s", "at most 100000000 control periods", "1e+12"}},
        // Integers are checked as the file's 64-bit value, before the cast to the unsigned seed.
        MalformedCase{"negative_noise_seed", "[metrics]", "[plant]\nnoise_seed = -1\n[metrics]", {"plant.noise_seed", ">= 0", "-1"}},
        MalformedCase{"noise_seed_not_integer", "[metrics]", "[plant]\nnoise_seed = 1.5\n[metrics]",
                      {"plant.noise_seed", "expected an integer", "1.5"}},
        MalformedCase{"plant_model", "[metrics]", "[plant]\nmodel = \"dinamic\"\n[metrics]",
                      {"plant.model", "kinematic, dynamic", "dinamic"}},
        // A servo key without the dynamic plant would be ignored: refused instead.
        MalformedCase{"servo_key_on_kinematic_plant", "[metrics]", "[plant]\nservo_gain = 100\n[metrics]",
                      {"plant.servo_gain", "model = \"dynamic\""}},
        MalformedCase{"servo_gain_zero", "[metrics]", "[plant]\nmodel = \"dynamic\"\nservo_gain = 0\n[metrics]",
                      {"plant.servo_gain", "> 0", "0"}},
        MalformedCase{"torque_limit_negative", "[metrics]", "[plant]\nmodel = \"dynamic\"\njoint_torque_limit_Nm = -1\n[metrics]",
                      {"plant.joint_torque_limit_Nm", ">= 0", "-1"}},
        MalformedCase{"substeps_zero", "[metrics]", "[plant]\nmodel = \"dynamic\"\nsubsteps = 0\n[metrics]",
                      {"plant.substeps", "0"}},
        MalformedCase{"integrator_choice", "[metrics]", "[plant]\nmodel = \"dynamic\"\nintegrator = \"leapfrog\"\n[metrics]",
                      {"plant.integrator", "implicit, rk4, euler", "leapfrog"}},
        MalformedCase{"pulse_duration", "duration_s = 0.05", "duration_s = -0.05", {"disturbances[0].duration_s", "> 0", "-0.05"}},
        MalformedCase{"momentum_choice", "momentum = \"estimated\"", "momentum = \"guessed\"",
                    {"planner.momentum", "exact, estimated", "guessed"}},
        MalformedCase{"missing_robot", "robot = \"", "robot = \"/nonexistent/robot.toml\" #", {"/nonexistent/robot.toml", "cannot open"}},
        MalformedCase{"missing_path", "[path]\nduration_s = 10.0", "[paths]\nduration_s = 10.0", {"path", "missing required key"}}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) { return info.param.name; });

}  // namespace
}  // namespace dasr
