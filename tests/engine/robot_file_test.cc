// Robot files: the shipped one loads, and every kind of malformed file is rejected with a message
// that names the file, the key and the value. Each malformed file is the shipped one with one edit,
// written to disk and loaded through LoadRobotFile as a user's file would be.
#include "robot/robot_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "common/input_error.h"
#include "support/input_error_matcher.h"

namespace dasr {
namespace {

using testing::MalformedCase;

TEST(RobotFile, ShippedFileLoadsWithTable1Values) {
  const Robot robot = DefaultRobot();
  EXPECT_EQ(robot.name(), "paper");
  EXPECT_EQ(robot.num_joints(ArmId::kMission), 6);
  EXPECT_EQ(robot.num_joints(ArmId::kBalance), 3);
  EXPECT_EQ(robot.num_wheels(), 3);
  EXPECT_EQ(robot.num_velocities(), 18);
  EXPECT_DOUBLE_EQ(robot.total_mass(), 438.0);
  EXPECT_DOUBLE_EQ(robot.params().base_inertia(0, 2), 0.37);
  EXPECT_DOUBLE_EQ(robot.params().base_inertia(2, 0), 0.37);
  EXPECT_DOUBLE_EQ(robot.params().base_inertia(1, 2), -0.29);
  EXPECT_DOUBLE_EQ(robot.params().mission_arm.links[1].inertia(0, 2), 0.1315);
  EXPECT_DOUBLE_EQ(robot.params().balance_arm.links[1].inertia(0, 2), 0.0);
  EXPECT_DOUBLE_EQ(robot.params().balance_arm.mount_angle, M_PI);
  EXPECT_EQ(robot.params().mission_arm.links[4].axis, Eigen::Vector3d::UnitY());
}

TEST(RobotFile, FileOnDiskEqualsBuiltIn) {
  const Robot on_disk = LoadRobotFile(std::string(DASR_SOURCE_DIR) + "/campaigns/robots/paper.toml");
  EXPECT_EQ(on_disk.params().base_inertia, DefaultRobot().params().base_inertia);
  EXPECT_EQ(on_disk.params().initial_state.theta_a, DefaultRobot().params().initial_state.theta_a);
}

TEST(RobotFile, AnyNumberOfLinksAndAxes) {
  // A 2-link balance arm about skew axes; non-unit axes are normalised.
  std::string text = DefaultRobotText();
  const std::string third = "[[balance_arm.links]]  # B3b";
  text.erase(text.find(third), text.find("# Reaction wheels") - text.find(third));
  text.replace(text.find("balance_arm_joints_rad = [0.0, 0.8, -1.6]"), 41, "balance_arm_joints_rad = [0.1, 0.7]");
  text.replace(text.find("axis = [0.0, 1.0, 0.0]\na_m = [0.5"), 22, "axis = [0.0, 2.0, 2.0]");
  const Robot robot = ParseRobot(text, "two_link.toml");
  EXPECT_EQ(robot.num_joints(ArmId::kBalance), 2);
  EXPECT_EQ(robot.num_velocities(), 17);
  EXPECT_NEAR(robot.params().balance_arm.links[1].axis.norm(), 1.0, 1e-15);
  EXPECT_NEAR(robot.params().balance_arm.links[1].axis.y(), std::sqrt(0.5), 1e-15);
}

class BadRobotFileTest : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(BadRobotFileTest, IsRejectedNamingFileKeyAndValue) {
  const MalformedCase& c = GetParam();
  const std::string path = (std::filesystem::temp_directory_path() / ("dasr_bad_robot_" + c.name + ".toml")).string();
  testing::ExpectFileRejected(path, testing::EditOnce(DefaultRobotText(), c), [](const std::string& p) { LoadRobotFile(p); }, c);
}

const char kB1a[] = "[[mission_arm.links]]  # B1a\nmass_kg = 6.0\naxis = [0.0, 0.0, 1.0]\n";

INSTANTIATE_TEST_SUITE_P(
    Malformed, BadRobotFileTest,
    ::testing::Values(
        MalformedCase{"unknown_key", "[base]\n", "[base]\ncolour = \"red\"\n", {"base.colour", "unknown key", "red"}},
        MalformedCase{"unknown_top_level_key", "name = \"paper\"", "name = \"paper\"\ngravity = 9.81",
                    {"gravity", "unknown key", "9.81"}},
        MalformedCase{"missing_field", "mass_kg = 2.0\n", "", {"mission_arm.links[5].mass_kg", "missing required key"}},
        MalformedCase{"missing_table", "[initial_state]", "[initial_stat]", {"initial_state", "missing required key"}},
        MalformedCase{"wrong_type", "mass_kg = 400.0", "mass_kg = \"heavy\"", {"base.mass_kg", "expected a number", "heavy"}},
        MalformedCase{"wrong_type_vector", "b0_m = [0.4, 0.0, 0.4]\n\n[[mission_arm",
                    "b0_m = \"up\"\n\n[[mission_arm", {"mission_arm.b0_m", "expected an array", "up"}},
        MalformedCase{"wrong_length", "a_m = [0.0, 0.0, 0.05]", "a_m = [0.0, 0.05]",
                    {"mission_arm.links[5].a_m", "expected 3 numbers", "0.05"}},
        MalformedCase{"negative_mass", "mass_kg = 3.0", "mass_kg = -3.0", {"mission_arm.links[4].mass_kg", "> 0", "-3"}},
        MalformedCase{"zero_mass", "mass_kg = 400.0", "mass_kg = 0", {"base.mass_kg", "> 0", "got 0"}},
        MalformedCase{"not_symmetric",
                    "inertia_kgm2 = { xx = 30.0, yy = 28.0, zz = 32.0, xy = 0.26, xz = 0.37, yz = -0.29 }",
                    "inertia_kgm2 = [[30.0, 0.26, 0.37], [0.26, 28.0, -0.29], [0.73, -0.29, 32.0]]",
                    {"base.inertia_kgm2", "not symmetric", "0.73"}},
        MalformedCase{"not_positive_definite", "xx = 0.2498, yy = 0.2498", "xx = -0.2498, yy = 0.2498",
                    {"mission_arm.links[3].inertia_kgm2", "not positive definite", "-0.2498"}},
        MalformedCase{"triangle_inequality", "xx = 0.0330, yy = 0.0172, zz = 0.0260", "xx = 0.0530, yy = 0.0172, zz = 0.0260",
                    {"mission_arm.links[4].inertia_kgm2", "triangle inequality", "0.053"}},
        MalformedCase{"zero_length_axis", kB1a, "[[mission_arm.links]]  # B1a\nmass_kg = 6.0\naxis = [0.0, 0.0, 0.0]\n",
                    {"mission_arm.links[0].axis", "non-zero length", "[0.0, 0.0, 0.0]"}},
        MalformedCase{"nan_mass", "mass_kg = 400.0", "mass_kg = nan", {"base.mass_kg", "finite", "nan"}},
        MalformedCase{"infinite_vector", "base_position_m = [-0.2832, 0.3107, 0.3248]",
                    "base_position_m = [-0.2832, inf, 0.3248]", {"initial_state.base_position_m", "finite", "inf"}},
        MalformedCase{"nan_inertia", "xx = 0.105, yy = 0.105, zz = 0.0294, xy = 0.0, xz = 0.0, yz = 0.0 }\n\n# Reaction",
                    "xx = 0.105, yy = nan, zz = 0.0294, xy = 0.0, xz = 0.0, yz = 0.0 }\n\n# Reaction",
                    {"balance_arm.links[2].inertia_kgm2.yy", "finite", "nan"}},
        MalformedCase{"joint_count_mismatch", "balance_arm_joints_rad = [0.0, 0.8, -1.6]",
                    "balance_arm_joints_rad = [0.0, 0.8]", {"initial_state.balance_arm_joints_rad", "expected 3 numbers"}},
        MalformedCase{"not_toml", "name = \"paper\"", "name = \"paper", {"not valid TOML"}}),
    [](const ::testing::TestParamInfo<MalformedCase>& info) { return info.param.name; });

TEST(RobotFile, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadRobotFile("/nonexistent/robot.toml"), InputError);
}

}  // namespace
}  // namespace dasr
