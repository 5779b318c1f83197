#pragma once

#include <Eigen/Core>

namespace dasr {

/// The smallest singular value of a 3x3 matrix A (in A's units): the square root of the smallest
/// eigenvalue of A^T A, from the closed-form 3x3 symmetric eigensolver, polished by Newton steps on
/// det(A^T A - lambda I) = -lambda^3 + |A|_F^2 lambda^2 - |adj A|_F^2 lambda + det(A)^2 with
/// coefficients taken from A itself, so that its relative error stays near round-off when A is far
/// from singular (where the planner uses it). When the two smallest singular values nearly coincide
/// (relative gap of their squares below 1e-3), where the polynomial cannot resolve them, an SVD
/// instead. Exact up to round-off for every A; usually a fraction of an SVD's cost; allocation-free
/// and thread-safe.
double SmallestSingularValue3(const Eigen::Matrix3d& A);

/// The smallest of the min(rows, cols) singular values of any A, as the shipped planners report it
/// (planner/controller.h, DampedInverseInfo): exact for a 3x3 A (SmallestSingularValue3); for a
/// 6x6 A the lower bound 1 / |A^-1|_F (*exact false) where that bound exceeds `bound_above`, else
/// exact; any other shape by a Jacobi SVD. For the harness, for a controller that reports none.
double SmallestSingularValueOrBound(const Eigen::MatrixXd& A, double bound_above, bool* exact);

}  // namespace dasr
