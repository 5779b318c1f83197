#include "path/line_slerp_path.h"

#include <algorithm>

namespace dasr {

void QuinticScaling(double tau, double* s, double* ds_dtau) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t2 = tau * tau, t3 = t2 * tau;
  *s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
  *ds_dtau = 30.0 * t2 * (1.0 - 2.0 * tau + t2);
}

LineSlerpPath::LineSlerpPath(const Eigen::Vector3d& p_start, const Eigen::Quaterniond& q_start,
                             const Eigen::Vector3d& p_goal, const Eigen::Quaterniond& q_goal, double duration)
    : p_start_(p_start), delta_p_(p_goal - p_start), q_start_(q_start.normalized()), duration_(duration) {
  Eigen::Quaterniond q_rel = q_start_.conjugate() * q_goal.normalized();
  if (q_rel.w() < 0.0) q_rel.coeffs() = -q_rel.coeffs();  // the short way
  const Eigen::AngleAxisd aa(q_rel);
  angle_ = aa.angle();
  axis_ = angle_ > 0.0 ? aa.axis() : Eigen::Vector3d::UnitX();
}

PoseAndTwist LineSlerpPath::At(double t) const {
  double s = 0.0, ds_dtau = 0.0;
  QuinticScaling(t / duration_, &s, &ds_dtau);
  const double s_dot = (t > 0.0 && t < duration_) ? ds_dtau / duration_ : 0.0;
  PoseAndTwist out;
  out.p_NX = p_start_ + s * delta_p_;
  out.v_NX = s_dot * delta_p_;
  out.q_NX = q_start_ * Eigen::Quaterniond(Eigen::AngleAxisd(s * angle_, axis_));
  // The axis is fixed in the start frame and in every frame along the way: w in N = R_N,start axis.
  out.w_NX = (s_dot * angle_) * (q_start_ * axis_);
  return out;
}

}  // namespace dasr
