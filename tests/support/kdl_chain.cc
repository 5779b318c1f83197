#include "support/kdl_chain.h"

#include <Eigen/Geometry>

namespace dasr::testing {

KDL::Chain MissionArmChain(const Robot& robot, const RobotState& state) {
  const ArmParams& arm = robot.arm(ArmId::kMission);
  const Eigen::Matrix3d R_NM =
      state.q_NB.normalized().toRotationMatrix() * Eigen::AngleAxisd(arm.mount_angle, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d p_NJ1 = state.p_NC0 + R_NM * arm.b0;
  KDL::Rotation rotation(R_NM(0, 0), R_NM(0, 1), R_NM(0, 2), R_NM(1, 0), R_NM(1, 1), R_NM(1, 2), R_NM(2, 0),
                         R_NM(2, 1), R_NM(2, 2));
  KDL::Chain chain;
  chain.addSegment(KDL::Segment("mount", KDL::Joint(KDL::Joint::Fixed),
                                KDL::Frame(rotation, KDL::Vector(p_NJ1.x(), p_NJ1.y(), p_NJ1.z()))));
  for (const LinkParams& link : arm.links) {
    const Eigen::Vector3d tip = link.a + link.b;
    chain.addSegment(KDL::Segment(
        KDL::Joint(KDL::Vector::Zero(), KDL::Vector(link.axis.x(), link.axis.y(), link.axis.z()), KDL::Joint::RotAxis),
        KDL::Frame(KDL::Vector(tip.x(), tip.y(), tip.z()))));
  }
  return chain;
}

}  // namespace dasr::testing
