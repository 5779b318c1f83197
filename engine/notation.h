// Frame letters, point names and the naming rule used throughout dasr (Drake's monogram notation,
// with one abbreviation: the expressed-in frame is left out when it is N).
//
// Frames
//   N    inertial frame
//   B    base frame, origin at the base centre of mass C0
//   Ma   mission-arm mount frame: B turned by the arm's mount angle about z_B (REFERENCE.md);
//        M where either arm's mount is meant
//   Mb   balance-arm mount frame
//   L1.. link frames of an arm (L where any link is meant); L0 is the arm's mount frame
//   E    end-effector frame (L_last of the mission arm, origin at the point after its b vector)
//   D    desired end-effector frame
//   X    any frame whose pose a function takes (E, B or D at the call site)
//
// Points
//   C0   base centre of mass (B's origin)
//   Cm   a body's centre of mass, Ci that of link i (p_NCm[body]: every body's, the base's first)
//   Ji   joint i's point (J where any joint is meant)
//   Scm  system centre of mass
//
// Names: <quantity>_<from><to>[_<expressed-in>]; the expressed-in frame is omitted when it is N.
//   p_NE     position of E's origin from N's origin, in N
//   p_NC0    position of the base centre of mass from N's origin, in N
//   R_NB     rotation matrix taking B components to N components (q_NB: the same as a quaternion)
//   v_NX     velocity of X's origin in N, in N
//   w_NB     angular velocity of B in N, in N
//   w_NE_E   angular velocity of E in N, expressed in E (the one case that needs the suffix)
// A quantity of one body, not a relation between two frames, carries only the frame it is
// expressed in: z_N (a joint axis), I_N (an inertia about the body's centre of mass).
// Symbols from the paper keep the paper's names (J0, Jm, H0, J_Tw, V0, V_e, w_c, p_d, q_d).
//
// Generalized velocity order (REFERENCE.md): [v0 (N), w0 (N), theta_dot_a, theta_dot_b, w_c (B)].
// Momentum F = [P; L]: linear, and angular about N's origin, both in N.
// Units: SI inside physics code and unsuffixed; anything else carries its unit in its name
// (angle_deg, impulse_Ns), converted once at the file boundary.
#pragma once
