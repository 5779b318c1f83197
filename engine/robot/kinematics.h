#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

#include "robot/robot.h"
#include "robot/state.h"

namespace dasr {

/// Everything computed at one state: body poses, the end-effector pose and Jacobians (eq. 1) and
/// the momentum map (eqs. 2-5 with ERRATA E4, E7), built in one sweep: poses outwards, then each
/// arm's subtree composites (mass, first moment, rotational inertia about C0) inwards, from which
/// every column of the map is O(1).
/// One per thread: ComputeKinematics overwrites it in place and allocates nothing once it is
/// constructed for a robot. Not thread-safe to share.
struct Kinematics {
  explicit Kinematics(const Robot& robot);

  // Per body b (0 = base, then mission links, then balance links; Robot::body_index). MoveToBasePose
  // does not fill the poses.
  std::vector<Eigen::Matrix3d> R_NL;   ///< body frame orientation (base: R_NB)
  std::vector<Eigen::Vector3d> p_NCm;  ///< body centre of mass, in N [m]
  std::vector<Eigen::Vector3d> p_NJ;   ///< the body's joint J_i, in N [m] (base: C0)
  std::vector<Eigen::Vector3d> z_N;    ///< the body's joint axis, in N (base: zero)
  std::vector<double> cos_q, sin_q;    ///< cos and sin of the body's joint angle (base: 1, 0)

  Eigen::Matrix3d R_NB;
  Eigen::Vector3d p_NC0;
  Eigen::Vector3d p_NE;    ///< end-effector origin (point after the last mission link's b) [m]
  Eigen::Matrix3d R_NE;    ///< end-effector frame = last mission link frame
  Eigen::Vector3d p_NScm;  ///< system centre of mass [m]
  Eigen::Vector3d p_C0Scm_N;  ///< system centre of mass from C0, in N [m]
  double mass = 0.0;          ///< the whole system's [kg]
  /// The whole system's first moment sum_i m_i (c_i - C0) [kg m] and rotational inertia about C0
  /// [kg m^2], in N: the composite the momentum map's base block is built from.
  Eigen::Vector3d h_C0_N;
  Eigen::Matrix3d I_SC0_N;

  /// eq. (1): V_e = J0 V0 + Jm theta_dot_a, V_e = [v of p_NE; w of E], all in N.
  Matrix6d J0;
  Matrix6Xd Jm;  ///< 6 x n_a
  /// eq. (4): F = H0 V0 + Ha theta_dot_a + Hb theta_dot_b + Hw w_c, F = [P; L about N's origin] in N.
  Matrix6d H0;
  Matrix6Xd Ha;  ///< 6 x n_a
  Matrix6Xd Hb;  ///< 6 x n_b
  Matrix6Xd Hw;  ///< 6 x n_w
  /// The system's inertia about its centre of mass, in N [kg m^2], and its inverse: eq. (6) reduces
  /// to this 3x3 solve (momentum.h, BaseVelocity), the Schur complement of H0's mass block.
  Eigen::Matrix3d I_Scm_N;
  Eigen::Matrix3d I_Scm_N_inverse;
};

/// Fills `kin` for `state`. `kin` must have been constructed for `robot`; `state`'s joint vectors
/// must match the arms. Allocation-free. Returns *kin.
const Kinematics& ComputeKinematics(const Robot& robot, const RobotState& state, Kinematics* kin);

/// The sweep of ComputeKinematics with the base at N's origin and unturned (R_NB = 1), so that every
/// vector is in the base frame B and every point is from C0, for the joint angles given: what eq. (6)
/// needs (momentum.h, BaseVelocityAtBasePose) and MoveToBasePose reads. J0, Jm and H0 are left unset.
const Kinematics& ComputeKinematicsInBaseFrame(const Robot& robot, const Eigen::VectorXd& theta_a,
                                               const Eigen::VectorXd& theta_b, Kinematics* kin);

/// ComputeKinematicsInBaseFrame at `start`'s joint angles plus `delta_a`, `delta_b` [rad], without
/// a sincos per joint: cos and sin of each angle by angle addition from `start`'s cos_q, sin_q, with
/// those of a small delta (|delta| <= 1e-2) from their Taylor series (truncation below 1e-22
/// relative). Equal to the other overload at theta + delta up to round-off. `start` is any
/// Kinematics for `robot` (its frame does not matter).
const Kinematics& ComputeKinematicsInBaseFrame(const Robot& robot, const Kinematics& start,
                                               const Eigen::VectorXd& delta_a, const Eigen::VectorXd& delta_b,
                                               Kinematics* kin);

/// Fills `kin` from `kin_B` (ComputeKinematicsInBaseFrame) for the base at (R_NB, p_NC0): the
/// end-effector pose (p -> p_NC0 + R_NB p), the composites and the momentum map turned by R_NB with its
/// angular rows moved from C0 to N's origin (L += p_NC0 x P), and J0, Jm, H0 formed from those: what
/// the planner, eq. (6) and the metrics read. Equal to ComputeKinematics at that state up to round-off
/// in those fields, without the sweep's trigonometry and composites. The per-body poses (R_NL, p_NCm,
/// p_NJ, z_N) are not moved: `kin`'s keep what they held (kin_B has them in B); cos_q, sin_q are copied.
/// Allocation-free; `kin` and `kin_B` constructed for `robot`. Returns *kin.
const Kinematics& MoveToBasePose(const Robot& robot, const Kinematics& kin_B, const Eigen::Matrix3d& R_NB,
                                 const Eigen::Vector3d& p_NC0, Kinematics* kin);

}  // namespace dasr
