// RobotUrdf and its sidecar (robot/urdf_file.h): any dasr robot written as URDF that
// ParseUrdfRobot reads back.
#include <filesystem>
#include <fmt/format.h>
#include <numbers>

#include "common/input_error.h"
#include "common/markup_escape.h"
#include "common/write_file.h"
#include "math/inertia.h"
#include "math/so3.h"
#include "robot/urdf_file.h"

namespace dasr {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::string N(double x) { return fmt::format("{:.17g}", x); }
std::string V3(const Eigen::Vector3d& v) { return N(v.x()) + " " + N(v.y()) + " " + N(v.z()); }

std::string Inertial(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& I) {
  return fmt::format(
      "    <inertial>\n"
      "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n"
      "      <mass value=\"{}\"/>\n"
      "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n"
      "    </inertial>\n",
      V3(com), N(mass), N(I(0, 0)), N(I(0, 1)), N(I(0, 2)), N(I(1, 1)), N(I(1, 2)), N(I(2, 2)));
}

std::string Joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const Eigen::Vector3d& xyz, const std::string& rpy, const Eigen::Vector3d* axis) {
  std::string text = fmt::format(
      "  <joint name=\"{}\" type=\"{}\">\n"
      "    <parent link=\"{}\"/>\n"
      "    <child link=\"{}\"/>\n"
      "    <origin xyz=\"{}\" rpy=\"{}\"/>\n",
      name, type, parent, child, V3(xyz), rpy);
  if (axis != nullptr) text += fmt::format("    <axis xyz=\"{}\"/>\n", V3(*axis));
  return text + "  </joint>\n";
}

// One arm: a massless mount link turned by the mount angle, links x1..xn with frames L_i at J_i, and
// the end link x_ee at the point after the last b.
std::string ArmUrdf(const ArmParams& arm, char x) {
  const std::string mount = fmt::format("{}_mount", x);
  std::string text = Joint(mount, "fixed", "base", mount, Eigen::Vector3d::Zero(), "0 0 " + N(arm.mount_angle), nullptr);
  text += fmt::format("  <link name=\"{}\"/>\n", mount);
  std::string parent = mount;
  Eigen::Vector3d origin = arm.b0;
  for (std::size_t i = 0; i < arm.links.size(); ++i) {
    const LinkParams& link = arm.links[i];
    const std::string name = fmt::format("{}{}", x, i + 1);
    text += Joint(name, "continuous", parent, name, origin, "0 0 0", &link.axis);
    text += fmt::format("  <link name=\"{}\">\n{}  </link>\n", name, Inertial(link.mass, link.a, link.inertia));
    parent = name;
    origin = link.a + link.b;
  }
  const std::string end = fmt::format("{}_ee", x);
  text += Joint(end, "fixed", parent, end, origin, "0 0 0", nullptr);
  return text + fmt::format("  <link name=\"{}\"/>\n", end);
}

// TOML's float: the shortest text that reads back as the same double, with a point or an exponent.
std::string TomlNumber(double x) {
  std::string text = fmt::format("{}", x == 0.0 ? 0.0 : x);  // no "-0"
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

std::string TomlArray(const Eigen::VectorXd& v) {
  std::string text;
  for (Eigen::Index i = 0; i < v.size(); ++i) text += (i == 0 ? "" : ", ") + TomlNumber(v[i]);
  return "[" + text + "]";
}

}  // namespace

std::string RobotUrdf(const Robot& robot) {
  const RobotParams& p = robot.params();
  // The wheels' links are massless thin discs; the base link has the rest of the locked-wheel inertia,
  // which must itself be physical for other URDF tools.
  Eigen::Matrix3d base_inertia = p.base_inertia;
  for (const WheelParams& wheel : p.wheels) base_inertia -= wheel.DiscInertia();
  Eigen::Vector3d moments;
  if (CheckInertia(base_inertia, &moments) != InertiaProblem::kNone) {
    throw InputError(fmt::format("robot {}: cannot be written as URDF: its base inertia less its wheels' (thin discs) has principal "
                                 "moments {:g}, {:g}, {:g}, not a body's",
                                 robot.name(), moments[0], moments[1], moments[2]));
  }
  std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<!-- A dasr robot, written by RobotUrdf (engine/robot/urdf_file.h); dasr reads it with its sidecar\n"
      "     (this file's name with .dasr.toml for .urdf: base link, end links, wheels, initial state).\n"
      "     Frames: the base link's origin is the base centre of mass C0; each arm hangs on a massless\n"
      "     fixed mount link turned by the arm's mount angle about z; link frames are dasr's L_i with their\n"
      "     origins at the joints; a_ee is the end-effector frame E. Wheels (ERRATA G6) are massless thin\n"
      "     discs (spin inertia about the axis, half of it across); the base link has the locked-wheel\n"
      "     base inertia minus those.\n"
      "     SI units: m, kg, kg m^2, rad. -->\n";
  text += fmt::format("<robot name=\"{}\">\n", HtmlEscape(robot.name()));
  text += fmt::format("  <link name=\"base\">\n{}  </link>\n", Inertial(p.base_mass, Eigen::Vector3d::Zero(), base_inertia));
  text += ArmUrdf(p.mission_arm, 'a');
  text += ArmUrdf(p.balance_arm, 'b');
  for (std::size_t k = 0; k < p.wheels.size(); ++k) {
    const WheelParams& wheel = p.wheels[k];
    const std::string name = fmt::format("w{}", k + 1);
    text += Joint(name, "continuous", "base", name, Eigen::Vector3d::Zero(), "0 0 0", &wheel.axis);
    text += fmt::format("  <link name=\"{}\">\n{}  </link>\n", name,
                        Inertial(0.0, Eigen::Vector3d::Zero(), wheel.DiscInertia()));
  }
  return text + "</robot>\n";
}

std::string RobotUrdfSidecar(const Robot& robot, const std::string& urdf_file_name) {
  const RobotParams& p = robot.params();
  std::string file_name = urdf_file_name;
  for (char& c : file_name) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::string wheels;
  for (std::size_t k = 0; k < p.wheels.size(); ++k) wheels += fmt::format("{}\"w{}\"", k == 0 ? "" : ", ", k + 1);
  const InitialStateParams& s = p.initial_state;
  const Eigen::Vector3d euler_deg = EulerFromRotation(s.q_NB.normalized().toRotationMatrix()) / kDegToRad;
  return fmt::format(
      "# The sidecar of {0}: what dasr needs that a URDF does not say (README \"Robots from URDF\").\n"
      "# Written by RobotUrdfSidecar (engine/robot/urdf_file.h); the robot's name is {0}'s <robot name>.\n"
      "base_link = \"base\"\n"
      "# Reaction wheels (ERRATA G6): joints on the base whose links, locked, belong to the base's inertia.\n"
      "wheels = [{1}]\n"
      "\n"
      "[mission_arm]\n"
      "end_link = \"a_ee\"  # the end-effector frame E\n"
      "\n"
      "[balance_arm]\n"
      "end_link = \"b_ee\"\n"
      "\n"
      "# Euler angles as R = Rz(phi3) Ry(phi2) Rx(phi1) (ERRATA G2).\n"
      "[initial_state]\n"
      "base_position_m = {2}\n"
      "base_attitude_euler_deg = {3}\n"
      "mission_arm_joints_rad = {4}\n"
      "balance_arm_joints_rad = {5}\n",
      file_name, wheels, TomlArray(s.p_NC0), TomlArray(euler_deg), TomlArray(s.theta_a), TomlArray(s.theta_b));
}

void WriteRobotUrdf(const Robot& robot, const std::string& urdf_path) {
  if (!urdf_path.ends_with(".urdf")) throw InputError(urdf_path + ": a URDF robot's file name must end in .urdf");
  const std::string urdf_text = RobotUrdf(robot);
  const std::string sidecar_text = RobotUrdfSidecar(robot, std::filesystem::path(urdf_path).filename().string());
  WriteFileAtomically(urdf_path, urdf_text);
  WriteFileAtomically(SidecarPathOf(urdf_path), sidecar_text);
}

}  // namespace dasr
