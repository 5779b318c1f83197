#include "robot/robot_file.h"

#include <cmath>
#include <numbers>

#include "common/builtin_files.h"
#include "common/input_error.h"
#include "math/small_matrix.h"
#include "common/toml_reader.h"
#include "math/so3.h"
#include "robot/urdf_file.h"

namespace dasr {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

constexpr double kMaxMass = kMaxRobotMass;
constexpr double kMaxLength = kMaxRobotLength;
constexpr double kMaxInertia = kMaxRobotInertia;

double Mass(TomlReader& t, const std::string& key) {
  const double m = t.PositiveNumber(key);
  t.AtMost(key, m, kMaxMass, "kg");
  return m;
}

Eigen::Matrix3d Inertia(TomlReader& t, const std::string& key) {
  const Eigen::Matrix3d I = t.Inertia(key);
  t.AtMost(key, I.cwiseAbs().maxCoeff(), kMaxInertia, "kg m^2 in every entry");
  return I;
}

Eigen::Vector3d Length3(TomlReader& t, const std::string& key) {
  const Eigen::Vector3d p = t.Vector3(key);
  t.AtMost(key, p.cwiseAbs().maxCoeff(), kMaxLength, "m in every component");
  return p;
}

LinkParams ReadLink(TomlReader& t) {
  LinkParams link;
  link.mass = Mass(t, "mass_kg");
  link.inertia = Inertia(t, "inertia_kgm2");
  link.axis = t.Direction("axis");
  link.a = Length3(t, "a_m");
  link.b = Length3(t, "b_m");
  t.Finish();
  return link;
}

ArmParams ReadArm(TomlReader& t) {
  ArmParams arm;
  arm.mount_angle = t.Number("mount_angle_deg") * kDegToRad;
  arm.b0 = Length3(t, "b0_m");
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
  t.AtMost("spin_inertia_kgm2", wheel.spin_inertia, kMaxInertia, "kg m^2");
  t.Finish();
  return wheel;
}

}  // namespace

InitialStateParams ReadInitialState(TomlReader& t, const RobotParams& robot) {
  InitialStateParams s;
  s.p_NC0 = Length3(t, "base_position_m");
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
    p.base_mass = Mass(base, "mass_kg");
    p.base_inertia = Inertia(base, "inertia_kgm2");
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

Robot LoadRobotSource(const std::string& source, std::vector<std::string>* texts) {
  if (source.ends_with(".urdf")) {
    const std::string& urdf_source = source;
    const std::string sidecar_source = SidecarPathOf(urdf_source);
    const std::string urdf_text = ReadSource(urdf_source);
    std::string sidecar_text;
    try {
      sidecar_text = ReadSource(sidecar_source);
    } catch (const InputError& e) {
      throw InputError(urdf_source + ": a URDF robot needs its sidecar " + sidecar_source +
                       " (base_link, the arms' end_link, wheels, initial_state; README \"Robots from URDF\"): " + e.what());
    }
    if (texts != nullptr) {
      texts->push_back(urdf_text);
      texts->push_back(sidecar_text);
    }
    return ParseUrdfRobot(urdf_text, sidecar_text, urdf_source, sidecar_source);
  }
  const std::string text = ReadSource(source);
  if (texts != nullptr) texts->push_back(text);
  return ParseRobot(text, source);
}

Robot LoadRobotFile(const std::string& source) { return LoadRobotSource(source, nullptr); }

std::string DefaultRobotText() { return ReadSource(kDefaultRobotSource); }

Robot DefaultRobot() { return LoadRobotFile(kDefaultRobotSource); }

}  // namespace dasr
