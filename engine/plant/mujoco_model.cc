#include "plant/mujoco_model.h"

#include <mujoco/mujoco.h>

#include <array>
#include <cctype>
#include <cstring>
#include <fmt/format.h>
#include <mutex>

#include <Eigen/Geometry>

#include "common/input_error.h"

namespace dasr {
namespace {

constexpr double kRotorMass = 1e-3;  // [kg], taken from the base so the total is unchanged

std::string V3(const Eigen::Vector3d& v) { return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z()); }

std::string FullInertia(const Eigen::Matrix3d& I) {
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2),
                     I(1, 2));
}

// One arm as nested bodies: body i's frame is L_i with its origin at joint J_i.
std::string Arm(const ArmParams& arm, char letter, double armature) {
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
        "  <joint name=\"{}{}\" type=\"hinge\" axis=\"{}\" pos=\"0 0 0\" armature=\"{:.17g}\"/>\n"
        "  <inertial pos=\"{}\" mass=\"{:.17g}\" fullinertia=\"{}\"/>\n",
        letter, i + 1, V3(pos), quat, letter, i + 1, V3(link.axis), armature, V3(link.a), link.mass,
        FullInertia(link.inertia));
    if (letter == 'a' && i + 1 == arm.links.size()) open += fmt::format("  <site name=\"ee\" pos=\"{}\"/>\n", V3(link.a + link.b));
    close += "</body>\n";
  }
  return open + close;
}

// The model, with the dynamic plant's actuators and options when `servo` is given.
std::string ModelXml(const Robot& robot, const ServoOptions* servo, double timestep) {
  const RobotParams& p = robot.params();
  double base_mass = p.base_mass;
  Eigen::Matrix3d base_inertia = p.base_inertia;
  std::string wheels;
  for (std::size_t k = 0; k < p.wheels.size(); ++k) {
    base_mass -= kRotorMass;
    base_inertia -= p.wheels[k].DiscInertia();
    wheels += fmt::format(
        "<body name=\"w{}\" pos=\"0 0 0\">\n  <joint name=\"w{}\" type=\"hinge\" axis=\"{}\" pos=\"0 0 0\"/>\n"
        "  <inertial pos=\"0 0 0\" mass=\"{:.17g}\" fullinertia=\"{}\"/>\n</body>\n",
        k + 1, k + 1, V3(p.wheels[k].axis), kRotorMass, FullInertia(p.wheels[k].DiscInertia()));
  }
  std::string option = "<option gravity=\"0 0 0\"/>\n", actuators, name = robot.name();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  double armature = 0.0;
  if (servo != nullptr) {
    static constexpr const char* kIntegrators[] = {"Euler", "RK4", "implicit"};
    option = fmt::format("<option gravity=\"0 0 0\" timestep=\"{:.17g}\" integrator=\"{}\"/>\n", timestep,
                         kIntegrators[static_cast<int>(servo->integrator)]);
    armature = servo->rotor_inertia * servo->gear_ratio * servo->gear_ratio;
    auto servo_xml = [](const std::string& joint, double kv, double limit) {
      const std::string range = limit > 0.0 ? fmt::format(" forcelimited=\"true\" forcerange=\"{:.17g} {:.17g}\"", -limit, limit) : "";
      return fmt::format("<velocity name=\"{}\" joint=\"{}\" kv=\"{:.17g}\"{}/>\n", joint, joint, kv, range);
    };
    actuators = "<actuator>\n";
    for (std::size_t i = 0; i < p.mission_arm.links.size(); ++i) {
      actuators += servo_xml(fmt::format("a{}", i + 1), servo->gain, servo->joint_torque_limit);
    }
    for (std::size_t i = 0; i < p.balance_arm.links.size(); ++i) {
      actuators += servo_xml(fmt::format("b{}", i + 1), servo->gain, servo->joint_torque_limit);
    }
    for (std::size_t k = 0; k < p.wheels.size(); ++k) {
      actuators += servo_xml(fmt::format("w{}", k + 1), servo->wheel_gain, servo->wheel_torque_limit);
    }
    actuators += "</actuator>\n";
  }
  return fmt::format(
      "<mujoco model=\"{}\">\n"
      "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      "{}"
      "<worldbody>\n"
      "<body name=\"base\" pos=\"0 0 0\">\n"
      "<freejoint name=\"base\"/>\n"
      "<inertial pos=\"0 0 0\" mass=\"{:.17g}\" fullinertia=\"{}\"/>\n"
      "{}{}{}"
      "</body>\n</worldbody>\n{}</mujoco>\n",
      name, option, base_mass, FullInertia(base_inertia), Arm(p.mission_arm, 'a', armature),
      Arm(p.balance_arm, 'b', armature), wheels, actuators);
}

}  // namespace

std::string MujocoModelXml(const Robot& robot) { return ModelXml(robot, nullptr, 0.0); }

std::string MujocoModelXml(const Robot& robot, const ServoOptions& servo, double timestep) {
  return ModelXml(robot, &servo, timestep);
}

void SetMujocoPositions(const RobotState& state, double* qpos) {
  for (int i = 0; i < 3; ++i) qpos[i] = state.p_NC0[i];
  qpos[3] = state.q_NB.w();
  qpos[4] = state.q_NB.x();
  qpos[5] = state.q_NB.y();
  qpos[6] = state.q_NB.z();
  const Eigen::Index n_a = state.theta_a.size();
  for (Eigen::Index i = 0; i < n_a; ++i) qpos[7 + i] = state.theta_a[i];
  for (Eigen::Index i = 0; i < state.theta_b.size(); ++i) qpos[7 + n_a + i] = state.theta_b[i];
}

MujocoModel CompileMujocoModel(const std::string& xml, const std::string& what) {
  static std::mutex compiler;
  constexpr const char* kFile = "dasr_robot.xml";
  MujocoModel out{{nullptr, mj_deleteModel}, {nullptr, mj_deleteData}};
  std::array<char, 1000> error{};
  {
    const std::lock_guard<std::mutex> lock(compiler);
    auto vfs = std::make_unique<mjVFS>();  // about 2 MB: not on the stack
    mj_defaultVFS(vfs.get());
    if (mj_makeEmptyFileVFS(vfs.get(), kFile, static_cast<int>(xml.size())) != 0) {
      throw InputError(what + ": MuJoCo's virtual file system refused the model");
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kFile)], xml.data(), xml.size());
    out.model.reset(mj_loadXML(kFile, vfs.get(), error.data(), static_cast<int>(error.size())));
    mj_deleteVFS(vfs.get());
  }
  if (out.model == nullptr) throw InputError(what + ": MuJoCo rejected the model: " + error.data());
  out.data.reset(mj_makeData(out.model.get()));
  if (out.data == nullptr) throw InputError(what + ": MuJoCo could not allocate the model's data");
  return out;
}

}  // namespace dasr
