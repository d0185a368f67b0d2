#pragma once
// PX4 control-allocation parameters -> ftmr rotors. Formats, frames and the derivation of every
// sign: docs/importers.md ("PX4 parameters").
//
// Inputs (detected from the first line that is neither blank nor a '#' comment):
//   * QGroundControl .params: rows "vehicle-id<TAB>component-id<TAB>NAME<TAB>value<TAB>type",
//     type 1..10 (MAV_PARAM_TYPE; 6 = INT32, 9 = REAL32);
//   * Mission Planner: rows "NAME,VALUE";
//   * PX4 airframe script: "param set-default NAME VALUE" (or "param set NAME VALUE") lines; every
//     other line of the shell script is ignored.
// Parameters read (PX4 src/modules/control_allocator/module.yaml; rotor i 0-based, i < 12):
//   CA_ROTOR_COUNT (required); CA_ROTORi_PX/PY/PZ (m, body FRD, origin at the centre of gravity,
//   default 0); CA_ROTORi_AX/AY/AZ (thrust direction, normalised, default (0, 0, -1));
//   CA_ROTORi_CT (default 6.5); CA_ROTORi_KM (torque/thrust, positive = CCW, default 0.05);
//   CA_ROTORi_TILT (0 = none, default 0). Parameters outside the CA_ROTOR namespace are ignored.
// Refused (ImportError "<file>:<line>: <NAME>: <condition>"): a malformed row or value, a
// non-finite value, an unknown CA_ROTOR* name, a name given twice, CA_ROTOR_COUNT missing or
// outside 1..12, a rotor below CA_ROTOR_COUNT with no parameter at all (index gap), a zero axis,
// CT <= 0, and any CA_ROTORi_TILT != 0 (a tilt servo the file does not define, CA_SV_TL_COUNT < k,
// is named as such; a defined one is refused too: ftmr imports fixed rotor axes only).
// Rotors at or above CA_ROTOR_COUNT are ignored (a QGC export lists all twelve).
#include <string>
#include <string_view>
#include <vector>

#include "ftmr/core/eigen_types.hpp"
#include "ftmr/import/import_error.hpp"

namespace ftmr::import {

/// One rotor as PX4 describes it, in PX4's body frame FRD.
struct Px4Rotor {
  Vec3 position_FRD = Vec3::Zero();      ///< m, CA_ROTORi_PX/PY/PZ
  Vec3 axis_FRD = Vec3(0.0, 0.0, -1.0);  ///< CA_ROTORi_AX/AY/AZ, normalised (unit)
  double thrust_coefficient = 6.5;       ///< CA_ROTORi_CT (> 0)
  double moment_ratio = 0.05;            ///< CA_ROTORi_KM, m, signed: > 0 counter-clockwise
};

struct Px4Geometry {
  std::string source;             ///< the file name given to the parser
  std::string format;             ///< "qgc", "mission_planner" or "airframe_script"
  std::vector<Px4Rotor> rotors;   ///< CA_ROTOR_COUNT rotors, index = PX4 rotor index
  std::vector<std::string> defaulted;  ///< parameters of rotors < CA_ROTOR_COUNT taken from PX4's defaults
  int ignored_rotor_parameters = 0;    ///< CA_ROTORj_* with j >= CA_ROTOR_COUNT (ignored)
};

/// PX4 supports at most 12 rotors (NUM_ROTORS_MAX), rotor indices 0..11.
inline constexpr int kPx4MaxRotors = 12;

/// Parses parameter text; `source_name` is used in messages. Throws ImportError.
Px4Geometry parse_px4_params(std::string_view text, std::string_view source_name);

/// Reads and parses a file (regular, at most kMaxImportFileBytes). Throws ImportError.
Px4Geometry load_px4_params(const std::string& path);

}  // namespace ftmr::import
