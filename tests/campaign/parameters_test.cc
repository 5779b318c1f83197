// The parameter table: every entry binds, reads and writes the field its name says (checked by
// reading the field directly, not through the table), and bad names are refused with the reason.
#include "campaign/parameters.h"

#include <gtest/gtest.h>

#include "scenario/scenario_file.h"

namespace dasr {
namespace {

// The name of an entry with its [i] set to `index`.
std::string WithIndex(const std::string& pattern, int index) {
  std::string name = pattern;
  const std::size_t at = name.find("[i]");
  if (at != std::string::npos) name.replace(at, 3, "[" + std::to_string(index) + "]");
  return name;
}

TEST(Parameters, EveryTableEntryBindsOnTheReferenceScenariosWithItsSize) {
  Scenario s2 = LoadScenario("S2");  // has a disturbance and a joint-angle goal
  s2.plant.model = PlantModel::kDynamic;  // the servo entries exist only on the dynamic plant
  for (const ParameterSpec& spec : ParameterTable()) {
    std::string why;
    if (spec.pattern == kPlannerOptionPattern) {  // the shipped planners have no options of their own
      EXPECT_FALSE(BindParameter(s2, "planner.options.gain", &why).has_value());
      EXPECT_EQ(why, "planner 'pose_feedback' has no option 'gain' (it has none)");
      continue;  // a planner with options: tests/campaign/plugin_planner_test.cc
    }
    const std::optional<BoundParameter> p = BindParameter(s2, WithIndex(spec.pattern, 1), &why);
    ASSERT_TRUE(p.has_value() || spec.pattern.rfind("disturbances", 0) == 0) << spec.pattern << ": " << why;
    if (!p) {  // S2 has one pulse: disturbances[0]
      ASSERT_TRUE(BindParameter(s2, WithIndex(spec.pattern, 0), &why).has_value()) << spec.pattern << ": " << why;
      continue;
    }
    EXPECT_EQ(p->size, spec.size == 0 ? 6 : spec.size) << spec.pattern;
    EXPECT_EQ(p->spec, &spec);
  }
}

TEST(Parameters, ServoEntriesBindOnlyOnTheDynamicPlant) {
  Scenario s1 = LoadScenario("S1");
  std::string why;
  EXPECT_FALSE(BindParameter(s1, "plant.servo_gain", &why).has_value());
  EXPECT_NE(why.find("dynamic plant only"), std::string::npos) << why;
  s1.plant.model = PlantModel::kDynamic;
  const std::optional<BoundParameter> p = BindParameter(s1, "plant.joint_torque_limit_Nm", &why);
  ASSERT_TRUE(p.has_value()) << why;
  TrialEdit edit(s1);
  edit.Apply(*p, Eigen::VectorXd::Constant(1, 0.25));
  Scenario built;
  ASSERT_TRUE(edit.Build(&built, &why)) << why;
  EXPECT_EQ(built.plant.servo.joint_torque_limit, 0.25);
}

TEST(Parameters, EachEntryWritesTheFieldItNames) {
  const Scenario s2 = LoadScenario("S2");
  std::string why;
  auto set = [&](const std::string& name, const Eigen::VectorXd& value) {
    TrialEdit edit(s2);
    const std::optional<BoundParameter> p = BindParameter(s2, name, &why);
    EXPECT_TRUE(p.has_value()) << name << ": " << why;
    edit.Apply(*p, value);
    EXPECT_EQ(edit.Read(*p), value) << name;
    Scenario out;
    EXPECT_TRUE(edit.Build(&out, &why)) << why;
    return out;
  };
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.125);
  EXPECT_EQ(set("robot.mission_arm.links[2].mass_kg", x).robot->params().mission_arm.links[2].mass, 0.125);
  EXPECT_EQ(set("robot.balance_arm.links[1].mass_kg", x).plant_robot->params().balance_arm.links[1].mass, 0.125);
  EXPECT_EQ(set("robot.wheels[2].spin_inertia_kgm2", x).robot->params().wheels[2].spin_inertia, 0.125);
  EXPECT_EQ(set("planner.xi", x).planner.xi, 0.125);
  EXPECT_EQ(set("plant.actuator_time_constant_s", x).plant.actuator_time_constant, 0.125);
  EXPECT_EQ(set("disturbances[0].start_s", x).plant.disturbances[0].start, 0.125);
  EXPECT_EQ(set("path.goal.mission_arm_joints_rad[4]", x).goal.mission_arm_joints[4], 0.125);
  EXPECT_EQ(set("initial_state.balance_arm_joints_rad[2]", x).initial.theta_b[2], 0.125);
  const Eigen::Vector3d v(0.01, -0.02, 0.03);
  EXPECT_EQ(set("robot.mission_arm.links[0].a_m", v).robot->params().mission_arm.links[0].a, v);
  EXPECT_EQ(set("disturbances[0].angular_impulse_Nms", v).plant.disturbances[0].angular_impulse, v);
  // A robot.* edit changes the robot both use; a plant_robot.* edit the plant's alone.
  const Scenario shared = set("robot.base.mass_kg", Eigen::VectorXd::Constant(1, 390.0));
  EXPECT_EQ(shared.robot, shared.plant_robot);
  const Scenario mismatch = set("plant_robot.base.mass_kg", Eigen::VectorXd::Constant(1, 390.0));
  EXPECT_NE(mismatch.robot, mismatch.plant_robot);
  EXPECT_EQ(mismatch.plant_robot->params().base_mass, 390.0);
  EXPECT_EQ(mismatch.robot->params().base_mass, s2.robot->params().base_mass);
}

TEST(Parameters, BadNamesAreRefusedWithTheReason) {
  const Scenario s1 = LoadScenario("S1");
  struct Case {
    const char* name;
    const char* reason;
  };
  for (const Case& c : {Case{"robot.base.colour_kg", "no such parameter"},
                        Case{"robot.mission_arm.links[6].mass_kg", "the arm has links 0 to 5"},
                        Case{"robot.mission_arm.links[4294967297].mass_kg", "index 4294967297 is out of range"},
                        Case{"robot.mission_arm.links[99999999999].mass_kg", "out of range"},
                        Case{"robot.mission_arm.links[-1].mass_kg", "written [0]"},
                        Case{"robot.mission_arm.links[].mass_kg", "written [0]"},
                        Case{"robot.wheels[3].spin_inertia_kgm2", "the robot has wheels 0 to 2"},
                        Case{"disturbances[0].start_s", "the scenario has no disturbances"},
                        Case{"initial_state.mission_arm_joints_rad[7]", "the mission arm has joints 0 to 5"},
                        Case{"robot.mission_arm.links[1].mass_kg[2]", "only one index"}}) {
    std::string why;
    EXPECT_FALSE(BindParameter(s1, c.name, &why).has_value()) << c.name;
    EXPECT_NE(why.find(c.reason), std::string::npos) << c.name << ": " << why;
  }
}

}  // namespace
}  // namespace dasr
