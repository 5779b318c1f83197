#include "math/damped_inverse.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cassert>
#include <cmath>
#include <numbers>

namespace dasr {

double DampingSquared(double sigma, bool smallest, const DampingOptions& options) {
  const double lm2 = options.lambda_m * options.lambda_m;
  switch (options.schedule) {
    case DampingSchedule::kPaperCosine:  // eq. (23)
      return sigma > options.xi ? 0.0 : (1.0 + std::cos(std::numbers::pi * sigma / options.xi)) * lm2 / 2.0;
    case DampingSchedule::kConstant:
      return lm2;
    case DampingSchedule::kSmallestOnly:
      if (!smallest || sigma >= options.xi) return 0.0;
      return (1.0 - (sigma / options.xi) * (sigma / options.xi)) * lm2;
  }
  return 0.0;
}

DampedInverseInfo ApplyDampedInverse(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                     SmallVector* y) {
  assert(A.rows() == x.size());
  DampedInverseInfo info;
  if (A.rows() == A.cols() && options.schedule != DampingSchedule::kConstant) {
    const Eigen::PartialPivLU<SmallMatrix> lu(A);
    const SmallMatrix A_inv = lu.inverse();
    const double bound = 1.0 / A_inv.norm();  // sigma_min >= 1 / |A^-1|_2 >= 1 / |A^-1|_F
    if (std::isfinite(bound) && bound > options.xi) {
      *y = A_inv * x;
      info.sigma_min = bound;
      return info;
    }
  }
  const Eigen::JacobiSVD<SmallMatrix> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  const Eigen::Index last = s.size() - 1;
  info.sigma_min = s[last];
  info.sigma_min_exact = true;
  const SmallVector ux = svd.matrixU().transpose() * x;
  SmallVector scaled(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double lambda2 = DampingSquared(s[i], i == last, options);
    info.damped = info.damped || lambda2 > 0.0;
    const double denominator = s[i] * s[i] + lambda2;
    scaled[i] = denominator > 0.0 ? s[i] / denominator * ux[i] : 0.0;  // sigma_i / (sigma_i^2 + lambda_i^2), E3
  }
  *y = svd.matrixV() * scaled;
  return info;
}

SmallVector SingularValues(const SmallMatrix& A) { return Eigen::JacobiSVD<SmallMatrix>(A).singularValues(); }

}  // namespace dasr
