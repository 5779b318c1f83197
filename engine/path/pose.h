#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot/state.h"

namespace dasr {

/// A pose of a frame X in N with its twist: position [m], attitude, linear velocity [m/s] and
/// angular velocity [rad/s], all in N.
struct PoseAndTwist {
  Eigen::Vector3d p_NX = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_NX = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_NX = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_NX = Eigen::Vector3d::Zero();
};

/// The pose error e = [p - p_d; sigma] of paper eqs. (7) and (10), sigma the MRP of q_d^-1 q.
Vector6d PoseError(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, const PoseAndTwist& desired);

/// J_e^-1 k e with J_e = blkdiag(I, 1/4 G(sigma) R_NX^T) (ERRATA E5) and k = diag(gains):
/// [k_p e_p; 4 R_NX G(sigma)^-1 k_q sigma], a twist in N. With all angular velocities in N this is
/// the feedback term of eqs. (21) and (25).
Vector6d ErrorFeedbackTwist(const Eigen::Matrix3d& R_NX, const Vector6d& e, const Vector6d& gains);

/// Angle [rad] of the attitude part of a pose error: 4 atan |sigma|.
double AttitudeErrorAngle(const Vector6d& e);

}  // namespace dasr
