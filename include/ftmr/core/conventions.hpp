#pragma once
// ftmr conventions (the single place where they are stated)
//
// Units: SI everywhere inside the library (m, kg, s, N, N*m, rad). Degrees appear only at the
// CLI boundary and in JSON keys that end in `_deg`.
//
// Frames (both papers use z-up):
//   W  world/inertial frame, x forward (east in plots), y left, z UP. Gravity is -g*z_W.
//   B  body frame at the centre of mass, x forward, y left, z UP (FLU). PX4's FRD/NED data
//      must be converted when imported (y -> -y, z -> -z).
//   Attitude: ZYX Euler angles (yaw psi, pitch theta, roll phi), R_WB = Rz(psi) Ry(theta) Rx(phi),
//   exactly eq. (1) of Nam et al.; body rates w_WB_B = [p q r].
//
// Rotors (see core/airframe.hpp): rotor i produces thrust T_i = k_i * u_i along its unit axis a_i
// (body frame) at position p_i (body frame), and a reaction torque  s_i * c_i * T_i * a_i, where
// c_i is the moment (torque/thrust) ratio in metres and s_i = +1 for a rotor spinning clockwise
// seen from above (from the tip of a_i), s_i = -1 counter-clockwise. (A CW propeller pushes the
// body counter-clockwise: +z for a vertical rotor.)
//
// Wrench ordering: [tau_x, tau_y, tau_z, f_x, f_y, f_z] in B, per command unit.
//
// Option validation: bool IsValid(std::string* why) const on every options struct, and the one
// throwing wrapper ValidateOrThrow; stated in core/validation.hpp.
//
// Uniform tilt (Giribet et al., eq. (2) and docs/papers.md H1): rotor axis
//   a_i(theta) = -cos(theta) * d_i + sin(theta) * z_B,
// with d_i the unit horizontal arm direction of rotor i. theta = pi/2 is the vertical rotor;
// theta < pi/2 leans the rotor axis toward the body z-axis (its top points inward).
// Tilt-from-vertical is pi/2 - theta.
