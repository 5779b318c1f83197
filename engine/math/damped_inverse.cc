#include "math/damped_inverse.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <array>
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

// sigma^2 + lambda^2 of one singular value under the schedule (E3), marking *damped when lambda > 0:
// the denominator both the Jacobi route and the SVD divide by.
double DampedDenominator(double sigma, bool smallest, const DampingOptions& options, bool* damped) {
  const double lambda2 = DampingSquared(sigma, smallest, options);
  *damped = *damped || lambda2 > 0.0;
  return sigma * sigma + lambda2;
}

// A^-1 by Gauss-Jordan elimination with partial pivoting, on the stack: for 6x6 a fraction of
// PartialPivLU::inverse(), which goes through Eigen's blocked triangular solves. A zero pivot (A
// singular) gives infinities, so that the caller's bound is not finite. Also for 3x3: Eigen's cofactor
// inverse of a matrix of rank 1 is garbage of modest norm, whose bound would pass. The augmented
// [A | X] is row-major, so that every row operation runs along one contiguous row.
template <int N>
Eigen::Matrix<double, N, N> GaussJordanInverse(const SmallMatrix& A_in) {
  Eigen::Matrix<double, N, 2 * N, Eigen::RowMajor> M;
  M.template leftCols<N>() = A_in;
  M.template rightCols<N>().setIdentity();
  for (int k = 0; k < N; ++k) {
    int pivot = k;
    for (int i = k + 1; i < N; ++i) {
      if (std::abs(M(i, k)) > std::abs(M(pivot, k))) pivot = i;
    }
    if (pivot != k) M.row(k).swap(M.row(pivot));
    const double scale = 1.0 / M(k, k);
    M.row(k) *= scale;
    for (int i = 0; i < N; ++i) {
      if (i == k) continue;
      const double factor = M(i, k);
      M.row(i) -= factor * M.row(k);
    }
  }
  return M.template rightCols<N>();
}

// y = A^-1 x if 1 / |A^-1|_F > xi, a lower bound on sigma_min (sigma_min = 1 / |A^-1|_2 >= 1 / |A^-1|_F),
// so that no singular value would be damped. Fixed sizes for the common 3x3 and 6x6 blocks.
template <int N>
bool FixedInverse(const SmallMatrix& A, const SmallVector& x, double xi, SmallVector* y, double* bound) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix A_inv = GaussJordanInverse<N>(A);
  *bound = 1.0 / A_inv.norm();
  if (!(std::isfinite(*bound) && *bound > xi)) return false;
  *y = A_inv * Eigen::Matrix<double, N, 1>(x);
  return true;
}

// ApplyDampedInverse skips the Gauss-Jordan attempt while the last call's sigma_min was below this times xi.
constexpr double kInsideMargin = 1.1;

bool InverseIfFarFromSingular(const SmallMatrix& A, const SmallVector& x, double xi, SmallVector* y, double* bound) {
  if (A.rows() == 3) return FixedInverse<3>(A, x, xi, y, bound);
  if (A.rows() == 6) return FixedInverse<6>(A, x, xi, y, bound);
  const SmallMatrix A_inv = Eigen::PartialPivLU<SmallMatrix>(A).inverse();
  *bound = 1.0 / A_inv.norm();
  if (!(std::isfinite(*bound) && *bound > xi)) return false;
  *y = A_inv * x;
  return true;
}

// The pairs (p, q) of one Jacobi sweep over N columns. For 6, round-robin: each round of three pairs
// is disjoint, so that consecutive rotations do not wait for each other.
template <int N>
struct SweepOrder;
template <>
struct SweepOrder<3> {
  static constexpr std::array<std::array<int, 2>, 3> kPairs{{{0, 1}, {0, 2}, {1, 2}}};
};
template <>
struct SweepOrder<6> {
  static constexpr std::array<std::array<int, 2>, 15> kPairs{{{0, 1}, {2, 3}, {4, 5}, {0, 2}, {1, 4}, {3, 5}, {0, 4}, {2, 5},
                                                              {1, 3}, {0, 5}, {3, 4}, {1, 2}, {0, 3}, {1, 5}, {2, 4}}};
};

// Sweeps the one-sided Jacobi route may take before the SVD serves instead: a warm start needs about
// three (the last one only checks), a cold one six to eight.
constexpr int kMaxJacobiSweeps = 12;

// One-sided Jacobi (Hestenes): rotates columns p and q of B, and of V with them, so that they become
// orthogonal, unless they already are to working precision: |b_p . b_q| <= N eps |b_p| |b_q|, the
// rounding error of the dot product itself (with eps alone the sweeps can stall at one ulp). Returns
// whether they needed it (true, unrotated, where the squares below would underflow, for two columns
// below 1e-75: then the sweeps never converge and the SVD serves).
template <int N>
bool OrthogonalizePair(int p, int q, Eigen::Matrix<double, N, N>* B, Eigen::Matrix<double, N, N>* V) {
  using Vector = Eigen::Matrix<double, N, 1>;
  const double alpha = B->col(p).squaredNorm(), beta = B->col(q).squaredNorm(), gamma = B->col(p).dot(B->col(q));
  if (!(std::abs(gamma) > N * std::numeric_limits<double>::epsilon() * std::sqrt(alpha * beta))) return false;
  // The rotation by theta with tan(2 theta) = 2 gamma / (beta - alpha), |theta| <= pi / 4, in the form
  // with one division: w = |(beta - alpha, 2 gamma)|, h = |beta - alpha| + w, and h^2 + 4 gamma^2 = 2 w h.
  const double d = beta - alpha, g2 = 2.0 * gamma;
  const double w = std::sqrt(d * d + g2 * g2), h = std::abs(d) + w;
  if (!(w > 1e-150)) return true;
  const double r = 1.0 / std::sqrt(2.0 * w * h);
  const double c = h * r, s = std::copysign(1.0, d) * g2 * r;
  const Vector bp = B->col(p), bq = B->col(q), vp = V->col(p), vq = V->col(q);
  B->col(p) = c * bp - s * bq;
  B->col(q) = s * bp + c * bq;
  V->col(p) = c * vp - s * vq;
  V->col(q) = s * vp + c * vq;
  return true;
}

// y = V diag(1 / (sigma_i^2 + lambda_i^2)) B^T x from a one-sided Jacobi SVD A V = B = U S, for a square
// A: the SVD's sum without U (B^T x = S U^T x). V starts from `state` when it holds an N x N one. Returns
// false, leaving *y, *info and *state alone, if the sweeps do not converge or |A|'s scale is extreme.
template <int N>
bool ApplyByJacobi(const SmallMatrix& A_in, const SmallVector& x, const DampingOptions& options, SmallVector* y,
                   DampedInverseInfo* info, DampedInverseState* state) {
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  const Matrix A = A_in;
  // Entries far from 1 would over- or underflow the squared column norms: the SVD serves those.
  const double scale = A.cwiseAbs().maxCoeff();
  if (!(scale > 1e-60 && scale < 1e60)) return false;
  Matrix V = Matrix::Identity();
  if (state != nullptr && state->size == N) {
    // A warm start. The rotations of every call leave V orthogonal only to round-off, an error that
    // would grow call by call; one Newton-Schulz step toward the nearest orthogonal matrix keeps it at eps.
    V = state->V.template topLeftCorner<N, N>();
    V -= 0.5 * V * (V.transpose() * V - Matrix::Identity());
  }
  Matrix B = A * V;
  bool converged = false;
  for (int sweep = 0; sweep < kMaxJacobiSweeps && !converged; ++sweep) {
    converged = true;
    for (const auto& [p, q] : SweepOrder<N>::kPairs) {
      if (OrthogonalizePair<N>(p, q, &B, &V)) converged = false;
    }
  }
  if (!converged) return false;
  const Vector sigma = B.colwise().norm().transpose();
  Eigen::Index smallest = 0;
  info->sigma_min = sigma.minCoeff(&smallest);
  info->sigma_min_exact = true;
  info->damped = false;
  Vector gain;  // 1 / (sigma_i^2 + lambda_i^2), 0 where that is 0 (as in ApplyDampedInverseBySvd)
  for (int i = 0; i < N; ++i) {
    const double denominator = DampedDenominator(sigma[i], i == smallest, options, &info->damped);
    gain[i] = denominator > 0.0 ? 1.0 / denominator : 0.0;
  }
  *y = V * gain.cwiseProduct(B.transpose() * Vector(x));
  if (state != nullptr) {
    state->V.template topLeftCorner<N, N>() = V;
    state->size = N;
  }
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
    const double denominator = DampedDenominator(s[i], i == last, options, &info.damped);
    scaled[i] = denominator > 0.0 ? s[i] / denominator * ux[i] : 0.0;  // sigma_i / (sigma_i^2 + lambda_i^2), E3
  }
  *y = svd.matrixV() * scaled;
  return info;
}

DampedInverseInfo ApplyDampedInverse(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                     SmallVector* y, DampedInverseState* state) {
  assert(A.rows() == x.size());
  DampedInverseInfo info;
  if (!A.allFinite() || !x.allFinite()) {  // an SVD of NaNs may never converge: report, do not hang
    *y = SmallVector::Constant(A.cols(), std::numeric_limits<double>::quiet_NaN());
    info.sigma_min = std::numeric_limits<double>::quiet_NaN();
    if (state != nullptr) *state = DampedInverseState{};  // cold again
    return info;
  }
  const bool square = A.rows() == A.cols();
  // Inside the singular region (the last call's sigma_min below xi, with a margin for the bound's slack:
  // 1 / |A^-1|_F is a few percent below sigma_min there) the Gauss-Jordan attempt would fail: skip it.
  const bool inside = state != nullptr && state->sigma_min < kInsideMargin * options.xi;
  const bool far = square && options.schedule != DampingSchedule::kConstant && !inside &&
                   InverseIfFarFromSingular(A, x, options.xi, y, &info.sigma_min);
  if (!far) {
    const bool by_jacobi = (square && A.rows() == 6 && ApplyByJacobi<6>(A, x, options, y, &info, state)) ||
                           (square && A.rows() == 3 && ApplyByJacobi<3>(A, x, options, y, &info, state));
    if (!by_jacobi) {
      info = ApplyDampedInverseBySvd(A, x, options, y);
      if (state != nullptr) state->size = 0;
    }
  }
  if (state != nullptr) state->sigma_min = info.sigma_min;
  return info;
}

SmallVector SingularValues(const SmallMatrix& A) { return Eigen::JacobiSVD<SmallMatrix>(A).singularValues(); }

}  // namespace dasr
