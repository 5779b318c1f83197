#include "math/damped_inverse.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cassert>
#include <cmath>
#include <limits>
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

namespace {

// y = A^-1 x if 1 / |A^-1|_F > xi, a lower bound on sigma_min (sigma_min = 1 / |A^-1|_2 >= 1 / |A^-1|_F),
// so that no singular value would be damped. Fixed sizes for the common 3x3 and 6x6 blocks.
template <int N>
bool FixedInverse(const SmallMatrix& A, const SmallVector& x, double xi, SmallVector* y, double* bound) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix A_inv = Matrix(A).inverse();
  *bound = 1.0 / A_inv.norm();
  if (!(std::isfinite(*bound) && *bound > xi)) return false;
  *y = A_inv * Eigen::Matrix<double, N, 1>(x);
  return true;
}

bool InverseIfFarFromSingular(const SmallMatrix& A, const SmallVector& x, double xi, SmallVector* y, double* bound) {
  if (A.rows() == 3) return FixedInverse<3>(A, x, xi, y, bound);
  if (A.rows() == 6) return FixedInverse<6>(A, x, xi, y, bound);
  const SmallMatrix A_inv = Eigen::PartialPivLU<SmallMatrix>(A).inverse();
  *bound = 1.0 / A_inv.norm();
  if (!(std::isfinite(*bound) && *bound > xi)) return false;
  *y = A_inv * x;
  return true;
}

}  // namespace

DampedInverseInfo ApplyDampedInverse(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                     SmallVector* y) {
  assert(A.rows() == x.size());
  DampedInverseInfo info;
  if (!A.allFinite() || !x.allFinite()) {  // an SVD of NaNs may never converge: report, do not hang
    *y = SmallVector::Constant(A.cols(), std::numeric_limits<double>::quiet_NaN());
    info.sigma_min = std::numeric_limits<double>::quiet_NaN();
    return info;
  }
  if (A.rows() == A.cols() && options.schedule != DampingSchedule::kConstant) {
    if (InverseIfFarFromSingular(A, x, options.xi, y, &info.sigma_min)) return info;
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
