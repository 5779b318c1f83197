#pragma once

#include <Eigen/Core>

namespace dasr {

/// The most joints one arm may have; sizes the stack storage of per-step matrices so that a control
/// step never allocates. robot_file.cc rejects a file with a longer arm.
inline constexpr int kMaxArmJoints = 12;

/// A matrix of at most 6 rows (a task or momentum block) and kMaxArmJoints columns, on the stack.
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxArmJoints>;
/// A vector of at most kMaxArmJoints entries, on the stack.
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxArmJoints, 1>;

}  // namespace dasr
