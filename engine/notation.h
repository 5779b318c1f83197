// Frame letters and naming used throughout dasr (Drake's monogram notation).
//
//   N    inertial frame
//   B    base frame, origin at the base centre of mass C0
//   Ma   mission-arm mount frame: B turned by the arm's mount angle about z_B (REFERENCE.md)
//   Mb   balance-arm mount frame
//   L1.. link frames of an arm; L0 is the arm's mount frame
//   E    end-effector frame (L_last of the mission arm, origin at the point after its b vector)
//   D    desired end-effector frame
//   Scm  system centre of mass
//
//   p_NE_N   position of E's origin from N's origin, expressed in N
//   R_NB     rotation matrix taking B components to N components
//   w_NB_N   angular velocity of B in N, expressed in N
//   V_NB_N   spatial velocity [v; w] of B in N, expressed in N
//
// Generalized velocity order (REFERENCE.md): [v0 (N), w0 (N), theta_dot_a, theta_dot_b, w_c (B)].
// Momentum F = [P; L]: linear, and angular about N's origin, both in N.
// Units: SI inside physics code and unsuffixed; anything else carries its unit in its name
// (angle_deg, impulse_Ns), converted once at the file boundary.
#pragma once
