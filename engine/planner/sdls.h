#pragma once

#include "math/damped_inverse.h"

namespace dasr {

/// Buss & Kim (2005) selectively damped least squares, the variant of their Sec. 5 for one end
/// effector with its 6-D task split into a linear and an angular block. Applied at velocity level
/// over one control period h: the task step is e = x h, and for each singular triple (sigma_i, u_i,
/// v_i) of J
///   N_i = |u_i,lin| + |u_i,ang|,  M_i = sigma_i^-1 sum_j |v_ji| rho_j,  rho_j = |J_j,lin| + |J_j,ang|,
///   gamma_i = min(1, N_i / M_i) gamma_max,  phi_i = ClampMaxAbs(sigma_i^-1 (u_i^T e) v_i, gamma_i),
/// and the joint step ClampMaxAbs(sum_i phi_i, gamma_max) is returned divided by h, as a rate.
/// J is 6 x n. Allocation-free. `info` receives sigma_min (exact) and whether any clamp acted.
SmallVector ApplySdls(const SmallMatrix& J, const SmallVector& x, double h, double gamma_max,
                      DampedInverseInfo* info);

}  // namespace dasr
