#include "math/damped_inverse.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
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

// A^-1 by Gauss-Jordan elimination with partial pivoting, on the stack: for 6x6 a fraction of
// PartialPivLU::inverse(), which goes through Eigen's blocked triangular solves. A zero pivot (A
// singular) gives infinities, so that the caller's bound is not finite.
template <int N>
Eigen::Matrix<double, N, N> GaussJordanInverse(const SmallMatrix& A_in) {
  Eigen::Matrix<double, N, N> A = A_in;
  Eigen::Matrix<double, N, N> X = Eigen::Matrix<double, N, N>::Identity();
  for (int k = 0; k < N; ++k) {
    int pivot = k;
    for (int i = k + 1; i < N; ++i) {
      if (std::abs(A(i, k)) > std::abs(A(pivot, k))) pivot = i;
    }
    A.row(k).swap(A.row(pivot));
    X.row(k).swap(X.row(pivot));
    const double scale = 1.0 / A(k, k);
    A.row(k) *= scale;
    X.row(k) *= scale;
    for (int i = 0; i < N; ++i) {
      if (i == k) continue;
      const double factor = A(i, k);
      A.row(i) -= factor * A.row(k);
      X.row(i) -= factor * X.row(k);
    }
  }
  return X;
}

// y = A^-1 x if 1 / |A^-1|_F > xi, a lower bound on sigma_min (sigma_min = 1 / |A^-1|_2 >= 1 / |A^-1|_F),
// so that no singular value would be damped. Fixed sizes for the common 3x3 and 6x6 blocks.
template <int N>
bool FixedInverse(const SmallMatrix& A, const SmallVector& x, double xi, SmallVector* y, double* bound) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix A_inv = N <= 4 ? Matrix(A).inverse() : GaussJordanInverse<N>(A);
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

// The Gram route below serves only when its error estimate, relative to |y|, is at most this:
// eps (1 + L) sigma_max^2 / min_i (sigma_i^2 + lambda_i^2), L a bound on |d lambda^2 / d sigma^2|.
// The measured differences from the SVD stay two orders below the estimate (damped_inverse_test).
constexpr double kMaxGramErrorEstimate = 1e-11;

// A bound on |d lambda^2 / d sigma^2| of the schedule, for sigma below xi (zero above it).
double DampingSlopeBound(const DampingOptions& options) {
  const double lm2_over_xi2 = options.lambda_m * options.lambda_m / (options.xi * options.xi);
  switch (options.schedule) {
    case DampingSchedule::kPaperCosine:  // |pi lambda_m^2 sin(pi s / xi) / (4 xi s)| <= pi^2 lambda_m^2 / (4 xi^2)
      return std::numbers::pi * std::numbers::pi / 4.0 * lm2_over_xi2;
    case DampingSchedule::kConstant:
      return 0.0;
    case DampingSchedule::kSmallestOnly:
      return lm2_over_xi2;
  }
  return 0.0;
}

// y = V diag(1 / (sigma_i^2 + lambda_i^2)) V^T A^T x from G = A^T A = V S^2 V^T, for a square A:
// the same map as the SVD's sum, without U. Returns false, leaving *y and *info alone, where that is not
// accurate enough (see ApplyDampedInverse's comment).
template <int N>
bool ApplyThroughGram(const SmallMatrix& A_in, const SmallVector& x, const DampingOptions& options, SmallVector* y,
                      DampedInverseInfo* info) {
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  const Matrix A = A_in;
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(A.transpose() * A);
  if (eigen.info() != Eigen::Success) return false;
  Matrix V = eigen.eigenvectors();
  // The columns of B = A V are orthogonal up to round-off except inside a cluster of near-equal
  // singular values (where the eigenvectors of G mix); one-sided Jacobi rotations (Hestenes) make them
  // orthogonal, and then sigma_i = |b_i| has the SVD's error (round-off times sigma_max), where
  // sqrt of the eigenvalue, or |A v_i| inside a cluster, would be off by up to eps sigma_max^2 / sigma_i.
  Matrix B = A * V;
  for (int sweep = 0; sweep < 3; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < N - 1; ++p) {
      for (int q = p + 1; q < N; ++q) {
        const double alpha = B.col(p).squaredNorm(), beta = B.col(q).squaredNorm(), gamma = B.col(p).dot(B.col(q));
        if (!(std::abs(gamma) > std::numeric_limits<double>::epsilon() * std::sqrt(alpha * beta))) continue;
        rotated = true;
        const double zeta = (beta - alpha) / (2.0 * gamma);
        const double t = std::copysign(1.0, zeta) / (std::abs(zeta) + std::sqrt(1.0 + zeta * zeta));
        const double c = 1.0 / std::sqrt(1.0 + t * t), s = c * t;
        const Vector bp = B.col(p), vp = V.col(p);
        B.col(p) = c * bp - s * B.col(q);
        B.col(q) = s * bp + c * B.col(q);
        V.col(p) = c * vp - s * V.col(q);
        V.col(q) = s * vp + c * V.col(q);
      }
    }
    if (!rotated) break;
  }
  const Vector sigma = B.colwise().norm().transpose();
  Eigen::Index last = 0;
  const double sigma_min = sigma.minCoeff(&last);
  const double sigma_max = sigma.maxCoeff();
  Vector gain;  // 1 / (sigma_i^2 + lambda_i^2)
  double min_denominator = std::numeric_limits<double>::infinity();
  bool damped = false;
  for (int i = 0; i < N; ++i) {
    // kSmallestOnly is a function of sigma alone (the same for every i) only if no other sigma_i is below xi.
    if (options.schedule == DampingSchedule::kSmallestOnly && i != last && sigma[i] < options.xi) return false;
    const double lambda2 = DampingSquared(sigma[i], i == last, options);
    damped = damped || lambda2 > 0.0;
    const double denominator = sigma[i] * sigma[i] + lambda2;
    min_denominator = std::min(min_denominator, denominator);
    gain[i] = 1.0 / denominator;
  }
  const double estimate = std::numeric_limits<double>::epsilon() * (1.0 + DampingSlopeBound(options)) * sigma_max *
                          sigma_max / min_denominator;
  if (!(min_denominator > 0.0 && estimate <= kMaxGramErrorEstimate)) return false;
  *y = V * gain.cwiseProduct(V.transpose() * (A.transpose() * Vector(x)));
  info->sigma_min = sigma_min;
  info->sigma_min_exact = true;
  info->damped = damped;
  return true;
}

}  // namespace

DampedInverseInfo ApplyDampedInverseBySvd(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                          SmallVector* y) {
  DampedInverseInfo info;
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
  if (A.rows() == 6 && A.cols() == 6 && ApplyThroughGram<6>(A, x, options, y, &info)) return info;
  if (A.rows() == 3 && A.cols() == 3 && ApplyThroughGram<3>(A, x, options, y, &info)) return info;
  return ApplyDampedInverseBySvd(A, x, options, y);
}

SmallVector SingularValues(const SmallMatrix& A) { return Eigen::JacobiSVD<SmallMatrix>(A).singularValues(); }

}  // namespace dasr
