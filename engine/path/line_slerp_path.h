#pragma once

#include "path/pose.h"

namespace dasr {

/// REFERENCE.md's desired path: a straight line in position and a constant-axis rotation (slerp,
/// the short way) in attitude from `start` to `goal`, time-scaled by the quintic
/// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = t / duration, and held still after `duration`.
/// Velocities are the exact time derivatives. Immutable; thread-safe.
class LineSlerpPath {
 public:
  LineSlerpPath(const Eigen::Vector3d& p_start, const Eigen::Quaterniond& q_start, const Eigen::Vector3d& p_goal,
                const Eigen::Quaterniond& q_goal, double duration);

  /// The desired pose and twist at time t [s] (t < 0 gives the start, t > duration the goal).
  PoseAndTwist At(double t) const;

 private:
  Eigen::Vector3d p_start_, delta_p_;
  Eigen::Quaterniond q_start_;
  Eigen::Vector3d axis_;  // rotation axis in the start frame (= in N, R_N,start axis, after rotation)
  double angle_;
  double duration_;
};

/// s(tau) and ds/dtau of the quintic time scaling, tau clamped to [0, 1].
void QuinticScaling(double tau, double* s, double* ds_dtau);

}  // namespace dasr
