#pragma once
// The quadrotor of Nam et al. after the complete loss of one rotor, in the paper's frame.
//
// Paper frame P: rotor R4 is the lost one; R2 is opposite to it; R1, R3 are its neighbours;
// R2 lies on +y_P, R4 on -y_P, R1 on +x_P, R3 on -x_P (eq. (4): u_p = l(F2 - F4),
// u_q = l(F3 - F1), u_r = b(F1 - F2 + F3 - F4)). P is the airframe's body frame B rotated about
// z_B by `yaw_offset` (R_BP = Rz(yaw_offset)).
#include <array>
#include <string>

#include "ftmr/core/airframe.hpp"

namespace ftmr {

struct QuadFaultModel {
  double m = 0;      ///< kg
  double g = 0;      ///< m/s^2
  double l = 0;      ///< m, rotor arm
  /// m, torque/thrust ratio (Table 1 "b"; docs/papers.md Q12), SIGNED so that eq. (4)-(6)
  /// u_r = b (F1 - F2 + F3 - F4) holds in ftmr's spin convention: b > 0 when R1/R3 spin CW
  /// (the paper's case), b < 0 when the lost rotor spins CW (mirror image: r_PE < 0).
  double b = 0;
  double Ix = 0, Iy = 0, Iz = 0;  ///< kg m^2 (principal, paper frame)
  /// N s/m, translational drag; N m s/rad, yaw drag. The body's k_t, k_r plus, for rotors with
  /// rotor drag (core/airframe.hpp Rotor), their linearisation at the periodic equilibrium
  /// (docs/rotor-drag.md, "The quadrotor fault model"): k_t += sum_h c_d,h omega_h,
  /// k_r += sum_h c_d,h omega_h l^2 over the three healthy rotors, omega_h = sqrt(m g / (3 k_w,h)).
  double kt = 0;
  double kr = 0;
  double Fmax = 0;   ///< N, per-rotor thrust limit F̄ (min is 0)
  /// airframe rotor index of paper rotor R1..R4 (R4 = the failed rotor)
  std::array<int, 4> airframe_rotor{{0, 1, 2, 3}};
  double yaw_offset = 0;  ///< rad, P relative to B about z
};

enum class QuadFaultModelStatus { kOk, kNotSymmetricQuadrotor, kNoSuchRotor, kCannotHover };

struct [[nodiscard]] QuadFaultModelResult {
  QuadFaultModelStatus status = QuadFaultModelStatus::kOk;
  std::string message;  ///< why, when status != kOk
  /// How kt and kr were obtained when rotor drag contributes ("" without rotor drag).
  std::string drag_note;
  QuadFaultModel model;
  explicit operator bool() const { return status == QuadFaultModelStatus::kOk; }
};

/// Maps an airframe with 4 coplanar rotors at equal arm length, vertical axes, equal thrust
/// coefficients/limits and alternating spins, with rotor `failed_rotor` (0-based) lost, to the
/// paper's model. Rotor thrust limit F̄ = thrust_coefficient * command_max (command_min must give 0 N).
/// Status kCannotHover (model still filled in) when k_r <= 0, b = 0, or no phi_PE in [0, pi/2)
/// keeps 0 <= F_i <= F̄ at the periodic equilibrium (pe_phi_range; 2 F̄ < m g alone is not a
/// refusal: the PE range may start at phi_lo > 0).
QuadFaultModelResult quad_fault_model(const Airframe& airframe, int failed_rotor);

}  // namespace ftmr
