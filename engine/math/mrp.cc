#include "math/mrp.h"

#include <cmath>

#include "math/so3.h"

namespace dasr {

Eigen::Vector3d MrpFromQuaternion(const Eigen::Quaterniond& q) {
  // The shadow-set switch (eq. 11): q and -q are one attitude; the one with w >= 0 has |sigma| <= 1.
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  return sign * q.vec() / (1.0 + sign * q.w());
}

Eigen::Vector3d MrpError(const Eigen::Quaterniond& q_desired, const Eigen::Quaterniond& q_actual) {
  return MrpFromQuaternion(q_desired.conjugate() * q_actual);
}

Eigen::Matrix3d MrpG(const Eigen::Vector3d& sigma) {
  return (1.0 - sigma.squaredNorm()) * Eigen::Matrix3d::Identity() + 2.0 * Skew(sigma) +
         2.0 * sigma * sigma.transpose();
}

Eigen::Matrix3d MrpGInverse(const Eigen::Vector3d& sigma) {
  const double s = 1.0 + sigma.squaredNorm();
  return MrpG(sigma).transpose() / (s * s);
}

double MrpAngle(const Eigen::Vector3d& sigma) { return 4.0 * std::atan(sigma.norm()); }

}  // namespace dasr
