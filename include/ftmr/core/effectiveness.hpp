#pragma once
// Effectiveness (allocation) matrices: airframe geometry -> body wrench per command unit.
//
// Column i (rotor i), rows [tau_x, tau_y, tau_z, f_x, f_y, f_z] in B:
//   f   = k_i a_i
//   tau = k_i (p_i x a_i) + s_i c_i k_i a_i
// (k thrust coefficient, a unit axis, p position, s spin sign, c moment ratio; conventions.hpp).
#include "ftmr/core/airframe.hpp"

namespace ftmr {

/// Full 6 x n wrench map of all rotors.
WrenchMap effectiveness(const Airframe& airframe);

/// How failed rotors appear in the matrix.
enum class FailedColumns {
  kZeroed,   ///< keep n columns, failed ones set to zero
  kRemoved,  ///< drop failed columns (n - |failed| columns, healthy rotors in index order)
};

/// Wrench map with the rotors in `failed` (bit i = rotor i) zeroed or removed.
WrenchMap effectiveness(const Airframe& airframe, RotorMask failed, FailedColumns mode);

/// Torque rows (tau_x, tau_y, tau_z) of a wrench map.
inline TorqueMap torque_rows(const WrenchMap& W) { return W.topRows<3>(); }

/// Unit horizontal arm direction d_i of a rotor (position projected on the body xy-plane).
/// Throws std::invalid_argument if the rotor lies on the z axis (no arm direction).
Vec3 arm_direction(const Rotor& rotor);

/// Copy of `airframe` with every rotor axis replaced by a_i = -cos(theta) d_i + sin(theta) z_B
/// (hexacopter paper eq. (2) convention; theta = pi/2 vertical, radians).
Airframe with_uniform_tilt(const Airframe& airframe, double theta);

}  // namespace ftmr
