#pragma once
// Imported descriptions -> ftmr rotors and airframes (docs/importers.md "Frame conversion").
//
// PX4 (body FRD) -> ftmr (body FLU, core/conventions.hpp): with T = diag(1, -1, -1) (a rotation
// by pi about x, det T = +1),
//   position_B = T p = (PX, -PY, -PZ),   axis_B = T a / |a| = (AX, -AY, -AZ) / |a|,
//   spin = ccw if KM > 0 else cw,        moment_ratio = |KM|,
//   relative thrust = CT / max_j CT_j.
// This is the only choice for which ftmr's effectiveness column of rotor i equals T applied to the
// force and to the moment of PX4's column [CT (p x a) - CT KM a; CT a], up to the positive
// newton scale of the overlay (derivation in docs/importers.md; checked in tests/import).
// Airframes are written with thrust_coefficient 1, command_max = the rotor's max thrust in N (so
// that commands are newtons as in the other presets) and command_min = 0, or -command_max for a
// reversible rotor (PX4 CA_R_REV bit set: command u in [-1, 1]; SDF <reversible>true: thrust
// sign(omega) k omega^2 with |omega| <= maxRotVelocity).
#include <optional>
#include <string>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/import/overlay.hpp"
#include "ftmr/import/px4_params.hpp"
#include "ftmr/import/sdf_model.hpp"

namespace ftmr::import {

/// Rotor drag constants of one rotor (core/airframe.hpp Rotor; docs/rotor-drag.md).
struct RotorDragConstants {
  double drag_coefficient = 0;            ///< c_d, N s/m per rad/s (SDF rotorDragCoefficient)
  double rolling_moment_coefficient = 0;  ///< c_roll, N s per rad/s (SDF rollingMomentCoefficient)
  double motor_constant = 0;              ///< k_w, N s^2/rad^2 (SDF motorConstant; > 0 where a drag term is)
};

/// A rotor of an imported description, in the ftmr body frame B (FLU).
struct ImportedRotor {
  std::string label;               ///< "CA_ROTOR0" or "motorNumber 0 (rotor_0)"
  Vec3 position_B = Vec3::Zero();  ///< m
  Vec3 axis_B = Vec3::UnitZ();     ///< unit
  Spin spin = Spin::kCW;
  double relative_thrust = 1.0;    ///< max thrust / the largest max thrust of the vehicle, (0, 1]
  double moment_ratio = 0.0;       ///< m, >= 0
  bool reversible = false;         ///< thrust of both signs: command range [-max, max] (PX4 CA_R_REV, SDF <reversible>)
  /// Rotor drag where the description has it: an SDF model always (its plugin values or Gazebo's
  /// defaults), PX4 parameters only with an overlay or flags that give some constant.
  std::optional<RotorDragConstants> drag;
};

/// PX4 rotors in FLU (the conversion above), in PX4's rotor order, with the rotor drag of
/// `overlay` (rotor i: its [[rotors]] entry, else [rotor_default]; none where neither gives a
/// constant). ImportError when the overlay has [[rotors]] but not one per PX4 rotor, or gives a
/// rotor a drag term > 0 without a motor_constant ("CA_ROTORi: motor_constant: required ...").
std::vector<ImportedRotor> rotors_from_px4(const Px4Geometry& geometry, const VehicleOverlay& overlay = {});
/// SDF rotors in motor-number order.
std::vector<ImportedRotor> rotors_from_sdf(const SdfModel& model);

/// Name, source and notes of an imported airframe (name must be non-empty).
struct AirframeLabel {
  std::string name;
  std::string source;
  std::string notes;
};

/// The airframe of PX4 parameters plus an overlay. Requires overlay.mass, .inertia and
/// .max_thrust_per_rotor: a missing one is ImportError "<flag or key>: required ..." naming the
/// overlay key and the CLI flag. Rotor i gets command_max = max_thrust_per_rotor * CT_i / max CT
/// and the overlay's rotor drag (rotors_from_px4; 0 where none is given).
/// The result passes IsValid and the plausibility gate, else ImportError with the gate's message.
Airframe airframe_from_px4(const Px4Geometry& geometry, const VehicleOverlay& overlay, const AirframeLabel& label);

/// The airframe of an SDF model: mass and inertia of base_link, rotors in motor-number order with
/// command_max = motorConstant * maxRotVelocity^2, drag_coefficient = rotorDragCoefficient,
/// rolling_moment_coefficient = rollingMomentCoefficient, motor_constant = motorConstant.
/// Gravity 9.81. Same gate as above.
Airframe airframe_from_sdf(const SdfModel& model, const AirframeLabel& label);

}  // namespace ftmr::import
