// Uses an installed dasr: the built-in robot, the S1 scenario and its initial end-effector
// position (paper eq. 32: [0.7864, 0.3012, 0.4807] m), and a Clopper-Pearson bound from analysis.
// Both include forms work: <dasr/...> and the code's own ("scenario/scenario_file.h").
#include <cstdio>

#include <dasr/analysis/statistics.h>
#include <dasr/common/version.h>
#include <dasr/robot/kinematics.h>
#include <dasr/robot/robot_file.h>

#include "scenario/scenario_file.h"

int main() {
  const dasr::Robot robot = dasr::DefaultRobot();
  const dasr::Scenario s1 = dasr::LoadScenario("S1");
  dasr::Kinematics kin(*s1.robot);
  const Eigen::Vector3d& p_NE = dasr::ComputeKinematics(*s1.robot, s1.initial, &kin).p_NE;
  std::printf("%s: robot %s, %.3f kg; S1 p_NE = [%.4f, %.4f, %.4f] m; 22 of 22: at least %.3f at 90%%\n", dasr::kVersionLine,
              robot.name().c_str(), robot.total_mass(), p_NE.x(), p_NE.y(), p_NE.z(), dasr::analysis::LowerBound(22, 22, 0.9));
  return 0;
}
