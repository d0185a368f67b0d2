#pragma once
// What PX4 parameters do not carry - mass, inertia, thrust in newtons - supplied by the user as
// a small TOML overlay or CLI flags (docs/importers.md "Overlay"). Nothing is guessed.
//
// Overlay file (every key optional; unknown keys refused):
//   source = "where these numbers come from"      (copied into the airframe's notes)
//   mass = 2.0                                     kg, > 0
//   inertia = [Ixx, Iyy, Izz] | [[..], [..], [..]]  kg m^2, symmetric positive definite
//   max_thrust_per_rotor = 8.54858                 N, > 0: the thrust at full command of the
//                                                  rotor(s) with the largest CA_ROTORi_CT
//   gravity = 9.81                                 m/s^2, > 0 (default 9.81)
//   [rotor_default]                                rotor drag of every rotor (docs/rotor-drag.md):
//   drag_coefficient = 8.06428e-05                 c_d, N s/m per rad/s, >= 0 (SDF rotorDragCoefficient)
//   rolling_moment_coefficient = 1e-06             c_roll, N s per rad/s, >= 0 (SDF rollingMomentCoefficient)
//   motor_constant = 8.54858e-06                   k_w, N s^2/rad^2, > 0: F = k_w omega^2 (SDF motorConstant);
//                                                  required where a drag term > 0 is given
//   [[rotors]]                                     optional, one table per PX4 rotor in CA_ROTOR order
//   drag_coefficient = ...                         (exactly CA_ROTOR_COUNT of them): the same keys,
//                                                  overriding [rotor_default] for that rotor
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ftmr/core/eigen_types.hpp"
#include "ftmr/import/import_error.hpp"

namespace ftmr::import {

/// Rotor drag constants of the overlay (each optional; core/airframe.hpp Rotor has the law).
struct OverlayRotorDrag {
  std::optional<double> drag_coefficient;            ///< c_d, N s/m per rad/s (>= 0)
  std::optional<double> rolling_moment_coefficient;  ///< c_roll, N s per rad/s (>= 0)
  std::optional<double> motor_constant;              ///< k_w, N s^2/rad^2 (> 0)
  bool any() const { return drag_coefficient || rolling_moment_coefficient || motor_constant; }
};

struct VehicleOverlay {
  std::optional<double> mass;                  ///< kg
  std::optional<Mat3> inertia;                 ///< kg m^2
  std::optional<double> max_thrust_per_rotor;  ///< N
  std::optional<double> gravity;               ///< m/s^2
  std::string source;                          ///< provenance of these values (may be empty)
  std::string file;                            ///< the overlay file ("" for flags), for messages
  OverlayRotorDrag rotor_default;              ///< [rotor_default]: every rotor
  std::vector<OverlayRotorDrag> rotors;        ///< [[rotors]]: per PX4 rotor (empty: none given)
  std::string rotors_where;                    ///< "<file>:<line>: rotors" of [[rotors]], for messages
  /// True if any rotor drag constant is given.
  bool has_rotor_drag() const;
  /// Rotor i's constants: its [[rotors]] entry where set, else [rotor_default].
  OverlayRotorDrag rotor_drag(size_t i) const;
};

/// Parses overlay TOML text; ImportError "<file>:<line>: <key>: <condition>".
VehicleOverlay parse_overlay(std::string_view toml_text, std::string_view source_name);
/// Reads and parses an overlay file. Throws ImportError.
VehicleOverlay load_overlay(const std::string& path);

/// Values of `over` replace those of `base` where set (flags over a file). A rotor_default drag
/// constant of `over` replaces that constant for every rotor of `base` (its [[rotors]] entries too).
VehicleOverlay merged(const VehicleOverlay& base, const VehicleOverlay& over);

/// Inertia from 3 values (diagonal Ixx, Iyy, Izz) or 9 (row-major 3x3), checked finite,
/// symmetric and positive definite. ImportError "<key>: <condition>" otherwise.
Mat3 inertia_from_values(const std::vector<double>& values, const std::string& key);

}  // namespace ftmr::import
