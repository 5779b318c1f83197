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

/// eq. (6): V0 = H0^-1 (F - Ha theta_dot_a - Hb theta_dot_b - Hw w_c), from the factorised H0 in
/// `kin`. `velocity.V0` is ignored. Allocation-free.
Vector6d BaseVelocity(const Kinematics& kin, const Vector6d& F, const RobotVelocity& velocity);

}  // namespace dasr
