#pragma once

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

/// y = sum_i sigma_i / (sigma_i^2 + lambda_i^2) v_i u_i^T x (eq. 22 with ERRATA E3) for any m x n
/// A (m <= 6, n <= kMaxArmJoints); with every lambda_i = 0 it is the exact (pseudo-)inverse.
/// Allocation-free and thread-safe.
///
/// The SVD need not run far from a singularity: when A is square and 1 / |A^-1|_F > xi (a lower
/// bound on sigma_min), no singular value is damped under kPaperCosine or kSmallestOnly, and the
/// exact inverse is applied through an LU factorisation.
///
/// Otherwise a square 3x3 or 6x6 A is served without an SVD, from G = A^T A = V S^2 V^T:
/// y = V diag(1 / (sigma_i^2 + lambda_i^2)) V^T A^T x, with sigma_i the column norms of A V after
/// one-sided Jacobi rotations (error round-off times sigma_max, as the SVD's, also inside a cluster).
/// Every schedule is then a function of sigma_i^2 alone, smooth enough that eigenvectors mixed inside
/// a cluster of equal singular values do not move y; its relative error is
/// about eps (1 + L) sigma_max^2 / min_i (sigma_i^2 + lambda_i^2), L = max |d lambda^2 / d sigma^2|.
/// The SVD (ApplyDampedInverseBySvd) still serves where that estimate exceeds 1e-11 (an undamped
/// sigma_i far below sigma_max, as with lambda_m = 0), under kSmallestOnly when a singular value other
/// than the smallest is below xi (damping only "the smallest" of a cluster is not a function of G),
/// and for any other shape.
DampedInverseInfo ApplyDampedInverse(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                     SmallVector* y);

/// The same map as ApplyDampedInverse, always from a JacobiSVD (sigma_min exact): its reference and
/// fallback.
DampedInverseInfo ApplyDampedInverseBySvd(const SmallMatrix& A, const SmallVector& x, const DampingOptions& options,
                                          SmallVector* y);

/// The singular values of A, descending (for reports and tests).
SmallVector SingularValues(const SmallMatrix& A);

}  // namespace dasr
