#pragma once

#include <limits>

#include "math/small_matrix.h"

namespace dasr {

/// How the damping of a damped least-squares inverse is chosen from the singular values.
enum class DampingSchedule {
  /// Paper eq. (23): lambda_i^2 = 0 for sigma_i > xi, else (1 + cos(pi sigma_i / xi)) lambda_m^2 / 2.
  kPaperCosine,
  /// Wampler (1986): lambda_i = lambda_m for every i, always.
  kConstant,
  /// Chiaverini (1997), numerical filtering: only the smallest singular value is damped, with
  /// lambda^2 = (1 - (sigma_min / xi)^2) lambda_m^2 while sigma_min < xi.
  kSmallestOnly,
};

struct DampingOptions {
  DampingSchedule schedule = DampingSchedule::kPaperCosine;
  double xi = 0.05;        ///< threshold, in the matrix's units
  double lambda_m = 0.05;  ///< largest damping, in the matrix's units
};

/// lambda_i^2 for the singular value `sigma` (`smallest`: it is the matrix's smallest one).
double DampingSquared(double sigma, bool smallest, const DampingOptions& options);

/// What one application of the damped inverse found.
struct DampedInverseInfo {
  double sigma_min = 0.0;        ///< smallest singular value (or a lower bound, see below)
  bool sigma_min_exact = false;  ///< false: sigma_min is the lower bound 1 / |A^-1|_F
  bool damped = false;           ///< some lambda_i > 0
};

/// What ApplyDampedInverse carries from one call to the next for one matrix that changes slowly, as a
/// Jacobian along a trajectory: the right singular vectors of the last call, which warm-start the next
/// call's Jacobi sweeps, and its sigma_min, which says whether the Gauss-Jordan attempt is worth trying. A
/// default-constructed state is cold. The results depend on it only through round-off.
struct DampedInverseState {
  /// Its top-left size x size block: the last call's right singular vectors.
  Eigen::Matrix<double, 6, 6> V = Eigen::Matrix<double, 6, 6>::Identity();
  int size = 0;                   ///< 0: cold (no V yet, or the last call fell back to the SVD)
  double sigma_min = std::numeric_limits<double>::infinity();  ///< the last call's DampedInverseInfo::sigma_min
};

/// y = sum_i sigma_i / (sigma_i^2 + lambda_i^2) v_i u_i^T x (eq. 22 with ERRATA E3) for any m x n
/// A (m <= 6, n <= kMaxArmJoints); with every lambda_i = 0 it is the exact (pseudo-)inverse.
/// Allocation-free; thread-safe with one `state` per thread (nullptr: a cold start every call).
///
/// The SVD need not run far from a singularity: when A is square and 1 / |A^-1|_F > xi (a lower
/// bound on sigma_min), no singular value is damped under kPaperCosine or kSmallestOnly, and the
/// exact inverse is applied through Gauss-Jordan elimination (LU for sizes other than 3 and 6). That attempt is skipped while the last
/// call in `state` found sigma_min below 1.1 xi (inside the singular region it would fail).
///
/// Otherwise a square 3x3 or 6x6 A is served by a one-sided Jacobi (Hestenes) SVD: B = A V with V
/// orthogonal, its columns rotated pairwise until they are orthogonal to working precision, so that
/// B = U S and y = V diag(1 / (sigma_i^2 + lambda_i^2)) B^T x with sigma_i = |b_i|. Its accuracy is the
/// SVD's (round-off times sigma_max); V starts from `state`'s (three sweeps when A moved little since)
/// or the identity (six to eight). kSmallestOnly damps the smallest sigma_i (of a tie, either: y is then
/// not a function of A). ApplyDampedInverseBySvd serves if twelve sweeps do not converge, at extreme
/// scales (entries beyond 1e+-60) and for any other shape.
DampedInverseInfo ApplyDampedInverse(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                     SmallVector* y, DampedInverseState* state = nullptr);

/// The same map as ApplyDampedInverse, always from a JacobiSVD (sigma_min exact): its reference and
/// fallback.
DampedInverseInfo ApplyDampedInverseBySvd(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                          SmallVector* y);

/// The singular values of A, descending (for reports and tests).
SmallVector SingularValues(const SmallMatrix& A);

}  // namespace dasr
