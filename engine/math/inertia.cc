#include "math/inertia.h"

#include <Eigen/Eigenvalues>

namespace dasr {

InertiaProblem CheckInertia(const Eigen::Matrix3d& I, Eigen::Vector3d* moments) {
  const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();  // ascending
  if (moments != nullptr) *moments = l;
  if (!(l[0] > 0.0)) return InertiaProblem::kNotPositiveDefinite;
  if (l[0] + l[1] < l[2] * (1.0 - 1e-12)) return InertiaProblem::kTriangleInequality;
  return InertiaProblem::kNone;
}

}  // namespace dasr
