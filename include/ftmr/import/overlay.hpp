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
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ftmr/core/eigen_types.hpp"
#include "ftmr/import/import_error.hpp"

namespace ftmr::import {

struct VehicleOverlay {
  std::optional<double> mass;                  ///< kg
  std::optional<Mat3> inertia;                 ///< kg m^2
  std::optional<double> max_thrust_per_rotor;  ///< N
  std::optional<double> gravity;               ///< m/s^2
  std::string source;                          ///< provenance of these values (may be empty)
};

/// Parses overlay TOML text; ImportError "<file>:<line>: <key>: <condition>".
VehicleOverlay parse_overlay(std::string_view toml_text, std::string_view source_name);
/// Reads and parses an overlay file. Throws ImportError.
VehicleOverlay load_overlay(const std::string& path);

/// Values of `over` replace those of `base` where set (flags over a file).
VehicleOverlay merged(const VehicleOverlay& base, const VehicleOverlay& over);

/// Inertia from 3 values (diagonal Ixx, Iyy, Izz) or 9 (row-major 3x3), checked finite,
/// symmetric and positive definite. ImportError "<key>: <condition>" otherwise.
Mat3 inertia_from_values(const std::vector<double>& values, const std::string& key);

}  // namespace ftmr::import
