#pragma once
// Real-time fault-tolerant motion planner (Nam et al. Algorithm 1): ASMP -> hold at the PE ->
// PSMP legs toward a waypoint list -> stop (hover at the PE) inside the safe zone.
//
// Phases: kAsmp (quintic (25)/(27) toward phi_PE), kPeHold (phi_d = phi_PE for hold_time and
// until |phi - phi_PE| + |theta| <= eps_pe), kPsmp (sinusoid (33)/(34)/(35) toward the current
// waypoint), kArrived (phi_d = phi_PE: the vehicle orbits the PE circle inside the safe zone).
// Event-triggered re-planning (Algorithm 1, docs/papers.md Q11):
//  * attitude error |phi - phi_d| + |theta| > eps_attitude -> new ASMP from the current state
//    (continuous in phi, phi_dot; phi_ddot taken from the previous reference);
//  * PSMP: at every end of a PSMP period (phi_d = phi_PE, phi_d' = 0 there, so re-planning
//    keeps phi_d continuous) t_p and a are re-designed from the measured position and yaw if
//    replan_every_orbit, or if the position deviates from the planned mean path by more than
//    eps_position, or a waypoint was reached (distance at the period end, or with
//    switch_on_closest_approach the closest approach since the leg was designed, <= switching_radius).
// step() is noexcept, allocation free, without virtual dispatch.
#include <array>
#include <limits>
#include <optional>
#include <string>

#include "ftmr/core/geometry2d.hpp"
#include "ftmr/core/state.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/psmp.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "ftmr/planner/reference.hpp"

namespace ftmr {

inline constexpr int kMaxWaypoints = 32;

/// Planner configuration. IsValid names the first invalid field (core/validation.hpp).
struct PlannerOptions {
  double phi_pe = 0.6981317007977318;  ///< rad, phi_PE (default 40 deg); must be PE-feasible
  /// s, fixed ASMP horizon T^A (> 0); std::nullopt selects the minimal certified horizon
  /// (eq. (29)) at every ASMP (re)plan, falling back to asmp_horizon_fallback when no horizon is
  /// certified. A fixed horizon costs one certificate per re-plan; the minimal-horizon search
  /// (minimal_certified_horizon, HorizonSearch::method kPruned by default) about 4-7 certificates
  /// and 8-20 closed-form interval bounds (docs/asmp-horizon.md), the dense reference search
  /// about 60-110 certificates; both run only at event-triggered re-plans, not in every step().
  /// Measured timings: docs/results.md (planner).
  std::optional<double> asmp_horizon = 1.0;
  double asmp_horizon_fallback = 2.0;  ///< s, > 0
  HorizonSearch horizon_search;        ///< search used when asmp_horizon is std::nullopt
  /// Waypoints (world x, y), the last one is the goal inside the safe zone. 0 waypoints =
  /// hover: after the ASMP the planner reports kArrived and holds the PE.
  std::array<Waypoint, kMaxWaypoints> waypoints{};
  int num_waypoints = 0;               ///< 0 .. kMaxWaypoints
  double safe_zone_radius = 2.0;       ///< m, > 0: arrival when within this distance of the goal
  double switching_radius = 1.5;       ///< m, > 0: intermediate waypoint reached
  double hold_time = 1.0;              ///< s, >= 0: time at the PE before the first PSMP leg
  double eps_attitude = 0.35;          ///< rad, > 0: epsilon_2 (attitude deviation -> new ASMP)
  double eps_pe = 0.1;                 ///< rad, > 0: epsilon_3 (distance to the PE to start PSMP)
  double eps_position = 0.75;          ///< m, > 0: deviation from the PSMP mean path -> re-plan
  bool replan_every_orbit = true;      ///< re-design t_p, a at every PSMP period end
  double min_replan_interval = 0.25;   ///< s, >= 0: between two event-triggered ASMP re-plans
  double amplitude_fraction = 0.8;     ///< (0, 1]: a <= fraction * bound (35)
  /// rad, > 0 (+inf = none): a <= max_amplitude as well, e.g. the largest amplitude that keeps a
  /// saturation margin along the PSMP (optim/vehicle_defaults.hpp, psmp_amplitude a_margin).
  double max_amplitude = std::numeric_limits<double>::infinity();
  /// rad, 0 <= a < pi/2: 0 = design the amplitude by (34)-(35) (the rules above); > 0 = fly this
  /// constant amplitude at every PSMP leg, ignoring (34), amplitude_fraction and max_amplitude;
  /// bound (35) is still evaluated (PsmpPlan::a_max) but not enforced. The authors' code flies
  /// a = 0.02 rad (docs/authors-code.md A1; scenario --setup authors).
  double psmp_fixed_amplitude = 0.0;
  /// omega_p = psmp_frequency_factor x psi_dot_PSMP, in [0.5, 2]: 1 = eq. (34); the authors' code
  /// sets 1.0004 (docs/authors-code.md A1; --setup authors). The PSMP period is 2 pi / |omega_p|.
  double psmp_frequency_factor = 1.0;
  /// s, planned duration t_f - t_p of a PSMP leg for eq. (34); <= 0 = fastest allowed by (35).
  /// The final leg always uses at least m / k_t (drag time constant): mean speed <= (k_t/m) d,
  /// so the coast after the stop (speed * m / k_t) does not overshoot the goal.
  double psmp_leg_time = 0.0;
  /// rad, if the yaw at a PSMP period end is within this of the desired psi(t_p) the next leg
  /// starts at once instead of waiting up to one PE orbit for exact alignment (eq. (34)).
  /// An accepted yaw error delta turns the mean velocity by delta (the PSMP dip is centred half
  /// an orbit after t_p) and is accepted again at every re-design, so the route is flown with a
  /// bias: default 0 (exact eq. (34)). With 0.35 rad (and no look-ahead) the authors' scenario III
  /// route touches an obstacle (tests/scenario/scenario_test.cpp).
  double heading_tolerance = 0.0;
  /// m, >= 0: each PSMP leg aims at the point this far ahead of the vehicle's projection onto
  /// the current route segment (previous waypoint, or the position at the first PSMP leg, ->
  /// current waypoint; clamped at the waypoint) instead of at the waypoint itself, so the
  /// re-design at every period end steers back onto the line (pure pursuit). The amplitude (34)
  /// still uses the distance to the waypoint. 0 = aim at the waypoint (eq. (34) as printed).
  /// Motivation: in the first periods of a leg the realised PSMP mean-velocity direction differs
  /// from the (F.7) prediction because the yaw rate lags (time constant I_z/k_r, see
  /// tests/planner/psmp_direction_test.cpp). Effect on scenario III: docs/results.md (planner).
  /// Default 0 keeps eq. (34) as printed (tests/scenario relies on the unaided route's bias).
  double lookahead_distance = 0.0;
  /// An intermediate waypoint counts as reached when the closest approach since its leg was
  /// designed (tracked at every step) is <= switching_radius, not only the distance at a PSMP
  /// period end; the switch still happens at the next period end (phi_d continuous). false =
  /// check only at period ends (a vehicle can pass within 1.5 m between two period ends,
  /// miss the switch and loop back).
  bool switch_on_closest_approach = false;

  /// true if valid, else false and "<field>: expected <condition>, got <value>" in *why.
  bool IsValid(std::string* why) const;
};

enum class PlannerPhase { kIdle, kAsmp, kPeHold, kPsmp, kArrived };
const char* to_string(PlannerPhase p) noexcept;

/// One planner step's output.
struct PlannerOutput {
  AttitudeReference ref;
  PlannerPhase phase = PlannerPhase::kIdle;
  PlanStatus status = PlanStatus::kOk;  ///< kInfeasible if the current plan is not certified
  const char* reason = "";              ///< static string
  bool replanned = false;               ///< a re-plan happened in this step
  int waypoint = 0;                     ///< index of the waypoint being flown to
};

/// Result of a full re-plan (PE + ASMP + certificate + prospective PSMP leg).
struct [[nodiscard]] PlanReport {
  PlanStatus status = PlanStatus::kOk;
  const char* message = "";
  PeriodicEquilibrium pe;
  AsmpTrajectory asmp;
  AsmpFeasibility feasibility;
  PsmpPlan psmp;  ///< leg from the current position, earliest start at the ASMP end + hold_time
  explicit operator bool() const noexcept { return status == PlanStatus::kOk; }
};

class Planner {
 public:
  /// Validates options (std::invalid_argument) and that phi_PE is PE-feasible for `model`
  /// (std::invalid_argument "phi_pe: ..." otherwise).
  Planner(const QuadFaultModel& model, const PlannerOptions& options);

  /// Algorithm 1 re-plan from state x at time t: ASMP from (phi, phi_dot, phi_ddot0) with
  /// theta_a = 0, keeping z_d (set to z(t) on the first plan), certificate (29), prospective
  /// PSMP leg toward the current waypoint. Enters kAsmp. noexcept, allocation free.
  PlanReport replan(double t, const State& x, double phi_ddot0 = 0.0) noexcept;

  /// Reference at time t for the measured state x (starts with replan(t, x) if idle).
  PlannerOutput step(double t, const State& x) noexcept;

  /// Back to kIdle (next step() re-plans from scratch, z_d re-initialised).
  void reset() noexcept;

  PlannerPhase phase() const noexcept { return phase_; }
  const PeriodicEquilibrium& pe() const noexcept { return pe_; }
  const AsmpTrajectory& asmp() const noexcept { return asmp_; }
  const PsmpPlan& psmp() const noexcept { return psmp_; }
  const PlannerOptions& options() const noexcept { return opt_; }
  int waypoint() const noexcept { return wp_; }
  int replan_count() const noexcept { return replans_; }
  double z_d() const noexcept { return z_d_; }

 private:
  bool design_leg(double t, const State& x) noexcept;
  double goal_distance(const State& x) const noexcept;

  QuadFaultModel q_;
  PlannerOptions opt_;
  PeriodicEquilibrium pe_;
  PsmpFreeAmplitude psmp_free_;  ///< the bound-(35) amplitude of pe_ (design_psmp shortcut)
  AsmpTrajectory asmp_;
  AsmpFeasibility feas_;
  PsmpPlan psmp_;
  PlannerPhase phase_ = PlannerPhase::kIdle;
  double z_d_ = 0;
  double hold_start_ = 0;
  double last_replan_ = -1e300;
  double next_boundary_ = 0;      ///< s, next PSMP period end
  double leg_x0_ = 0, leg_y0_ = 0;  ///< m, position at t_p of the current leg
  double seg_x0_ = 0, seg_y0_ = 0;  ///< m, start of the current route segment
  double wp_min_dist_ = 1e300;      ///< m, closest approach to the current waypoint this leg
  bool route_started_ = false;      ///< seg_x0_, seg_y0_ set (first PSMP leg designed)
  int wp_ = 0;
  int replans_ = 0;
  bool certified_ = true;
};

}  // namespace ftmr
