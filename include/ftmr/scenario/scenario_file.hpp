#pragma once
// Scenario files (data/scenarios/*.toml): a ScenarioSpec as data. Format (units in the key
// names: _m, _s, _deg, _N, ...; angles in degrees, converted to radians on load):
//
//   name = "III"                      letters, digits, '_', '-', '.' (output file names)
//   source = "..."                    where the set-up comes from (required, non-empty)
//   notes = "..."                     optional
//   kind = "waypoint"                 hover_monte_carlo | initial_condition_grid | waypoint
//   published = "table4"              none | table3_scenario_I | authors_grid_81x81 |
//                                     table3_scenario_II | table4 (figures paired in the report)
//   airframe = "../airframes/x.toml"  relative to this file's folder
//   failed_rotor = 4                  1-based (the paper's R4)
//   controllers = ["PD", "SMC", "BSC"]   non-empty, no duplicates
//   gains = "paper"                   paper | code (absent = derived = code, scenario/spec.hpp)
//   bsc_filter_bandwidth_rad_s = 100  BSC command filter (> 0 rad/s, or "spin_scaled"; absent =
//                                     spin_scaled: kBscFilterSpinRatio x |psi_dot_PE|, scenario/spec.hpp)
//   thrust_allocation = "unclipped"   NDI command outside the rotor limits: unclipped (the paper's) |
//                                     limit_aware | derived (absent = derived = limit_aware, control/ndi_ftc.hpp)
//   [simulation]   step_s, duration_s (required, > 0, duration >= step), excess_threshold_N
//                  (>= 0, default 1e-9), metrics_window_s = [start, end] (default: whole run)
//   [start]        waypoint: position_m = [x, y, z] (required, z > 0), velocity_m_s,
//                  attitude_deg = [roll, pitch, yaw], body_rates_deg_s (default 0);
//                  hover kinds: altitude_m (> 0; attitude from the draws / the grid)
//   [planner]      phi_pe_deg (number, "paper" = 40 deg, or "optimal"; absent = optimal for the
//                  airframe flown), asmp_horizon_s (> 0, or "minimal_certified" for eq. (29); absent
//                  = minimal certified), psmp_amplitude ("margin" = derived, the default; "bound35" =
//                  the paper's amplitude_fraction x (35) only) or psmp_max_amplitude_deg (a given cap)
//                  or psmp_fixed_amplitude_deg (a constant amplitude, [0, 90) deg, bound (35) not
//                  enforced: the authors' code), psmp_frequency_factor (omega_p / psi_dot_PSMP in
//                  [0.5, 2], default 1 = eq. (34)),
//                  psmp_margin ("10%" of F_max, the default, or newtons "0.5" / "0.5N"),
//                  attitude_replanning, heading_tolerance_deg, lookahead_distance_m,
//                  switch_on_closest_approach, hold_time_s, eps_attitude_rad, eps_pe_rad,
//                  eps_position_m, replan_every_orbit, min_replan_interval_s,
//                  amplitude_fraction (each optional; defaults of PlannerOptions)
//   [monte_carlo]  hover_monte_carlo only: runs (>= 1), seed (>= 0), phi0_mean_deg, phi0_sd_deg
//                  (>= 0), theta0_deg
//   [grid]         initial_condition_grid only: range_deg = [lo, hi] (|.| < 90, lo <= hi),
//                  step_deg (> 0), phi_pe_candidates_deg (non-empty)
//   [route]        waypoint only (required): waypoints_m = [[x, y], ...] (1..32, last = goal),
//                  safe_zone_radius_m (> 0), switching_radius_m (> 0), plan_with_rrt_star
//   [field]        waypoint only: obstacles_m = [[x_min, y_min, width, height], ...] (width,
//                  height > 0), inflation_m (>= 0)
//   [flight]       waypoint only: position_gain_rad_per_m (> 0), run_standalone,
//                  stop_after_arrival_s (>= 0; default: never)
//   [rrt_star]     waypoint only: box_m = [x_min, x_max, y_min, y_max], planning_inflation_m,
//                  goal_tolerance_m, range_m, iterations, seed (>= 1), simplify, goal_bias,
//                  time_limit_s, collision_resolution_m
//   [pre_failure]  waypoint only: the healthy flight before the failure (docs/authors-code.md
//                  A10, control/healthy_flight.hpp), flown from [start] at simulation.step_s:
//                  duration_s (required, > 0: the failure time; the failed runs start at its end
//                  with t = 0), goal_m = [x, y] (required), tilt_limit_deg (in (0, 90); 10),
//                  position_gain_rad_per_m (> 0; 0.1), velocity_gain_rad_s_per_m (>= 0; 0)
//   [governor_comparison]  waypoint only: runs, controller, noise_sd_m, noise_period_s,
//                  noise_seed, filter_wn_rad_s, stop_on_collision, stop_after_arrival_s, and
//                  horizon_sweep_s (1 to 64 horizons > 0 s: the sweep of --governor-horizon-sweep),
//                  [governor_comparison.governor] variant (one_step | predictive; one_step),
//                  period_s, horizon_s, roll_min_deg, roll_max_deg, input_set (exact | code),
//                  method (slsqp | cobyla) (the one-step governor), and
//                  [governor_comparison.predictive] period_s, horizon_steps (1-400), blocks
//                  (1-16, <= horizon_steps), model_step_s (divides period_s; absent = step_s, the
//                  simulator's; simulate-scenario --dt moves it with the step), roll_min_deg,
//                  roll_max_deg (in (-90, 90)), weight_path, weight_attitude, weight_altitude,
//                  weight_saturation (>= 0), max_evaluations (>= 1), xtol_deg (> 0)
//                  (baselines/predictive_governor.hpp)
//
// Unknown keys and tables are rejected, as are wrong types, NaN / inf, and every violated
// condition above. Every error names the file, the line, the key and the condition:
// ScenarioFileError("<file>:<line>: <key>: <condition>"); TOML syntax errors read
// "<file>:<line>:<column>: TOML syntax error: <description>". The loaded spec is validated
// last (ScenarioSpec::validate). toml++ stays private to the loader.
#include <stdexcept>
#include <string>
#include <string_view>

#include "ftmr/scenario/spec.hpp"

namespace ftmr {

/// Thrown for any malformed scenario file. what() = "<file>:<line>: <key>: <condition>".
class ScenarioFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parses and validates TOML text. `source_name` names it in messages and is the base of a
/// relative airframe path (its folder).
ScenarioSpec parse_scenario(std::string_view toml_text, std::string_view source_name);

/// Largest scenario file load_scenario_file reads (1 MiB; the shipped ones are < 8 KiB).
inline constexpr unsigned long long kMaxScenarioFileBytes = 1ull << 20;

/// Reads, parses and validates a regular file of at most kMaxScenarioFileBytes. Throws
/// ScenarioFileError (also for a missing, unreadable, non-regular or oversized file).
ScenarioSpec load_scenario_file(const std::string& path);

}  // namespace ftmr
