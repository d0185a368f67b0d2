#pragma once
// ScenarioSpec: everything that defines one simulation scenario of Nam et al. Section 5 (or a
// user's own), as data. The shipped set-ups are data/scenarios/{I,I-2,II,III}.toml, read by
// scenario/scenario_file.hpp; a CLI overrides single values afterwards; run_scenario
// (scenario/scenario.hpp) flies it.
//
// Options flow by composition: the spec holds the closed-loop options (ClosedLoopOptions), the
// planner options (PlannerOptions, which also hold the ROUTE: waypoints, safe-zone radius and
// waypoint switching radius, flown by the planner, the reference governor and the stand-alone
// position law alike) and the obstacle field, position noise and governor baseline structs of
// a single run (scenario/run.hpp); each run copies those structs whole. Only the part that
// depends on the kind of scenario lives in the kind's own struct below. SI units and radians.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/control/closed_loop.hpp"
#include "ftmr/control/healthy_flight.hpp"
#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/optim/vehicle_defaults.hpp"
#include "ftmr/pathplan/rrt_star.hpp"
#include "ftmr/scenario/run.hpp"

namespace ftmr {

inline constexpr double kScenarioDeg = 0.017453292519943295;  ///< rad per degree

/// Gains shared by every scenario: the law is set per run; `base` carries the gains.
/// "paper" = Table 2 / Table A.6 (SMC s = e_dot + lambda e with sign),
/// "code"  = the authors' Simulink choice (SMC s = e + lambda e_dot with tanh).
enum class GainPreset { kPaper, kCode };
const char* to_string(GainPreset p) noexcept;
NdiFtcOptions controller_options(VirtualControl law, GainPreset preset);

/// A derived BSC command filter is this many times faster than the PE spin |psi_dot_PE|: the
/// filter omega/(s + omega) then shifts the PSMP roll sinusoid (frequency ~ psi_dot_PE) by
/// atan(1/10) = 5.7 deg at most before the loop, ~1 deg after it (docs/vehicle-defaults.md).
inline constexpr double kBscFilterSpinRatio = 10.0;

enum class ScenarioKind {
  kHoverMonteCarlo,  ///< I: hover after the failure from random initial rolls
  kGrid,             ///< I-2: hover from every (phi0, theta0) of a grid
  kWaypoint,         ///< II / III: flight along a route (optionally through obstacles)
};
const char* to_string(ScenarioKind k) noexcept;

/// Which published figures the report pairs with its own (scenario/published.hpp).
enum class PaperFigures {
  kNone,
  kTable3ScenarioI,   ///< Nam et al. Table 3, scenario I (attitude RMSE)
  kAuthorsGrid,       ///< the authors' 81 x 81 grid means (scenario I-2)
  kTable3ScenarioII,  ///< Table 3, scenario II
  kTable4,            ///< Table 4 (scenario III, planner vs reference governor)
};
const char* to_string(PaperFigures p) noexcept;

/// Scenario I: initial roll phi0 ~ N(phi0_mean, phi0_sd), theta0 fixed, at rest.
struct MonteCarloSpec {
  int runs = 100;                        ///< >= 1 (paper: 100)
  std::uint64_t seed = 1;                ///< std::mt19937_64 seed of the phi0 draws
  double phi0_mean = 20 * kScenarioDeg;  ///< rad (paper: 20 deg)
  double phi0_sd = 10 * kScenarioDeg;    ///< rad, >= 0 (paper: 10 deg)
  double theta0 = 0;                     ///< rad
};

/// Scenario I-2: phi0, theta0 in {lo, lo + step, ..., <= hi}; the planner flies every
/// phi_PE candidate per cell and the elementwise best is reported.
struct GridSpec {
  double lo = -40 * kScenarioDeg;  ///< rad, |lo| < pi/2
  double hi = 40 * kScenarioDeg;   ///< rad, >= lo, |hi| < pi/2
  double step = 1 * kScenarioDeg;  ///< rad, > 0
  /// rad, planner phi_PE candidates; a candidate the Planner rejects (not PE-feasible) is
  /// skipped and listed in the report. spec.planner.phi_pe is not used by this kind.
  std::vector<double> phi_pe{0.0, 20 * kScenarioDeg, 40 * kScenarioDeg, 60 * kScenarioDeg};
  /// The authors' upstream_grid.json to compare with; empty = no comparison.
  std::string upstream_grid;
  /// Early end of every run of the grid (docs/envelope.md "Early end"): a run ends once
  /// it has held the PE of its target (phi_PE, or 0 for the stand-alone hover) for `periods` PE
  /// periods within 0.05 rad, 5 % of the PE spin rate and 0.05 m/s; its figures are then those
  /// up to the early end. enabled = false (simulate-scenario --full-duration, --setup authors)
  /// flies every run for loop.duration.
  PeHoldStop early_end = [] {
    PeHoldStop h;
    h.enabled = true;
    return h;
  }();
};

/// Scenario II / III: the route is spec.planner (waypoints, safe zone, switching radius).
struct WaypointSpec {
  ObstacleField field;                ///< obstacles + vehicle inflation (collision check)
  double position_gain = 0.1;         ///< rad/m, stand-alone position law (code: 0.1)
  bool run_standalone = true;         ///< also fly the stand-alone FTC with the position law
  /// s after arrival at which a planner run ends (>= 0; +inf = run the whole duration).
  double stop_after_arrival = std::numeric_limits<double>::infinity();
  /// RRT* problem for a planned route (its obstacles, start and goal are taken from `field`,
  /// the start state and the last waypoint when planning); unset = no RRT* route possible.
  std::optional<RrtStarOptions> rrt_star;
  bool plan_route = false;            ///< fly the RRT* route instead of spec.planner's list
  /// Healthy flight before the failure (scenario II as the authors set it up, docs/authors-code.md
  /// A10): flown from x0 with every rotor working for pre_failure->duration s; the failed runs
  /// start from its end state, with t = 0 at the failure. Unset = the runs start at x0.
  std::optional<HealthyFlightOptions> pre_failure;
};

/// Scenario III, Table 4: planner vs reference governor (paper ref. [26]) on the same route,
/// `runs` noisy runs each; run k of both sides uses noise seed noise.seed + k.
struct GovernorComparisonSpec {
  int runs = 25;                           ///< >= 1 (paper: 25)
  VirtualControl law = VirtualControl::kPD;  ///< Fig. 22: PD
  PositionNoise noise{0.01, 0.01, 1};      ///< paper: 0.01 m every 10 ms
  GovernorBaseline governor;               ///< options + roll-command filter
  RunStops stop{true, 5.0, {}};              ///< end at the first collision / 5 s after arrival
  /// Horizon sweep (s; empty = none): with compare_governor, fly only the governor, `runs` runs
  /// at each horizon (kPredictive: horizon_steps = round(h / period), a whole multiple; kOneStep:
  /// options.horizon = h). At most 64 values, each > 0.
  std::vector<double> horizon_sweep_s;
};

/// Where a vehicle-dependent planner value of the spec comes from (scenario/vehicle_values.hpp,
/// docs/vehicle-defaults.md).
enum class ValueSource {
  kGiven,    ///< as set in spec.planner (a number in the file or on the command line)
  kPaper,    ///< the paper's choice: phi_PE = 40 deg; amplitude = amplitude_fraction x bound (35) only
  kDerived,  ///< computed for this airframe and failed rotor (optim/vehicle_defaults.hpp)
};
const char* to_string(ValueSource s) noexcept;  ///< "given", "paper", "derived"

/// The vehicle-dependent planner values of a spec: phi_PE, the ASMP horizon and the PSMP
/// amplitude (with the saturation margin it keeps). A spec built in code flies spec.planner as
/// set (kGiven); the scenario-file loader marks every key the file omits as kDerived.
struct VehicleValueChoices {
  ValueSource phi_pe = ValueSource::kGiven;     ///< kDerived: the optimum of Remark 4
  /// true: spec.planner.asmp_horizon as set; false: minimal certified (eq. (29)) at every plan.
  bool horizon_given = true;
  /// kGiven: spec.planner.max_amplitude as set; kPaper: no cap beyond amplitude_fraction x (35)
  /// (max_amplitude = +inf); kDerived: max_amplitude = the largest amplitude keeping `margin`.
  ValueSource amplitude = ValueSource::kGiven;
  ThrustMargin margin;                           ///< kept by a kDerived amplitude (default 10 % of F_max)
  /// BSC command-filter bandwidth: kGiven = spec.bsc_filter_bandwidth (unset: BscGains' 100 rad/s,
  /// the authors' code); kDerived = kBscFilterSpinRatio x |psi_dot_PE| of the flown PE.
  ValueSource bsc_filter = ValueSource::kGiven;
  /// NDI thrust allocation: kGiven = spec.thrust_allocation; kDerived = kLimitAware (the plant's
  /// per-rotor clipping loses recoverable draws on vehicles with little thrust to spare,
  /// docs/vehicle-defaults.md "Scenario I").
  ValueSource allocation = ValueSource::kGiven;
  /// SMC gains preset: kGiven = spec.gains; kDerived = GainPreset::kCode (the authors' tanh SMC:
  /// with the limit-aware allocation the paper's sign switch loses vehicles the tanh law keeps,
  /// docs/vehicle-defaults.md "Scenario I").
  ValueSource gains = ValueSource::kGiven;
  /// The airframe the kGiven / kPaper values were chosen for, when the spec's airframe was
  /// replaced (--airframe) and they were therefore re-derived: named in the reasons. "" = none.
  std::string replaced_airframe;
};
/// The released code's PSMP (docs/authors-code.md A1): constant amplitude a = 0.02 rad and
/// omega_p = 1.0004 psi_dot_PSMP (PlannerOptions::psmp_fixed_amplitude / psmp_frequency_factor).
inline constexpr double kAuthorsPsmpAmplitude = 0.02;
inline constexpr double kAuthorsPsmpFrequencyFactor = 1.0004;

/// A named set-up (apply_setup below).
enum class SetupPreset { kPaper, kAuthors, kFtmr };
const char* to_string(SetupPreset p) noexcept;  ///< "paper", "authors", "ftmr"

struct ScenarioSpec {
  std::string name;        ///< e.g. "II"; letters, digits, '_', '-', '.' (used in file names)
  std::string source;      ///< where the set-up comes from (citation)
  std::string file;        ///< the file it was read from ("" if built in code)
  ScenarioKind kind = ScenarioKind::kWaypoint;
  PaperFigures paper = PaperFigures::kNone;
  std::string airframe;    ///< airframe TOML path (relative paths resolved against `file`)
  std::vector<VirtualControl> controllers{VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC};
  GainPreset gains = GainPreset::kPaper;
  /// rad/s, > 0: BscGains::filter_bandwidth of every BSC run; unset = the BscGains default.
  std::optional<double> bsc_filter_bandwidth;
  /// 1/s, > 0: BscGains::c1_attitude / k_attitude of every BSC run (roll and pitch); unset = the
  /// BscGains defaults c1 = 22 (authors' code, A8) and K = 4 (Table 2). simulate-scenario
  /// --bsc-c1 / --bsc-k: the alternatives examined for the authors' BSC grids (docs/results.md).
  std::optional<double> bsc_c1;
  std::optional<double> bsc_k;
  /// NdiFtcOptions::allocation of every run (file key thrust_allocation; the paper's: kUnclipped).
  ThrustAllocation thrust_allocation = ThrustAllocation::kUnclipped;
  /// Start state (frame B, core/state.hpp). I and I-2 use its altitude only: their attitude
  /// comes from the draws / the grid (scenario/run.hpp fault_state), x = y = 0, at rest.
  State x0 = (State() << 0, 0, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0).finished();
  /// dt, duration, failed rotor (0-based), failure time, metrics window, excess threshold.
  ClosedLoopOptions loop;
  /// phi_PE, ASMP horizon, re-planning thresholds, PSMP tuning, and the route.
  PlannerOptions planner;
  /// Algorithm 1 eps_2 re-planning (planner.eps_attitude) during the ASMP; false = never
  /// (the authors' code has none in I, I-2).
  bool attitude_replanning = true;
  MonteCarloSpec monte_carlo;                              ///< kHoverMonteCarlo
  GridSpec grid;                                           ///< kGrid
  WaypointSpec waypoint;                                   ///< kWaypoint
  std::optional<GovernorComparisonSpec> governor_comparison;  ///< kWaypoint, Table 4
  bool compare_governor = false;  ///< run governor_comparison instead of the waypoint flights
  /// Where phi_PE, the ASMP horizon and the PSMP amplitude come from (resolved by run_scenario).
  VehicleValueChoices vehicle;
  std::optional<SetupPreset> setup;  ///< the preset applied by apply_setup (unset: the file's set-up)

  /// true if valid, else false and "<key>: expected ..., got ..." in *why (also for the nested
  /// loop / planner / RRT* / governor options, with their member path: "planner.phi_pe: ...").
  /// ValidateOrThrow(spec, "ScenarioSpec") throws it (core/validation.hpp).
  bool IsValid(std::string* why) const;
};

/// Named set-ups that reproduce a published number (docs/results.md, "Table 3"), applied to a
/// loaded spec (simulate-scenario --setup):
///   kPaper    the paper's printed method: gains "paper" (Table 2 / A.6: SMC s = e_dot + lambda e
///             with sign), the ASMP horizon of eq. (29) at every plan (minimal certified),
///             Algorithm 1's eps_2 re-planning on;
///   kAuthors  the released code's choices (docs/authors-code.md A1, A7, A8): gains "code" (SMC
///             s = e + lambda e_dot with tanh), a fixed 1 s ASMP horizon, no eps_2 re-planning,
///             phi_PE = 40 deg, the roll held at phi_PE for 15 s before the first PSMP leg, the
///             code's constant PSMP amplitude a = 0.02 rad (no (34), bound (35) not enforced)
///             at omega_p = 1.0004 psi_dot_PSMP, BSC c1 = 22 with the 100/(s + 100) command
///             filter (BscGains' defaults; a file's bsc_filter_bandwidth is dropped), and the
///             code's saturation count: a step is saturated when its excess is > 0 N
///             (loop.excess_threshold = 0, A3: the round-off at the 0 N bound counts).
///   kFtmr     the paper's printed laws and gains (as kPaper) with every vehicle value computed
///             for the airframe flown (docs/vehicle-defaults.md): phi_PE the Remark 4 optimum,
///             the minimal certified ASMP horizon of eq. (29), the PSMP amplitude of bound (35)
///             that keeps the margin, the BSC filter at 10 x the PE spin rate, the limit-aware
///             thrust allocation; re-planning on. (kPaper and kAuthors fly the unclipped one;
///             kPaper and kFtmr design the PSMP amplitude by (34)-(35) with omega_p = psi_dot_PSMP.)
/// The metrics window, the start and the route stay the file's; spec.setup records the preset.
void apply_setup(SetupPreset preset, ScenarioSpec& spec);

/// The planner options of one run of `spec` with phi_PE `phi_pe` (rad): spec.planner with
/// eps_attitude disabled when attitude_replanning is false.
PlannerOptions planner_options(const ScenarioSpec& spec, double phi_pe);

/// controller_options(law, spec.gains) with spec.bsc_filter_bandwidth applied when set.
NdiFtcOptions controller_options(const ScenarioSpec& spec, VirtualControl law);

}  // namespace ftmr
