#pragma once

#include "robot/kinematics.h"
#include "robot/state.h"

namespace dasr {

/// eq. (4): F = H0 V0 + Ha theta_dot_a + Hb theta_dot_b + Hw w_c. [P (N s); L (N m s) about N's
/// origin], in N. `kin` must be computed at the state of interest.
Vector6d MomentumFromMap(const Kinematics& kin, const RobotVelocity& velocity);

/// The same momentum summed body by body from each body's own velocity
/// (P = sum m_i v_i, L = sum R_i I_i R_i^T w_i + m_i c_i x v_i + R_NB I_c w_c, REFERENCE.md),
/// without going through H: the independent check that a residual computed through H cannot give.
/// `largest_body_momentum`, if given, receives the largest |m_i v_i| over the bodies [N s]: the
/// scale against which a momentum residual is small.
Vector6d MomentumBodyByBody(const Robot& robot, const Kinematics& kin, const RobotVelocity& velocity,
                            double* largest_body_momentum = nullptr);

/// eq. (6): V0 = H0^-1 (F - Ha theta_dot_a - Hb theta_dot_b - Hw w_c), solved through H0's
/// structure: a 3x3 solve with the system's central inertia (`kin.I_Scm_N_inverse`), not a 6x6 LU.
/// `velocity.V0` is ignored. Allocation-free.
Vector6d BaseVelocity(const Kinematics& kin, const Vector6d& F, const RobotVelocity& velocity);

/// The joints' and wheels' share of eq. (4), Ha theta_dot_a + Hb theta_dot_b + Hw w_c, in kin's
/// frame: about N's origin in N, or about C0 in B for base-frame kinematics. Allocation-free.
Vector6d JointAndWheelMomentum(const Kinematics& kin, const RobotVelocity& velocity);

/// eq. (6) with the base at pose (R_NB, p_NC0) and the joints where `kin_B` was computed with the
/// base at N's origin, unturned: the momentum map relative to the base depends on the joints alone,
/// so kin_B's quantities are the map's in B about C0, and the solve is BaseVelocity's in B with F
/// turned into B. `joints_B` = JointAndWheelMomentum(kin_B, velocity). Lets one sweep (and one
/// product) serve every RK4 stage at the same joint angles. Allocation-free.
Vector6d BaseVelocityAtBasePose(const Kinematics& kin_B, const Vector6d& joints_B, const Eigen::Matrix3d& R_NB,
                                const Eigen::Vector3d& p_NC0, const Vector6d& F);

}  // namespace dasr
