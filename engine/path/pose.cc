#include "path/pose.h"

#include "math/mrp.h"

namespace dasr {

Vector6d PoseError(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, const PoseAndTwist& desired) {
  Vector6d e;
  e << p - desired.p_NX, MrpError(desired.q_NX, q);
  return e;
}

Vector6d ErrorFeedbackTwist(const Eigen::Matrix3d& R_NX, const Vector6d& e, const Vector6d& gains) {
  const Eigen::Vector3d sigma = e.tail<3>();
  Vector6d out;
  out.head<3>() = gains.head<3>().cwiseProduct(e.head<3>());
  out.tail<3>() = 4.0 * R_NX * (MrpGInverse(sigma) * gains.tail<3>().cwiseProduct(sigma));  // E5
  return out;
}

double AttitudeErrorAngle(const Vector6d& e) { return MrpAngle(e.tail<3>()); }

}  // namespace dasr
