#include "support/mujoco_model.h"

#include <fmt/format.h>

#include <Eigen/Geometry>

namespace dasr::testing {
namespace {

constexpr double kRotorMass = 1e-3;  // [kg], taken from the base so the total is unchanged

std::string V3(const Eigen::Vector3d& v) { return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z()); }

std::string FullInertia(const Eigen::Matrix3d& I) {
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2),
                     I(1, 2));
}

Eigen::Matrix3d RotorInertia(const WheelParams& wheel) {
  const Eigen::Matrix3d aa = wheel.axis * wheel.axis.transpose();
  return wheel.spin_inertia * aa + 0.5 * wheel.spin_inertia * (Eigen::Matrix3d::Identity() - aa);
}

// One arm as nested bodies: body i's frame is L_i with its origin at joint J_i.
std::string Arm(const ArmParams& arm, char letter) {
  std::string open, close;
  const double half = 0.5 * arm.mount_angle;
  for (std::size_t i = 0; i < arm.links.size(); ++i) {
    const LinkParams& link = arm.links[i];
    Eigen::Vector3d pos;
    std::string quat = "1 0 0 0";
    if (i == 0) {
      pos = Eigen::AngleAxisd(arm.mount_angle, Eigen::Vector3d::UnitZ()) * arm.b0;
      quat = fmt::format("{:.17g} 0 0 {:.17g}", std::cos(half), std::sin(half));
    } else {
      pos = arm.links[i - 1].a + arm.links[i - 1].b;
    }
    open += fmt::format(
        "<body name=\"{}{}\" pos=\"{}\" quat=\"{}\">\n"
        "  <joint type=\"hinge\" axis=\"{}\" pos=\"0 0 0\"/>\n"
        "  <inertial pos=\"{}\" mass=\"{:.17g}\" fullinertia=\"{}\"/>\n",
        letter, i + 1, V3(pos), quat, V3(link.axis), V3(link.a), link.mass, FullInertia(link.inertia));
    if (letter == 'a' && i + 1 == arm.links.size()) open += fmt::format("  <site name=\"ee\" pos=\"{}\"/>\n", V3(link.a + link.b));
    close += "</body>\n";
  }
  return open + close;
}

}  // namespace

std::string MujocoModelXml(const Robot& robot) {
  const RobotParams& p = robot.params();
  double base_mass = p.base_mass;
  Eigen::Matrix3d base_inertia = p.base_inertia;
  std::string wheels;
  for (std::size_t k = 0; k < p.wheels.size(); ++k) {
    base_mass -= kRotorMass;
    base_inertia -= RotorInertia(p.wheels[k]);
    wheels += fmt::format(
        "<body name=\"w{}\" pos=\"0 0 0\">\n  <joint type=\"hinge\" axis=\"{}\" pos=\"0 0 0\"/>\n"
        "  <inertial pos=\"0 0 0\" mass=\"{:.17g}\" fullinertia=\"{}\"/>\n</body>\n",
        k + 1, V3(p.wheels[k].axis), kRotorMass, FullInertia(RotorInertia(p.wheels[k])));
  }
  return fmt::format(
      "<mujoco model=\"{}\">\n"
      "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      "<option gravity=\"0 0 0\"/>\n"
      "<worldbody>\n"
      "<body name=\"base\" pos=\"0 0 0\">\n"
      "<freejoint name=\"base\"/>\n"
      "<inertial pos=\"0 0 0\" mass=\"{:.17g}\" fullinertia=\"{}\"/>\n"
      "{}{}{}"
      "</body>\n</worldbody>\n</mujoco>\n",
      robot.name(), base_mass, FullInertia(base_inertia), Arm(p.mission_arm, 'a'), Arm(p.balance_arm, 'b'), wheels);
}

}  // namespace dasr::testing
