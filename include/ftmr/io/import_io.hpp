#pragma once
// Output of import-airframe (import/consistency.hpp, import/convert.hpp): the consistency report
// as one JSON object or a text table, and a short text summary of an imported airframe. Rotors are
// 1-based here as at every CLI (rotor k = PX4 CA_ROTOR{k-1} = Gazebo motorNumber k-1); angles in
// degrees.
//
// JSON: {"a": {"name", "file", "rotors"}, "b": {...}, "matching": "number" | "position",
//        "tolerances": {"position_m", "axis_deg", "relative_thrust", "moment_ratio_m", "drag_relative"},
//        "consistent": bool, "rotors_differing": int, "drag_compared": int (pairs whose rotor drag
//        was compared), "uniform_scale": k or null (positions agree up to B = k A),
//        "differences": [vehicle-level strings],
//        "rotors": [{"rotor_a", "rotor_b" (1-based), "label_a", "label_b", "position_a_m" [3],
//                    "position_b_m" [3], "position_difference_m", "axis_angle_deg", "spin_a",
//                    "spin_b", "relative_thrust_a", "relative_thrust_b", "moment_ratio_a_m",
//                    "moment_ratio_b_m", "scaled_position_difference_m" (|k p_a - p_b| or null),
//                    "reversible_a", "reversible_b", "drag_a", "drag_b" (null: no rotor drag, else
//                    {"drag_coefficient", "rolling_moment_coefficient", "motor_constant"}),
//                    "nearest_rotor_b" (1-based), "differences": [...]}]}
#include <string>

#include "ftmr/core/airframe.hpp"
#include "ftmr/import/consistency.hpp"

namespace ftmr::io {

/// One side of a comparison, for the output.
struct ComparedSide {
  std::string name;  ///< "PX4 parameters", "Gazebo SDF"
  std::string file;
};

/// Pretty-printed JSON object, newline-terminated.
std::string consistency_json(const import::ConsistencyReport& report, const ComparedSide& a, const ComparedSide& b);

/// Text table (one row per matched pair) followed by the differences and the verdict.
std::string consistency_text(const import::ConsistencyReport& report, const ComparedSide& a, const ComparedSide& b);

/// A few lines: name, mass, inertia diagonal, one row per rotor (position, axis, spin, moment
/// ratio, max thrust, rotor drag where set), and the output file.
std::string imported_airframe_text(const Airframe& airframe, const std::string& out_file);

}  // namespace ftmr::io
