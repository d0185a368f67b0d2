#pragma once
// Rotor drag (Martin & Salauen 2010, "The true role of accelerometer feedback in quadrotor
// control"), in the form Gazebo's MulticopterMotorModel applies it; derivation and the values
// imported from SDF models: docs/rotor-drag.md.
//
// Rotor i (core/airframe.hpp Rotor) at hub position p_i (B, m from the CoM), unit axis a_i, rotor
// speed omega_i = sqrt(|F_i| / k_w,i) (rad/s) at thrust F_i (N). Its hub moves through still air at
//   v_i = R_BW v_WB_W + w_WB_B x p_i                       (B, m/s)
// and the part of v_i perpendicular to the axis, v_perp,i = (I - a_i a_i^T) v_i, gives
//   D_i = -c_d,i omega_i v_perp,i        force at the hub (N, B)
//   M_i = -c_roll,i omega_i v_perp,i     moment on the body (N m, B)
// so the body wrench about the CoM is
//   tau_B = sum_i p_i x D_i + M_i,   f_B = sum_i D_i.
// Both are linear in the velocities at fixed rotor speeds. Gazebo filters the motor speed with a
// first-order lag; here omega_i follows the applied thrust at once (the drag of the step's thrust).
#include <array>
#include <cmath>
#include <cstddef>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"

namespace ftmr {

/// The drag-relevant constants of an airframe's rotors, bounded size (no heap).
struct RotorDragModel {
  int num_rotors = 0;                                 ///< rotors of the airframe
  bool any = false;                                   ///< some rotor has a drag term
  std::array<Vec3, kMaxRotors> position_B{};          ///< m, B
  std::array<Mat3, kMaxRotors> perpendicular{};       ///< I - a_i a_i^T
  std::array<double, kMaxRotors> drag_coefficient{};  ///< c_d,i, N s/m per rad/s
  std::array<double, kMaxRotors> rolling_coefficient{};  ///< c_roll,i, N s per rad/s
  std::array<double, kMaxRotors> inverse_motor_constant{};  ///< 1 / k_w,i (0 where no drag term)
  std::array<double, kMaxRotors> thrust_coefficient{};  ///< k_i, N per command unit
};

/// Constants of `airframe` (assumed valid: core IsValid).
RotorDragModel make_rotor_drag_model(const Airframe& airframe);

/// omega_i = sqrt(|F_i| / k_w,i), rad/s, for rotor thrust F_i in N (0 where the rotor has no drag term).
inline double rotor_speed(const RotorDragModel& m, int i, double thrust_N) noexcept;

/// Rotor speeds (rad/s) of the applied commands u (command units; F_i = k_i u_i), per rotor.
using RotorSpeeds = std::array<double, kMaxRotors>;
RotorSpeeds rotor_speeds_from_commands(const RotorDragModel& m, const RotorVec& applied) noexcept;

/// Body wrench [tau_B; f_B] (N m, N; about the CoM, in B) of rotor drag for the hub velocities of
/// the body moving at v_B = R_BW v_WB_W (m/s) and w_B = w_WB_B (rad/s), at rotor speeds `omega`.
Vec6 rotor_drag_wrench(const RotorDragModel& m, const RotorSpeeds& omega, const Vec3& v_B, const Vec3& w_B) noexcept;

inline double rotor_speed(const RotorDragModel& m, int i, double thrust_N) noexcept {
  const double k = m.inverse_motor_constant[static_cast<std::size_t>(i)];
  return k > 0 ? std::sqrt(std::abs(thrust_N) * k) : 0.0;
}

}  // namespace ftmr
