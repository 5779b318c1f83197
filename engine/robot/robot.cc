#include "robot/robot.h"

#include <cstdio>
#include <cstdlib>

namespace dasr {
namespace {

// Always-on demand (tier 2): a broken invariant of validated input is a programming error.
void Demand(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "dasr: broken invariant in Robot: %s\n", what);
    std::abort();
  }
}

}  // namespace

Robot::Robot(RobotParams params) : params_(std::move(params)) {
  const int na = num_joints(ArmId::kMission);
  const int nb = num_joints(ArmId::kBalance);
  Demand(na >= 1 && nb >= 1, "each arm has at least one link");
  Demand(params_.base_mass > 0.0, "base mass > 0");
  Demand(params_.initial_state.theta_a.size() == na, "initial mission joints match the arm");
  Demand(params_.initial_state.theta_b.size() == nb, "initial balance joints match the arm");
  num_bodies_ = 1 + na + nb;
  num_velocities_ = 6 + na + nb + num_wheels();
  total_mass_ = params_.base_mass;
  for (const ArmParams* arm : {&params_.mission_arm, &params_.balance_arm}) {
    for (const LinkParams& link : arm->links) {
      Demand(link.mass > 0.0, "link mass > 0");
      Demand(std::abs(link.axis.norm() - 1.0) < 1e-12, "joint axis is unit length");
      total_mass_ += link.mass;
    }
  }
  for (const WheelParams& wheel : params_.wheels) {
    Demand(std::abs(wheel.axis.norm() - 1.0) < 1e-12, "wheel axis is unit length");
  }
  params_.initial_state.q_NB.normalize();
  body_mass_.push_back(params_.base_mass);
  body_inertia_.push_back(params_.base_inertia);
  for (const ArmParams* arm : {&params_.mission_arm, &params_.balance_arm}) {
    for (const LinkParams& link : arm->links) {
      body_mass_.push_back(link.mass);
      body_inertia_.push_back(link.inertia);
    }
  }
  R_BM_[0] = Eigen::AngleAxisd(params_.mission_arm.mount_angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  R_BM_[1] = Eigen::AngleAxisd(params_.balance_arm.mount_angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace dasr
