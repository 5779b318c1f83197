#include "path/singular_crossing.h"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "robot/kinematics.h"

namespace dasr {

SingularFamily SingularFamilyFromName(const std::string& name) {
  if (name == "none") return SingularFamily::kNone;
  if (name == "wrist") return SingularFamily::kWrist;
  if (name == "elbow") return SingularFamily::kElbow;
  if (name == "shoulder") return SingularFamily::kShoulder;
  throw std::invalid_argument("unknown singular family " + name);
}

int SingularKeyJoint(SingularFamily family) {
  switch (family) {
    case SingularFamily::kWrist: return 4;
    case SingularFamily::kElbow: return 2;
    case SingularFamily::kShoulder: return 1;
    default: return -1;
  }
}

namespace {

// SingularMeasure with `kin` as scratch (one Kinematics serves a whole scan).
double Measure(const Robot& robot, const RobotState& state, SingularFamily family, Kinematics* scratch) {
  if (robot.num_joints(ArmId::kMission) < 6 || family == SingularFamily::kNone) return std::numeric_limits<double>::quiet_NaN();
  ComputeKinematics(robot, state, scratch);
  const Kinematics& kin = *scratch;
  auto body = [&robot](int j) { return robot.body_index(ArmId::kMission, j); };
  const Eigen::Vector3d w = kin.p_NJ[body(3)];  // wrist centre: joint 4 (links 4, 5 have no length)
  Eigen::MatrixXd J;
  if (family == SingularFamily::kWrist) {
    J.resize(3, 3);
    for (int k = 0; k < 3; ++k) J.col(k) = kin.z_N[body(3 + k)];
  } else {
    const int first = family == SingularFamily::kElbow ? 1 : 0;
    J.resize(3, 3 - first);
    for (int j = first; j < 3; ++j) J.col(j - first) = kin.z_N[body(j)].cross(w - kin.p_NJ[body(j)]);
  }
  return Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff();
}

}  // namespace

double SingularMeasure(const Robot& robot, const RobotState& state, SingularFamily family) {
  Kinematics kin(robot);
  return Measure(robot, state, family, &kin);
}

double SingularKeyJointValue(const Robot& robot, const RobotState& state, SingularFamily family) {
  const int k = SingularKeyJoint(family);
  if (k < 0 || robot.num_joints(ArmId::kMission) < 6) return std::numeric_limits<double>::quiet_NaN();
  RobotState probe = state;
  Kinematics kin(robot);
  auto measure = [&](double q) {
    probe.theta_a[k] = q;
    return Measure(robot, probe, family, &kin);
  };
  // Scan outwards from the current value for the nearest local minimum.
  const double q0 = state.theta_a[k], step = 0.005;
  double best = std::numeric_limits<double>::quiet_NaN();
  for (int i = 1; i * step <= std::numbers::pi && std::isnan(best); ++i) {
    for (double sign : {1.0, -1.0}) {
      const double q = q0 + sign * i * step;
      const double m = measure(q);
      if (m < measure(q - step) && m < measure(q + step)) {
        best = q;
        break;
      }
    }
  }
  if (std::isnan(best)) return best;
  // Golden-section refinement on [best - step, best + step].
  double a = best - step, b = best + step;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 60; ++i) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (measure(c) < measure(d)) b = d;
    else a = c;
  }
  return 0.5 * (a + b);
}

Eigen::VectorXd CrossingGoalJoints(const Robot& robot, const RobotState& initial, const Eigen::VectorXd& goal,
                                   SingularFamily family, double offset) {
  Eigen::VectorXd out = goal;
  const int k = SingularKeyJoint(family);
  if (k < 0) return out;
  out[k] = SingularKeyJointValue(robot, initial, family) + offset;
  return out;
}

}  // namespace dasr
