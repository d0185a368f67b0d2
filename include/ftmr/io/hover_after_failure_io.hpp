#pragma once
// Output of the hover-after-failure classification (equilibrium/hover_after_failure.hpp): one JSON
// object and a text table. Rotors are 1-based and angles in degrees here (as at the CLI); every
// figure that does not exist is null next to a "<key>_reason" string, never NaN.
//
// JSON: {"airframe": {...}, "options": {...}, "cases": [case...]}, each case
//   {"failed": [1-based], "verdict": "controllable" | "still" | "spinning" | "none", "verdict_reason",
//    "controllable": {"fault_tolerant", "kernel_margin", "status", "hover", "reason"},
//    "still_hover": {"exists", "margin_N", "tilt_deg", "thrusts_N", "max_zero_torque_force_N",
//                    "solvers": {...}, "reason"},
//    "spinning_hover": {"exists", "margin_N", "body_rate_rad_s" [3], "yaw_rate_rad_s", "tilt_deg",
//                       "thrusts_N", "orbit_radius_m", "orbit_speed_m_s", "sense", "rate_at_cap",
//                       "radius_at_cap", "decided_by" ("vehicle" | "rate_cap" | "radius_cap" |
//                       "rate_and_radius_caps": what sets the margin, of the best point found when
//                       there is no hover; rate_at_cap / radius_at_cap refer to that point too),
//                       "min_yaw_damping_N_m_s", "yaw_damping_sweep" [{"yaw_damping_N_m_s",
//                       "margin_N", "yaw_rate_rad_s", "rate_at_cap", "hover"}] (both null with a
//                       reason unless the airframe has no yaw damping and the verdict is spinning
//                       or none), "yaw_damping_study" {"reference_N_m_s", "range_max_N_m_s",
//                       "margin_at_min_N", "bracket_below_N_m_s", "margin_tolerance_N", "note"}
//                       (when computed), "margin_by_sense_N" {"ccw", "cw"}, "best_margin_found_N",
//                       "solvers": {"ipopt": {...}, "nlopt": {...}, "agree", "disagreement_N"},
//                       "theta_pe_zero": {...}, "beats_theta_pe_zero", "reason"}}.
// thrusts_N lists every rotor (a failed one at 0 N).
#include <string>

#include "ftmr/equilibrium/hover_after_failure.hpp"

namespace ftmr::io {

/// Pretty-printed JSON object, newline-terminated. `airframe_file` is echoed.
std::string hover_after_failure_json(const equilibrium::HoverAfterFailureReport& report, const std::string& airframe_file);

/// Text table (one row per failure set) followed by the reasons.
std::string hover_after_failure_text(const equilibrium::HoverAfterFailureReport& report, const std::string& airframe_file);

}  // namespace ftmr::io
