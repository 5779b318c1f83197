#pragma once

#include <Eigen/Core>

namespace dasr {

/// Why a symmetric 3x3 tensor [kg m^2] is not a rigid body's inertia, or kNone.
enum class InertiaProblem {
  kNone,
  kNotPositiveDefinite,  ///< the smallest principal moment is not > 0
  kTriangleInequality,   ///< l0 + l1 < l2 (to 1e-12 relative): no mass distribution has these moments
};

/// The one check every robot input applies to an inertia (TOML and URDF robots, sampled robots,
/// URDF export). `I` must be finite; its principal moments, ascending, go to *moments if given.
InertiaProblem CheckInertia(const Eigen::Matrix3d& I, Eigen::Vector3d* moments = nullptr);

}  // namespace dasr
