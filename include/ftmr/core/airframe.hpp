#pragma once
// Multirotor description: rigid body + rotors. Sign conventions: core/conventions.hpp.
#include <string>
#include <vector>

#include "ftmr/core/eigen_types.hpp"

namespace ftmr {

enum class Spin { kCW, kCCW };

/// +1 for CW (reaction torque along +axis), -1 for CCW. See conventions.hpp.
inline constexpr double spin_sign(Spin s) { return s == Spin::kCW ? 1.0 : -1.0; }

/// One rotor, a plain aggregate (PX4 RotorGeometry-like).
struct Rotor {
  Vec3 position_B = Vec3::Zero();   ///< m, body frame (FLU, z up)
  Vec3 axis_B = Vec3::UnitZ();      ///< unit thrust direction, body frame
  Spin spin = Spin::kCW;
  double thrust_coefficient = 1.0;  ///< N per command unit (T = k * u)
  double moment_ratio = 0.0;        ///< m: |reaction torque| = moment_ratio * thrust
  double command_min = 0.0;         ///< command units
  double command_max = 1.0;         ///< command units
  // Rotor drag (Martin & Salauen 2010, as Gazebo's MulticopterMotorModel applies it; docs/rotor-drag.md).
  // With omega = sqrt(|F| / motor_constant) the rotor speed (rad/s) at thrust F = k u and v_perp the
  // hub's air velocity perpendicular to axis_B (m/s), the hub receives the force
  //   D = -drag_coefficient * omega * v_perp                  (N, at position_B)
  // and the body the moment
  //   M = -rolling_moment_coefficient * omega * v_perp         (N m).
  // All 0 (the default) is the rotor of Nam et al.: no drag.
  double drag_coefficient = 0.0;            ///< c_d, N s/m per rad/s (SDF rotorDragCoefficient)
  double rolling_moment_coefficient = 0.0;  ///< c_roll, N s per rad/s (SDF rollingMomentCoefficient)
  double motor_constant = 0.0;              ///< k_w, N s^2/rad^2: F = k_w omega^2 (SDF motorConstant); > 0 when a drag term is
  bool has_drag() const { return drag_coefficient > 0 || rolling_moment_coefficient > 0; }
};

/// Rigid-body parameters (eq. (3) of Nam et al.).
struct Body {
  double mass = 1.0;                ///< kg
  Mat3 inertia = Mat3::Identity();  ///< kg m^2, body frame about the CoM
  double gravity = 9.81;            ///< m/s^2
  double drag_translational = 0.0;  ///< k_t, N s/m (same on every axis)
  double drag_yaw = 0.0;            ///< k_r, N m s/rad (yaw only)
};

struct Airframe {
  std::string name;
  std::string source;  ///< where the numbers come from
  std::string notes;   ///< free text (estimates, caveats)
  Body body;
  std::vector<Rotor> rotors;

  int num_rotors() const { return static_cast<int>(rotors.size()); }
  /// True if any rotor has a drag term (Rotor::has_drag).
  bool has_rotor_drag() const {
    for (const Rotor& r : rotors)
      if (r.has_drag()) return true;
    return false;
  }
  /// Hover weight m*g in N.
  double weight() const { return body.mass * body.gravity; }
};

/// Checks every physical condition (mass > 0, inertia SPD, finite numbers, unit axes,
/// command_min < command_max, thrust_coefficient > 0, moment_ratio >= 0, drag_coefficient,
/// rolling_moment_coefficient, motor_constant >= 0 and motor_constant > 0 where a drag term is,
/// 4 <= rotors <= kMaxRotors).
/// Returns true if valid; otherwise false and a message naming the field in *why ("body.mass: ...").
/// A free function, as every non-options object of the validation convention (core/validation.hpp):
/// ValidateOrThrow(airframe, "airframe") throws it.
bool IsValid(const Airframe& airframe, std::string* why);

/// Plausibility gate for a multirotor (on top of IsValid). The ranges, in SI units:
///   errors (the model is meaningless): mass outside [1e-3, 1e4] kg; gravity outside [0.1, 100]
///   m/s^2; a principal moment of inertia outside [1e-9, 1e5] kg m^2; a drag coefficient above 1e3; a rotor farther than
///   100 m from the centre of mass; a thrust limit k_i command_max_i outside [1e-5, 1e6] N; a
///   moment ratio above 10 m; two rotors at the same position (within 1 mm); no rotor with an
///   upward thrust component (a reversible rotor, command_min < 0, counts at either end of its range);
///   warnings (unusual, not wrong): a thrust axis pointing down (z-up body frame: check the
///   FRD->FLU conversion) - not for a reversible rotor, nor on an omnidirectional vehicle (the
///   thrust-weighted sum of the unit axes shorter than 0.1 x the total thrust) - a moment ratio above 1 m, total upward thrust below m g, principal
///   moments violating the rigid-body triangle inequality I_a + I_b >= I_c (the RotorS firefly
///   model's published inertia does: 0.0348 + 0.0459 < 0.0977 kg m^2), a hover allocation
///   [tau_x; tau_y; tau_z; f_z] (per command unit) of rank < 4 (singular values below
///   kRankTolerance * sigma_max) or with condition number above kNearSingularCondition (the
///   shipped presets: 5 to 152).
inline constexpr double kNearSingularCondition = 1e4;
inline constexpr double kRankTolerance = 1e-9;
struct Plausibility {
  std::vector<std::string> errors;    ///< "<key>: <value> <condition>"
  std::vector<std::string> warnings;
};
Plausibility check_plausibility(const Airframe& airframe);

/// Mask with every rotor index < n set.
RotorMask all_rotors(int n);

}  // namespace ftmr
