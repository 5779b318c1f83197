#include "math/so3.h"

#include <algorithm>
#include <cmath>

namespace dasr {

Eigen::Matrix3d RotationAboutAxis(const Eigen::Vector3d& axis, double c, double s) {
  return c * Eigen::Matrix3d::Identity() + s * Skew(axis) + (1.0 - c) * (axis * axis.transpose());
}

Eigen::Matrix3d RotationFromEuler(const Eigen::Vector3d& phi) {
  return (Eigen::AngleAxisd(phi.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(phi.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d EulerFromRotation(const Eigen::Matrix3d& R) {
  // R(2,0) = -sin(phi2), R(2,1) = cos(phi2) sin(phi1), R(1,0) = cos(phi2) sin(phi3).
  const double phi2 = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double phi1 = std::atan2(R(2, 1), R(2, 2));
  const double phi3 = std::atan2(R(1, 0), R(0, 0));
  return {phi1, phi2, phi3};
}

}  // namespace dasr
