#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace dasr {

/// [v]x: the matrix with Skew(v) * u == v.cross(u).
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

/// Inverse of Skew applied to the skew-symmetric part of S.
inline Eigen::Vector3d Vee(const Eigen::Matrix3d& S) {
  return 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

/// Rotation by `angle` [rad] about the unit vector `axis`.
inline Eigen::Matrix3d RotationAboutAxis(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

/// Rot(axis, angle) for the unit vector `axis` from c = cos(angle) and s = sin(angle): Rodrigues'
/// matrix c 1 + s [u]x + (1 - c) u u^T.
Eigen::Matrix3d RotationAboutAxis(const Eigen::Vector3d& axis, double c, double s);

/// *out = R Rot(axis, angle) for the unit vector `axis`, from c = cos(angle) and s = sin(angle): for a
/// coordinate axis (the paper robot's joints) only the two columns across it turn, R e_i stays; any
/// other axis goes through Rodrigues' matrix. `out` must not be `R`. Written in place, column by
/// column: a Matrix3d returned by value and copied on is stored and reloaded in pieces of different
/// widths, which stalls store forwarding (a third of the kinematics sweep's time, measured).
inline void TurnAboutOwnAxis(const Eigen::Matrix3d& R, const Eigen::Vector3d& axis, double c, double s,
                             Eigen::Matrix3d* out) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (axis[i] == 1.0 && axis[j] == 0.0 && axis[k] == 0.0) {
      out->col(i) = R.col(i);
      out->col(j) = c * R.col(j) + s * R.col(k);
      out->col(k) = c * R.col(k) - s * R.col(j);
      return;
    }
  }
  out->noalias() = R * RotationAboutAxis(axis, c, s);
}

/// R = Rz(phi3) Ry(phi2) Rx(phi1) for phi = [phi1, phi2, phi3] in rad (REFERENCE.md, ERRATA G2).
Eigen::Matrix3d RotationFromEuler(const Eigen::Vector3d& phi);

/// Inverse of RotationFromEuler with phi2 in [-pi/2, pi/2] and phi1, phi3 in (-pi, pi].
Eigen::Vector3d EulerFromRotation(const Eigen::Matrix3d& R);

}  // namespace dasr
