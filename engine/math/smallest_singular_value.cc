#include "math/smallest_singular_value.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace dasr {
namespace {

// The smallest relative gap between the two smallest eigenvalues of A^T A for which the closed form
// with Newton steps is used: its relative error grows as eps / gap.
constexpr double kMinRelativeGap = 1e-3;

}  // namespace

double SmallestSingularValue3(const Eigen::Matrix3d& A) {
  const Eigen::Matrix3d G = A.transpose() * A;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(G, Eigen::EigenvaluesOnly);  // ascending; error ~ eps |G|, large relative to a small one
  const Eigen::Vector3d& eigenvalues = eigen.eigenvalues();
  // Near a repeated smallest value neither the closed form nor the polynomial resolves it better than
  // sqrt(eps): there (rare in a planner), the SVD.
  if (!(eigenvalues[1] - eigenvalues[0] > kMinRelativeGap * eigenvalues[1])) {
    // Dynamic size bounded at 3x3 (no heap): with Matrix3d GCC 12 warns, wrongly, of an uninitialised
    // singular value inside Eigen.
    using Bounded3 = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
    return Eigen::JacobiSVD<Bounded3>(Bounded3(A)).singularValues()[2];
  }
  double lambda = std::max(eigenvalues[0], 0.0);
  // Coefficients of the characteristic polynomial of G = A^T A from A: c2 = tr G = |A|_F^2, c1 = the sum
  // of G's principal 2x2 minors = |adj A|_F^2 (every 2x2 minor of A squared), c0 = det G = det(A)^2.
  const Eigen::Vector3d a1 = A.col(0), a2 = A.col(1), a3 = A.col(2);
  const Eigen::Vector3d c12 = a1.cross(a2), c13 = a1.cross(a3), c23 = a2.cross(a3);
  const double c2 = A.squaredNorm();
  const double c1 = c12.squaredNorm() + c13.squaredNorm() + c23.squaredNorm();
  const double det = a1.dot(c23);
  const double c0 = det * det;
  // p(lambda) = lambda^3 - c2 lambda^2 + c1 lambda - c0 is increasing at its smallest root; two Newton
  // steps from the closed form's estimate reach round-off. A step longer than the closed form's own
  // error (a few eps |G|) is refused: near a double root p is flat and its round-off would dominate.
  const double max_step = 1e-13 * c2;
  for (int i = 0; i < 2; ++i) {
    const double p = ((lambda - c2) * lambda + c1) * lambda - c0;
    const double slope = (3.0 * lambda - 2.0 * c2) * lambda + c1;
    if (!(slope > 0.0)) break;
    const double step = p / slope;
    if (!(std::abs(step) <= max_step) || !(lambda - step >= 0.0)) break;
    lambda -= step;
  }
  return std::sqrt(lambda);
}

double SmallestSingularValueOrBound(const Eigen::MatrixXd& A, double bound_above, bool* exact) {
  *exact = true;
  if (A.size() == 0) return 0.0;
  if (A.rows() == 3 && A.cols() == 3) return SmallestSingularValue3(Eigen::Matrix3d(A));
  if (A.rows() == 6 && A.cols() == 6) {  // 1 / |A^-1|_F <= sigma_min: sigma_min^-2 is one term of |A^-1|_F^2
    const double bound = 1.0 / Eigen::Matrix<double, 6, 6>(A).inverse().norm();
    if (std::isfinite(bound) && bound > bound_above) {
      *exact = false;
      return bound;
    }
  }
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();  // descending
  return sigma[sigma.size() - 1];
}

}  // namespace dasr
