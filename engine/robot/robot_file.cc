#include "robot/robot_file.h"

#include <cmath>
#include <numbers>

#include "common/builtin_files.h"
#include "common/input_error.h"
#include "math/small_matrix.h"
#include "common/toml_reader.h"
#include "math/so3.h"

namespace dasr {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

LinkParams ReadLink(TomlReader& t) {
  LinkParams link;
  link.mass = t.PositiveNumber("mass_kg");
  link.inertia = t.Inertia("inertia_kgm2");
  link.axis = t.Direction("axis");
  link.a = t.Vector3("a_m");
  link.b = t.Vector3("b_m");
  t.Finish();
  return link;
}

ArmParams ReadArm(TomlReader& t) {
  ArmParams arm;
  arm.mount_angle = t.Number("mount_angle_deg") * kDegToRad;
  arm.b0 = t.Vector3("b0_m");
  std::vector<TomlReader> links = t.TableArray("links");
  if (links.empty()) t.Fail("links", "an arm needs at least one link");
  if (links.size() > kMaxArmJoints) {
    t.Fail("links", "at most " + std::to_string(kMaxArmJoints) + " links per arm, found " + std::to_string(links.size()));
  }
  for (TomlReader& link : links) arm.links.push_back(ReadLink(link));
  t.Finish();
  return arm;
}

WheelParams ReadWheel(TomlReader& t) {
  WheelParams wheel;
  wheel.axis = t.Direction("axis");
  wheel.spin_inertia = t.PositiveNumber("spin_inertia_kgm2");
  t.Finish();
  return wheel;
}

}  // namespace

InitialStateParams ReadInitialState(TomlReader& t, const RobotParams& robot) {
  InitialStateParams s;
  s.p_NC0 = t.Vector3("base_position_m");
  s.q_NB = Eigen::Quaterniond(RotationFromEuler(t.Vector3("base_attitude_euler_deg") * kDegToRad));
  s.theta_a = t.Vector("mission_arm_joints_rad", static_cast<int>(robot.mission_arm.links.size()));
  s.theta_b = t.Vector("balance_arm_joints_rad", static_cast<int>(robot.balance_arm.links.size()));
  t.Finish();
  return s;
}

Robot ParseRobot(std::string_view text, const std::string& source) {
  TomlReader root = TomlReader::Parse(text, source);
  RobotParams p;
  p.name = root.String("name");
  {
    TomlReader base = root.Table("base");
    p.base_mass = base.PositiveNumber("mass_kg");
    p.base_inertia = base.Inertia("inertia_kgm2");
    base.Finish();
  }
  {
    TomlReader arm = root.Table("mission_arm");
    p.mission_arm = ReadArm(arm);
  }
  {
    TomlReader arm = root.Table("balance_arm");
    p.balance_arm = ReadArm(arm);
  }
  for (TomlReader& wheel : root.TableArray("wheels")) p.wheels.push_back(ReadWheel(wheel));
  if (p.wheels.size() > kMaxArmJoints) root.Fail("wheels", "at most " + std::to_string(kMaxArmJoints) + " wheels");
  {
    TomlReader init = root.Table("initial_state");
    p.initial_state = ReadInitialState(init, p);
  }
  root.Finish();
  return Robot(std::move(p));
}

Robot LoadRobotFile(const std::string& source) { return ParseRobot(ReadSource(source), source); }

std::string DefaultRobotText() { return ReadSource(kDefaultRobotSource); }

Robot DefaultRobot() { return LoadRobotFile(kDefaultRobotSource); }

}  // namespace dasr
