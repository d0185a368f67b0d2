#pragma once
// PX4 control-allocation parameters -> ftmr rotors. Formats, frames and the derivation of every
// sign: docs/importers.md ("PX4 parameters").
//
// Inputs (detected from the first line that is neither blank nor a '#' comment):
//   * QGroundControl .params: rows "vehicle-id<TAB>component-id<TAB>NAME<TAB>value<TAB>type",
//     type 1..10 (MAV_PARAM_TYPE; 6 = INT32, 9 = REAL32);
//   * Mission Planner: rows "NAME,VALUE";
//   * PX4 airframe script: "param set-default [-s] NAME VALUE" or "param set [-s] NAME VALUE [fail]"
//     lines (also after "if", "then", "else" or a ";" on the same line); every other line of the
//     shell script, and a param line of a name the importer does not read, is ignored.
// Parameters read (PX4 src/modules/control_allocator/module.yaml; rotor i 0-based, i < 12):
//   CA_ROTOR_COUNT (required); CA_ROTORi_PX/PY/PZ (m, body FRD, origin at the centre of gravity,
//   default 0); CA_ROTORi_AX/AY/AZ (thrust direction, normalised, default (0, 0, -1));
//   CA_ROTORi_CT (default 6.5); CA_ROTORi_KM (torque/thrust, positive = CCW, default 0.05);
//   CA_ROTORi_TILT (0 = none, default 0); CA_R_REV (bitmask, bit i: rotor i is reversible, its
//   command range is [-1, 1] instead of [0, 1]; default 0). Other parameters are ignored.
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
  bool reversible = false;               ///< bit i of CA_R_REV: thrust CT u with u in [-1, 1]
};

struct Px4Geometry {
  std::string source;             ///< the file name given to the parser
  std::string format;             ///< "qgc", "mission_planner" or "airframe_script"
  std::vector<Px4Rotor> rotors;   ///< CA_ROTOR_COUNT rotors, index = PX4 rotor index
  std::vector<std::string> defaulted;  ///< parameters of rotors < CA_ROTOR_COUNT taken from PX4's defaults
  int ignored_rotor_parameters = 0;    ///< CA_ROTORj_* with j >= CA_ROTOR_COUNT (ignored)
  int reversible_mask = 0;             ///< CA_R_REV as given (0 if absent)
};

/// Does the geometry look normalised, i.e. scaled to an arm of about 1 m (PX4's allocation is
/// scale-free, so many airframe scripts write unit arms)? `why` says which rule fired.
struct Px4GeometryScale {
  double arm_length_m = 0;  ///< max_i hypot(PX_i, PY_i): the farthest rotor from the z axis, m
  bool normalised = false;
  std::string why;          ///< e.g. "every rotor at hypot(PX, PY) = 1 (unit arm)"
};
/// Rules (docs/importers.md I2a): normalised iff arm_length >= 0.95 m and either every rotor's
/// hypot(PX, PY) is 1 within 1e-3 (a unit circle), or the largest |PX|, |PY| is 1 within 1e-6
/// (a unit square or unit coordinates). A real 2 m span vehicle can be imported with an explicit
/// scale of 1.
Px4GeometryScale px4_geometry_scale(const Px4Geometry& geometry);

/// Every rotor position times k (> 0, finite; ImportError otherwise). Axes, CT, KM unchanged.
Px4Geometry scaled(const Px4Geometry& geometry, double k);

/// PX4 supports at most 12 rotors (NUM_ROTORS_MAX), rotor indices 0..11.
inline constexpr int kPx4MaxRotors = 12;

/// Parses parameter text; `source_name` is used in messages. Throws ImportError.
Px4Geometry parse_px4_params(std::string_view text, std::string_view source_name);

/// Reads and parses a file (regular, at most kMaxImportFileBytes). Throws ImportError.
Px4Geometry load_px4_params(const std::string& path);

}  // namespace ftmr::import
