#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dasr {

/// Modified Rodrigues parameters of the attitude error q_e = q_d^-1 (x) q (paper eqs. 9-10), with
/// q_e's sign chosen so that its scalar part is >= 0: that takes the shadow set (eq. 11)
/// automatically and keeps |sigma| <= 1 (REFERENCE.md).
Eigen::Vector3d MrpError(const Eigen::Quaterniond& q_desired, const Eigen::Quaterniond& q_actual);

/// The MRP of a unit quaternion, switched to the shadow set when |sigma| > 1.
Eigen::Vector3d MrpFromQuaternion(const Eigen::Quaterniond& q);

/// eq. (13): G(sigma) = (1 - sigma^T sigma) I + 2 [sigma]x + 2 sigma sigma^T, with
/// sigma_dot = 1/4 G(sigma) w for w in the moving frame (ERRATA E5).
Eigen::Matrix3d MrpG(const Eigen::Vector3d& sigma);

/// eq. (14): G(sigma)^-1 = G(sigma)^T / (1 + sigma^T sigma)^2.
Eigen::Matrix3d MrpGInverse(const Eigen::Vector3d& sigma);

/// The rotation angle [rad] that sigma represents: 4 atan |sigma|.
double MrpAngle(const Eigen::Vector3d& sigma);

}  // namespace dasr
