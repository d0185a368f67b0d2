#pragma once
// One closed-loop scenario run of Nam et al. Section 5: a faulty quadrotor (rotor `failed_rotor`
// lost at t_fail) under the NDI FTC (control/ndi_ftc.hpp) with one of two reference sources:
//
//  * stand-alone FTC (docs/authors-code.md A9):
//      hover:          phi_d = theta_d = 0, z_d = z_ref
//      position law:   phi_d   = K [(x_d - x) sin psi - (y_d - y) cos psi]          (rad, K in rad/m)
//                      theta_d = K [(x_d - x) cos psi + (y_d - y) sin psi],  K = 0.1
//                      (first and second derivatives of the reference set to 0, as in the code)
//  * the real-time Planner (planner/planner.hpp, Algorithm 1): ASMP -> PE hold -> PSMP legs
//    toward the waypoints -> PE hold inside the safe zone.
//  * the reference-governor baseline (baselines/reference_governor.hpp, paper ref. [26]) on the
//    same route (planner.waypoints, planner.switching_radius): every governor period it
//    (governor.variant: the authors' one-step governor, or the N-step predictive governor,
//    which is also given the filter state below and the controller options)
//    returns a roll command phi_c; phi_d, phi_dot_d, phi_ddot_d are the output of a critically damped second-order filter
//      phi_f'' = wn^2 (phi_c - phi_f) - 2 wn phi_f',  wn = governor.filter_wn,
//    integrated by semi-implicit Euler at the loop step dt, phi_f(0) = phi(0), phi_f'(0) = 0;
//    theta_d = 0 (and derivatives 0), z_d = z_ref constant.
// Position noise (scenario III, docs/authors-code.md A15): N(0, noise.sd) on the
// measured x, y, z seen by the reference source only (planner / governor / position law; the
// FTC and the bookkeeping use the clean state), a new draw every noise.period s
// (piecewise constant), from std::mt19937_64(noise.seed).
// Computation time (planner / governor only): std::chrono::steady_clock around Planner::step()
// (every sample) or ReferenceGovernor::step() / PredictiveGovernor::step() (every governor
// period), nothing else (no I/O inside the timed region).
//
// The planner and the position law see the state in the paper frame P (planner/
// quad_fault_model.hpp: Euler angles of R_WP, rates in P); for the paper airframe with rotor R4
// lost, P = B. The closed loop itself is control/closed_loop.hpp (its metrics are reported
// unchanged in `loop`). This file adds the scenario bookkeeping computed at every sample t_k
// (separate from the reference source: both see the same samples):
//   distance to the goal d_k = |(x_d, y_d) - (x_k, y_k)| (m); arrival = first t_k with
//   d_k <= planner.safe_zone_radius; signed altitude error z_d - z at the largest |z_d - z| in the
//   metrics window (upstream_grid.json "alt_err_signed_m"); the RMSE against the final
//   attitude target (see rmse_target_rad); collisions of (x_k, y_k) with
//   axis-aligned obstacle rectangles grown by `field.inflation` (scenario III).
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/baselines/predictive_governor.hpp"
#include "ftmr/baselines/reference_governor.hpp"
#include "ftmr/control/closed_loop.hpp"
#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/airframe.hpp"
#include "ftmr/core/geometry2d.hpp"
#include "ftmr/core/state.hpp"
#include "ftmr/planner/planner.hpp"

namespace ftmr {

class Recorder;

/// True if the point (x, y) lies in `o` grown by `inflation` >= 0 on every side (a rectangle
/// with square corners: conservative by at most (sqrt 2 - 1) inflation at the corners).
bool point_in_obstacle(const Obstacle& o, double x, double y, double inflation) noexcept;

enum class ReferenceSource {
  kStandaloneHover,     ///< phi_d = theta_d = 0, z_d = z_ref
  kStandalonePosition,  ///< proportional position law toward the goal (last waypoint of the route; scenario II, authors' code)
  kPlanner,             ///< Planner (Algorithm 1)
  kGovernor,            ///< reference-governor baseline (paper ref. [26]) on planner.waypoints
};
const char* to_string(ReferenceSource s) noexcept;

/// At most this many obstacles in a field: every step checks each of them (and RRT* every edge),
/// so the count multiplies the work of every run (docs/limits.md; scenario III has 10).
inline constexpr size_t kMaxObstacles = 1000;

/// The obstacle field of a run (scenario III): collision check of (x_k, y_k) against every
/// rectangle grown by `inflation`, clearance to the raw rectangles.
struct ObstacleField {
  std::vector<Obstacle> obstacles;   ///< empty = no collision check
  double inflation = 0.0;            ///< m, >= 0: vehicle radius added to every obstacle
};

/// Position noise on the measured x, y, z seen by the reference source (see the file comment).
struct PositionNoise {
  double sd = 0.0;                   ///< m, >= 0 (scenario III paper: 0.01 m)
  double period = 0.01;              ///< s, > 0 (code: 10 ms, piecewise constant)
  std::uint64_t seed = 1;            ///< std::mt19937_64 seed
};

/// Which reference governor flies kGovernor.
enum class GovernorVariant {
  kOneStep,     ///< the authors' one-step governor (baselines/reference_governor.hpp), "one_step"
  kPredictive,  ///< the N-step predictive governor (baselines/predictive_governor.hpp), "predictive"
};
const char* to_string(GovernorVariant v) noexcept;

/// The reference-governor baseline (kGovernor): its variant, options and the roll-command filter.
struct GovernorBaseline {
  GovernorVariant variant = GovernorVariant::kOneStep;
  ReferenceGovernorOptions options;         ///< kOneStep: period, horizon, input set, solver
  PredictiveGovernorOptions predictive;     ///< kPredictive: period, horizon, blocks, weights
  double filter_wn = 20.0;           ///< rad/s, > 0: wn of the roll-command filter
  /// s: the period of the variant flown.
  double period() const noexcept { return variant == GovernorVariant::kPredictive ? predictive.period : options.period; }
};

/// Early end of a run that has settled on the periodic equilibrium (PE) of its attitude target
/// (docs/envelope.md "Early end"). The target phi_T is planner.phi_pe with the planner (counted
/// only once the planner holds phi_PE for good, PlannerPhase::kArrived: after the ASMP of a run
/// without a route, or inside the safe zone) and 0 for the stand-alone
/// hover (the position law and the governor have no fixed target: never ended early); its PE
/// (planner/periodic_equilibrium.hpp, the onboard model) gives q_T, r_T and the period
/// 2 pi / |psi_dot_T|. A sample t_k (P frame) HOLDS when
///   |phi - phi_T| + |theta|             <= attitude_tolerance
///   |p| + |q - q_T| + |r - r_T|         <= rate_fraction |psi_dot_T|
///   |v_z|                               <= vz_tolerance
/// and the run ends at the first sample that has held, with every sample in between, for
/// `periods` PE periods (t_k - t_first >= periods * period - dt / 2). A target without a PE
/// (periodic_equilibrium not ok) is never ended early. Crashes end a run as before
/// (ClosedLoopOptions::stop_on_crash).
struct PeHoldStop {
  bool enabled = false;
  double attitude_tolerance = 0.05;  ///< rad, > 0
  double rate_fraction = 0.05;       ///< of |psi_dot_T|, > 0
  double vz_tolerance = 0.05;        ///< m/s, > 0
  double periods = 2.0;              ///< PE periods, >= 0
};

/// Early ends of a run. All use ClosedLoopHooks::stop: the run is simulated once.
struct RunStops {
  /// Stop the run at the first collision sample (otherwise the first one is only recorded).
  bool on_collision = false;
  /// s, >= 0 (+inf = never): end the run at the first sample t_k >= arrival + this (nearest
  /// step; needs a route).
  double after_arrival = std::numeric_limits<double>::infinity();
  /// End the run once it holds the PE of its target (PeHoldStop).
  PeHoldStop pe_hold;
};

struct ScenarioRunOptions {
  NdiFtcOptions controller;          ///< law and gains (defaults: Table 2)
  ReferenceSource reference = ReferenceSource::kStandaloneHover;
  /// Planner configuration (kPlanner) and THE ROUTE of every source: planner.waypoints
  /// (last = goal; flown by the planner and the governor, the goal of the position law),
  /// planner.safe_zone_radius (arrival) and planner.switching_radius (planner and governor).
  /// With planner.num_waypoints > 0 the goal figures (distance, arrival) are reported.
  PlannerOptions planner;
  GovernorBaseline governor;         ///< kGovernor only
  PositionNoise noise;
  double position_gain = 0.1;        ///< rad/m, K of the position law; > 0
  /// m, z_d of the stand-alone sources and the governor; unset = z(0). (The planner keeps
  /// z_d = z at its first plan.)
  std::optional<double> z_ref;
  ClosedLoopOptions loop;            ///< dt, duration, failed rotor, t_fail, metrics window, crash
  ObstacleField field;               ///< scenario III; empty = no collision check
  RunStops stop;

  /// True if the run has a route (goal figures are reported).
  bool has_route() const noexcept { return planner.num_waypoints > 0; }
  /// true if valid, else false and "<key>: expected ..., got ..." in *why (also for invalid
  /// loop / controller / planner / governor options, with their member path: "loop.dt: ...").
  bool IsValid(std::string* why) const;
};

struct [[nodiscard]] ScenarioRunReport {
  ClosedLoopReport loop;             ///< metrics of control/closed_loop.hpp
  ReferenceSource reference = ReferenceSource::kStandaloneHover;
  /// Signed z_d - z (m) at the sample of largest |z_d - z| inside the metrics window.
  double alt_err_signed_m = 0;
  /// RMSE (rad) over the metrics window of [phi - phi_T, theta] against the FINAL attitude
  /// target instead of the time-varying reference: phi_T = phi_PE with the planner (the
  /// "convergence to the designed PE state" of Table 3), 0 for stand-alone hover; for the
  /// position law the reference itself (then equal to loop.rmse_attitude_rad).
  double rmse_target_rad = 0;
  // Goal bookkeeping (valid if options.has_route()):
  std::optional<double> arrival_time_s;  ///< s, first sample with distance <= safe_zone_radius
  double final_distance_m = 0;           ///< m, at the last sample
  double min_distance_m = 0;             ///< m, over the run
  bool inside_at_end = false;            ///< final_distance_m <= safe_zone_radius
  // Planner bookkeeping (kPlanner):
  int planner_replans = 0;               ///< Planner::replan_count() at the end
  PlannerPhase final_phase = PlannerPhase::kIdle;
  long planner_infeasible_samples = 0;   ///< samples whose PlannerOutput status != kOk
  double initial_asmp_horizon_s = 0;     ///< s, T^A of the first ASMP
  bool initial_asmp_certified = false;   ///< eq. (29) held for the first ASMP
  // Computation time of the reference source (kPlanner, kGovernor), steady_clock:
  long compute_calls = 0;                ///< Planner::step() / ReferenceGovernor::step() calls
  double compute_time_mean_s = 0;        ///< s, mean per call (0 if no call)
  double compute_time_max_s = 0;         ///< s, worst call
  /// governor periods whose status != kOk (predictive: kFailed or kInvalidState; an exhausted
  /// evaluation budget is its normal end)
  long governor_failed_solves = 0;
  // Collisions (obstacles non-empty):
  bool collided = false;
  std::optional<double> collision_time_s;  ///< s, first sample inside an inflated obstacle
  int collision_obstacle = -1;             ///< index into options.field.obstacles (-1: none)
  // PE hold (options.stop.pe_hold):
  bool pe_hold_stop = false;               ///< the run ended early, holding the PE of its target
  std::optional<double> pe_hold_since_s;   ///< s, first sample of the hold that ended it
  double min_clearance_m = 0;  ///< m, min over samples of the distance to the nearest raw obstacle
};

/// Simulates one run from x0 (frame B, core/state.hpp) at t = 0. `recorder` (4 rotors) receives
/// every step if non-null. With options.loop.controller_model set, the planner (and the
/// FTC) use that model while the plant flies `airframe` (model mismatch, e.g. the parameter
/// uncertainty of scenario/envelope.hpp). Throws std::invalid_argument for bad options or an
/// airframe the simulator / quad_fault_model() / Planner reject.
ScenarioRunReport simulate_run(const Airframe& airframe, const State& x0, const ScenarioRunOptions& options,
                               Recorder* recorder = nullptr);
/// The same with `plant` = quad_fault_model(airframe, options.loop.failed_rotor) already computed
/// (sweeps: once per vehicle; control/closed_loop.hpp run_closed_loop overload).
ScenarioRunReport simulate_run(const Airframe& airframe, const QuadFaultModelResult& plant, const State& x0,
                               const ScenarioRunOptions& options, Recorder* recorder = nullptr);

/// The state x (frame B) expressed in the paper frame P of `model` (positions and velocities
/// unchanged, Euler angles of R_WP, body rates in P). Identity for yaw_offset = 0.
State state_in_paper_frame(const QuadFaultModel& model, const State& x) noexcept;

/// Initial fault state of scenarios I / I-2: position (0, 0, z0), zero velocity and rates,
/// Euler angles (phi0, theta0, 0) in the paper frame P (rad).
State fault_state(const QuadFaultModel& model, double phi0, double theta0, double z0) noexcept;

}  // namespace ftmr
