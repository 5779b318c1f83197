#include "robot/summary.h"

#include <fmt/format.h>
#include <numbers>

#include "math/so3.h"
#include "robot/kinematics.h"

namespace dasr {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Paper eqs. (32)-(33).
const Eigen::Vector3d kPaperP_e0(0.7864, 0.3012, 0.4807);
const Eigen::Vector3d kPaperPhi_e0_deg(0.0, -23.75, 179.0);

std::string Vec(const Eigen::Vector3d& v, int precision) {
  return fmt::format("[{:.{}f}, {:.{}f}, {:.{}f}]", v.x(), precision, v.y(), precision, v.z(), precision);
}

}  // namespace

std::string FormatRobotSummary(const Robot& robot, const std::string& source, bool paper_column) {
  std::string out = fmt::format("robot {} ({})\n", robot.name(), source);
  out += fmt::format("  {:<22} {:>9.3f} kg\n", "base", robot.body_mass(0));
  for (ArmId id : {ArmId::kMission, ArmId::kBalance}) {
    const char* arm = id == ArmId::kMission ? "mission_arm" : "balance_arm";
    for (int i = 0; i < robot.num_joints(id); ++i) {
      out += fmt::format("  {:<22} {:>9.3f} kg\n", fmt::format("{} link {}", arm, i + 1),
                         robot.body_mass(robot.body_index(id, i)));
    }
  }
  out += fmt::format("  {:<22} {:>9.3f} kg{}\n", "total", robot.total_mass(), paper_column ? "   (paper: 438)" : "");
  out += fmt::format("  reaction wheels: {}", robot.num_wheels());
  for (const WheelParams& w : robot.params().wheels) {
    out += fmt::format("  [axis {} in B, {:.3g} kg m^2]", Vec(w.axis, 0), w.spin_inertia);
  }
  out += "\n";

  Kinematics kin(robot);
  ComputeKinematics(robot, RobotState::Initial(robot), &kin);
  const Eigen::Vector3d phi_deg = EulerFromRotation(kin.R_NE) * kRadToDeg;
  out += "initial end-effector pose (Euler angles: R = Rz(phi3) Ry(phi2) Rx(phi1))\n";
  if (!paper_column) {
    out += fmt::format("  position P_e0   [m]   {}\n", Vec(kin.p_NE, 6));
    out += fmt::format("  attitude phi_e0 [deg] {}\n", Vec(phi_deg, 4));
    return out;
  }
  Eigen::Vector3d dphi = phi_deg - kPaperPhi_e0_deg;
  for (int i = 0; i < 3; ++i) dphi[i] = std::remainder(dphi[i], 360.0);
  out += fmt::format("  {:<22} {:<34} {}\n", "", "dasr", "paper (eqs. 32-33)");
  out += fmt::format("  {:<22} {:<34} {}\n", "position P_e0 [m]", Vec(kin.p_NE, 6), Vec(kPaperP_e0, 4));
  out += fmt::format("  {:<22} {:<34} {}\n", "attitude phi_e0 [deg]", Vec(phi_deg, 4), Vec(kPaperPhi_e0_deg, 2));
  out += fmt::format("  difference: |dP| = {:.2e} m, max |dphi| = {:.2e} deg\n", (kin.p_NE - kPaperP_e0).norm(),
                     dphi.cwiseAbs().maxCoeff());
  return out;
}

}  // namespace dasr
