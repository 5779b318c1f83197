#include "properties/generators.h"

#include <Eigen/Geometry>

#include "robot/robot_file.h"

namespace dasr::properties {
namespace {

rc::Gen<Eigen::Vector3d> SmallVector(double max) {
  return rc::gen::apply([](double x, double y, double z) { return Eigen::Vector3d(x, y, z); }, InRange(-max, max),
                        InRange(-max, max), InRange(-max, max));
}

Eigen::Matrix3d Turn(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  return angle > 0 ? Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

}  // namespace

rc::Gen<double> InRange(double lo, double hi, int steps) {
  // At full size: rapidcheck scales inRange by the size, which would crowd early cases near lo.
  return rc::gen::map(rc::gen::resize(rc::kNominalSize, rc::gen::inRange(0, steps + 1)),
                      [lo, hi, steps](int i) { return lo + (hi - lo) * i / steps; });
}

rc::Gen<RobotParams> GenRobotParams() {
  return rc::gen::exec([] {
    RobotParams p = DefaultRobot().params();
    p.base_mass *= *InRange(0.7, 1.3);
    p.base_inertia = *InRange(0.7, 1.3) * p.base_inertia;
    for (ArmParams* arm : {&p.mission_arm, &p.balance_arm}) {
      for (LinkParams& link : arm->links) {
        link.mass *= *InRange(0.7, 1.3);
        link.a += *SmallVector(0.02);
        const Eigen::Matrix3d R = Turn(*SmallVector(0.3 / std::sqrt(3.0)));
        link.inertia = *InRange(0.7, 1.3) * (R * link.inertia * R.transpose());
        link.axis = (Turn(*SmallVector(0.05 / std::sqrt(3.0))) * link.axis).normalized();
      }
    }
    return p;
  });
}

rc::Gen<RobotState> GenState(const RobotParams& robot, bool near_singular) {
  return rc::gen::exec([robot, near_singular] {
    RobotState s{robot.initial_state.p_NC0, robot.initial_state.q_NB, robot.initial_state.theta_a,
                 robot.initial_state.theta_b};
    s.p_NC0 += *SmallVector(0.1);
    s.q_NB = Eigen::Quaterniond(Turn(*SmallVector(0.2))) * s.q_NB;
    for (Eigen::Index i = 0; i < s.theta_a.size(); ++i) s.theta_a[i] += *InRange(-0.4, 0.4);
    for (Eigen::Index i = 0; i < s.theta_b.size(); ++i) s.theta_b[i] += *InRange(-0.3, 0.3);
    if (near_singular && s.theta_a.size() >= 5) s.theta_a[4] = *InRange(-0.02, 0.02);
    return s;
  });
}

rc::Gen<Vector6d> GenGains() {
  return rc::gen::exec([] {
    Vector6d k;
    for (int i = 0; i < 6; ++i) k[i] = *InRange(0.5, 4.0);
    return k;
  });
}

}  // namespace dasr::properties

namespace dasr {

void showValue(const RobotParams& p, std::ostream& os) {
  const Eigen::IOFormat row(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", "; ", "", "", "[", "]");
  os << "robot: base mass " << p.base_mass << " kg, inertia " << p.base_inertia.format(row) << "\n";
  for (const auto* arm : {&p.mission_arm, &p.balance_arm}) {
    for (std::size_t i = 0; i < arm->links.size(); ++i) {
      const LinkParams& l = arm->links[i];
      os << (arm == &p.mission_arm ? "  mission" : "  balance") << " link " << i + 1 << ": mass " << l.mass
         << ", axis " << l.axis.transpose().format(row) << ", a " << l.a.transpose().format(row) << ", inertia "
         << l.inertia.format(row) << "\n";
    }
  }
}

void showValue(const RobotState& s, std::ostream& os) {
  const Eigen::IOFormat row(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", "; ", "", "", "[", "]");
  os << "state: p_NC0 " << s.p_NC0.transpose().format(row) << ", q_NB (w x y z) [" << s.q_NB.w() << ", " << s.q_NB.x()
     << ", " << s.q_NB.y() << ", " << s.q_NB.z() << "], theta_a " << s.theta_a.transpose().format(row) << ", theta_b "
     << s.theta_b.transpose().format(row);
}

}  // namespace dasr
