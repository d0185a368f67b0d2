#pragma once
// TOML airframe files (data/airframes/*.toml). Format (units in brackets):
//
//   name = "..."            source = "..."      notes = "..." (optional)
//   [body]           mass [kg], inertia = [Ixx, Iyy, Izz] or 3x3 rows [kg m^2],
//                    gravity [m/s^2] (default 9.81), drag_translational [N s/m] (default 0),
//                    drag_yaw [N m s/rad] (default 0)
//   [rotor_default]  thrust_coefficient [N/command unit], moment_ratio [m],
//                    command_min, command_max [command units]; optional rotor drag (default 0,
//                    core/airframe.hpp Rotor): drag_coefficient [N s/m per rad/s],
//                    rolling_moment_coefficient [N s per rad/s], motor_constant [N s^2/rad^2]
//                    (required > 0 when a drag term is)
//   [[rotors]]       position = [x, y, z] [m, body FLU], axis = [ax, ay, az] (normalised on load),
//                    spin = "cw" | "ccw", and any rotor_default key overridden per rotor
//
// Required: name, source, [body] mass and inertia, at least 4 (at most kMaxRotors) [[rotors]] each
// with position and spin, and for every rotor all four rotor_default keys (from [rotor_default] or
// the rotor itself). axis defaults to [0, 0, 1]. Numbers may be TOML integers or floats and must be
// finite. Conditions: mass > 0, gravity > 0, drags >= 0, inertia symmetric positive definite,
// axis non-zero, thrust_coefficient > 0, moment_ratio >= 0, command_min < command_max; IsValid()
// is applied last. Rotor keys in messages are 0-based: rotors[0] is the first [[rotors]].
//
// Unknown keys are rejected. Every error names the file, the key (with line where known) and
// the violated condition; a bad file never yields a half-built Airframe. TOML syntax errors
// read "<file>:<line>:<column>: TOML syntax error: <description>".
#include <stdexcept>
#include <string>
#include <string_view>

#include "ftmr/core/airframe.hpp"

namespace ftmr {

/// Thrown for any malformed airframe description. what() = "<file>:<line>: <key>: <condition>".
class AirframeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parses and validates TOML text. `source_name` is used in error messages (e.g. the path).
Airframe parse_airframe(std::string_view toml_text, std::string_view source_name);

/// Largest airframe file load_airframe reads (1 MiB; the presets are < 4 KiB).
inline constexpr unsigned long long kMaxAirframeFileBytes = 1ull << 20;

/// Reads, parses and validates a regular file of at most kMaxAirframeFileBytes. Throws
/// AirframeError (also for an unreadable, non-regular or oversized file).
Airframe load_airframe(const std::string& path);

/// The TOML text of `airframe` in the format above: name, source, notes, [body] (inertia as a
/// diagonal when it is one, else 3x3 rows), then one [[rotors]] table per rotor with every key
/// written out (position, axis, spin, thrust_coefficient, moment_ratio, command_min, command_max).
/// Numbers are written with the fewest digits that read back to the same double, so
/// parse_airframe(format_airframe(a)) reproduces a valid `a` exactly, except that the loader
/// re-normalises each axis (a change of at most a few ulp); strings are
/// TOML basic strings (quotes, backslashes and control characters escaped).
std::string format_airframe(const Airframe& airframe);

}  // namespace ftmr
