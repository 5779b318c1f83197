#include "planner/sdls.h"

#include <Eigen/SVD>
#include <cassert>
#include <limits>

namespace dasr {
namespace {

// Scales w so that its largest |entry| is at most d (Buss & Kim's ClampMaxAbs).
SmallVector ClampMaxAbs(const SmallVector& w, double d, bool* clamped) {
  const double m = w.cwiseAbs().maxCoeff();
  if (m <= d) return w;
  *clamped = true;
  return w * (d / m);
}

}  // namespace

SmallVector ApplySdls(const SmallMatrix& J, const SmallVector& x, double h, double gamma_max,
                      DampedInverseInfo* info) {
  assert(J.rows() == 6);
  if (!J.allFinite() || !x.allFinite()) {  // an SVD of NaNs may never converge
    info->sigma_min = std::numeric_limits<double>::quiet_NaN();
    return SmallVector::Constant(J.cols(), std::numeric_limits<double>::quiet_NaN());
  }
  const Eigen::JacobiSVD<SmallMatrix> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  info->sigma_min = s[s.size() - 1];
  info->sigma_min_exact = true;
  info->damped = false;
  SmallVector rho(J.cols());
  for (Eigen::Index j = 0; j < J.cols(); ++j) rho[j] = J.col(j).head<3>().norm() + J.col(j).tail<3>().norm();
  const SmallVector e = x * h;
  SmallVector step = SmallVector::Zero(J.cols());
  const double tiny = 1e-12 * s[0];
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!(s[i] > tiny)) continue;
    const auto u = svd.matrixU().col(i);
    const SmallVector v = svd.matrixV().col(i);
    const double alpha = u.dot(e);
    const double N = u.head<3>().norm() + u.tail<3>().norm();
    const double M = v.cwiseAbs().dot(rho) / s[i];
    const double gamma = std::min(1.0, N / M) * gamma_max;
    step += ClampMaxAbs(v * (alpha / s[i]), gamma, &info->damped);
  }
  return ClampMaxAbs(step, gamma_max, &info->damped) / h;
}

}  // namespace dasr
