#pragma once
// The simulation scenarios of Nam et al. Section 5 as set up in the authors' released code
// (docs/authors-code.md A11), each for a list of FTC laws,
// stand-alone and with the planner:
//   I    hover Monte Carlo: phi0 ~ N(20 deg, 10 deg), theta0 = 0, rates 0, z = 3 m, 100 runs,
//        1 ms, 10 s; RMSE of [phi - phi_ref, theta] over a window (Table 3, "scenario I");
//   I-2  initial-condition grid phi0, theta0 in [-40, 40] deg, 10 ms, 15 s, planner with the
//        best of phi_PE in {0, 20, 40, 60} deg per cell (Figs. 14-19, data/reference/README.md);
//   II   waypoint: level at (0, 0, 3), goal (25, -10), safe zone 2 m (Table 3 "scenario II",
//        Figs. 20-21);
//   III  obstacle field with the authors' RRT* waypoints and collision checks (Fig. 22, Table 4).
// All functions are offline tools (they allocate). Every random draw comes from options.seed.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/airframe.hpp"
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

/// Mean, sample standard deviation (n - 1), min, max of a list; n = 0 gives zeros.
struct SampleStats {
  int n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;
};
SampleStats sample_stats(const std::vector<double>& v);

// ------------------------------------------------------------------------- scenario I

struct HoverMonteCarloOptions {
  int runs = 100;                           ///< >= 1 (paper: 100)
  std::uint64_t seed = 1;                   ///< std::mt19937_64 seed of the phi0 draws
  double phi0_mean = 20 * kScenarioDeg;     ///< rad (paper: 20 deg)
  double phi0_sd = 10 * kScenarioDeg;       ///< rad, >= 0 (paper: 10 deg)
  double theta0 = 0;                        ///< rad
  double z0 = 3.0;                          ///< m (code: 3 m)
  double dt = 1e-3;                         ///< s (code: 1 ms)
  double duration = 10.0;                   ///< s (code: 10 s)
  /// s, RMSE window [metrics_start, metrics_end] from the failure (t = 0): the paper's Table 3
  /// values are "a window of about 6 s" (docs/authors-code.md A12); default [0, 6].
  double metrics_start = 0.0, metrics_end = 6.0;
  double phi_pe = 40 * kScenarioDeg;        ///< rad (code: 40 deg)
  /// s, ASMP horizon; <= 0 = minimal certified horizon of eq. (29) (code: fixed 1 s).
  double asmp_horizon = 1.0;
  /// Algorithm 1 event re-planning (eps_2) during the ASMP; the authors' code has none.
  bool replanning = false;
  std::vector<VirtualControl> controllers{VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC};
  GainPreset gains = GainPreset::kPaper;
  double excess_threshold = 1e-9;           ///< N, see ClosedLoopOptions
  int threads = 1;                          ///< >= 1 worker threads (results do not depend on it)
  void validate() const;                    ///< std::invalid_argument naming the key
};

/// Figures of one run kept by the scenario reports.
struct RunFigures {
  ClosedLoopStatus status = ClosedLoopStatus::kCompleted;
  double rmse_attitude_rad = 0;         ///< rad, against the reference (tracking)
  double rmse_target_rad = 0;           ///< rad, against the final target (ScenarioRunReport)
  double max_attitude_error_rad = 0;
  double alt_err_signed_m = 0;
  double sat_excess_max_N = 0;
  double sat_time_s = 0;
  bool crash_attitude = false, crash_ground = false;
  std::optional<double> crash_time_s;
  long controller_fail_steps = 0;
};
RunFigures figures_of(const ScenarioRunReport& r);

struct HoverMonteCarloSide {        ///< one controller, stand-alone or with planner
  std::vector<RunFigures> runs;     ///< in draw order
  SampleStats rmse_deg;             ///< tracking RMSE over all runs (crashed runs: their window)
  SampleStats rmse_target_deg;      ///< RMSE against the final target (phi_PE / 0), Table 3 reading
  SampleStats sat_excess_N;
  SampleStats sat_time_s;
  int crashed = 0;
  int uncertified_asmp = 0;         ///< planner only: first ASMP failed eq. (29)
};

struct HoverMonteCarloController {
  VirtualControl law = VirtualControl::kPD;
  HoverMonteCarloSide standalone, planner;
};

enum class ScenarioStatus { kOk, kPartial };  ///< kPartial: some runs crashed / failed
struct [[nodiscard]] HoverMonteCarloReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  std::vector<double> phi0_rad;     ///< the draws, shared by all controllers (common numbers)
  std::vector<HoverMonteCarloController> controllers;
};

/// The initial rolls of the runs (rad): phi0_k = phi0_mean + phi0_sd * n_k, n_k the k-th draw
/// of std::normal_distribution<double>(0, 1) on std::mt19937_64(seed). Deterministic for a given
/// standard library (the distribution's algorithm is implementation-defined).
std::vector<double> hover_initial_rolls(const HoverMonteCarloOptions& options);

HoverMonteCarloReport run_hover_monte_carlo(const Airframe& airframe, const HoverMonteCarloOptions& options);

/// Paper Table 3 (attitude RMSE, deg): scenario I / II, stand-alone and with planner.
struct Table3Row {
  VirtualControl law;
  double scen1_standalone, scen1_planner, scen2_standalone, scen2_planner;
};
std::array<Table3Row, 3> paper_table3() noexcept;

// ------------------------------------------------------------------------- scenario I-2

struct GridOptions {
  double lo = -40 * kScenarioDeg;    ///< rad, first phi0 / theta0 (code: -40 deg)
  double hi = 40 * kScenarioDeg;     ///< rad, last (code: 40 deg)
  double step = 1 * kScenarioDeg;    ///< rad, > 0 (code: 1 deg; 81 x 81 cells)
  double z0 = 3.0;                   ///< m
  double dt = 1e-2;                  ///< s (code: 10 ms)
  double duration = 15.0;            ///< s (code: 15 s)
  /// rad, planner phi_PE candidates; per cell the elementwise best is reported (code: 0, 20,
  /// 40, 60 deg). A candidate the Planner rejects (not PE-feasible) is skipped and listed in
  /// the report.
  std::vector<double> phi_pe{0.0, 20 * kScenarioDeg, 40 * kScenarioDeg, 60 * kScenarioDeg};
  double asmp_horizon = 1.0;         ///< s (code: 1 s); <= 0 = minimal certified (29)
  bool replanning = false;           ///< Algorithm 1 eps_2 re-planning (code: none)
  /// N, a step counts toward sat_time if its excess is > this. 1e-9 removes the round-off at
  /// the 0 N bound (data/reference/README.md, caveats); 0 reproduces the authors' "any excess".
  double excess_threshold = 1e-9;
  std::vector<VirtualControl> controllers{VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC};
  GainPreset gains = GainPreset::kPaper;
  int threads = 2;                   ///< >= 1; results do not depend on it
  void validate() const;
};

/// Number of grid values lo, lo + step, ..., <= hi (+1e-9 step tolerance).
int grid_count(const GridOptions& o) noexcept;

struct GridCell {
  double phi0 = 0, theta0 = 0;       ///< rad
  RunFigures standalone;
  std::vector<RunFigures> planner;   ///< per usable phi_PE candidate (GridReport::phi_pe)
  /// Elementwise best over the candidates as the authors' FTMP_Simulation_Results.m: min
  /// att_err, min sat_time, min sat_excess, signed alt_err of the smallest |.| (first wins
  /// ties); crash flags: crashed in every candidate. rmse: min.
  RunFigures planner_best;
  int best_att_index = -1;           ///< candidate of the min att_err
};

/// Means over the grid (deg for angles).
struct GridMeans {
  double att_err_max_deg = 0;
  double alt_err_abs_m = 0;
  double sat_excess_max_N = 0;
  double sat_time_s = 0;
  double sat_time_percent = 0;       ///< mean sat_time / duration * 100 (the paper's bar chart)
  double frac_att_err_le_45deg = 0;
  int n_crash = 0;
  int n = 0;
};

/// Means of the figures of `runs` (a run of `duration` s each); all zero if `runs` is empty.
GridMeans grid_means(const std::vector<const RunFigures*>& runs, double duration);

struct GridController {
  VirtualControl law = VirtualControl::kPD;
  std::vector<GridCell> cells;       ///< row-major: i_phi * n + i_theta
  GridMeans standalone, planner_best;
  std::vector<GridMeans> planner;    ///< per usable phi_PE candidate
};

struct [[nodiscard]] GridReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  int n = 0;                         ///< cells per axis
  std::vector<double> values;        ///< rad, the phi0 (= theta0) values
  std::vector<double> phi_pe;        ///< rad, usable candidates
  std::vector<double> phi_pe_rejected;  ///< rad, candidates the Planner rejected
  std::vector<GridController> controllers;
};

/// `progress` (may be empty) is called from the calling thread with (cells done, total).
GridReport run_grid(const Airframe& airframe, const GridOptions& options,
                    const std::function<void(long, long)>& progress = {});

/// Comparison with the authors' grids (data/reference/upstream_grid.json) at the same cells.
struct UpstreamSideComparison {
  GridMeans theirs, ours;
};
struct UpstreamControllerComparison {
  VirtualControl law = VirtualControl::kPD;
  UpstreamSideComparison standalone, planner_best;
  /// Per candidate phi_PE present in both (deg key "0", "20", ...), att_err means (deg).
  std::vector<std::pair<double, UpstreamSideComparison>> planner_by_phi_pe;
};
enum class UpstreamStatus { kOk, kFileMissing, kBadFile, kNoCommonCells };
const char* to_string(UpstreamStatus s) noexcept;
struct [[nodiscard]] UpstreamComparison {
  UpstreamStatus status = UpstreamStatus::kOk;
  std::string message;
  int cells = 0;                     ///< common cells per controller
  std::vector<UpstreamControllerComparison> controllers;
  explicit operator bool() const noexcept { return status == UpstreamStatus::kOk; }
};

/// Reads `path` (upstream_grid.json layout of data/reference/README.md) and averages their values
/// over the cells of `grid` whose (phi0, theta0) are on their 1-deg lattice. A missing or
/// malformed file is a status (not an exception). Their sat_time is "any excess > 0".
UpstreamComparison compare_with_upstream(const GridReport& grid, const GridOptions& options,
                                         const std::string& path);

// ------------------------------------------------------------------------- scenario II / III

struct WaypointScenarioOptions {
  State x0 = State::Zero();          ///< initial state, frame B; default set by the ctor below
  std::vector<Waypoint> waypoints{{25.0, -10.0}};  ///< m; last = goal (II: (25, -10))
  double safe_zone_radius = 2.0;     ///< m (paper: 2 m)
  double switching_radius = 1.5;     ///< m, intermediate waypoint reached (code: 1.5 m, L1)
  double dt = 1e-3;                  ///< s (code: 1 ms)
  double duration = 120.0;           ///< s
  double phi_pe = 40 * kScenarioDeg; ///< rad (code: 40 deg)
  double asmp_horizon = 0.0;         ///< s; <= 0 = minimal certified (29)
  double position_gain = 0.1;        ///< rad/m, stand-alone law (code: 0.1)
  /// Stop each planner run this long after arrival (s, >= 0; +inf = run the whole duration).
  double stop_after_arrival = std::numeric_limits<double>::infinity();
  std::vector<Obstacle> obstacles;   ///< scenario III; empty for II
  double obstacle_inflation = 0.0;   ///< m
  std::vector<VirtualControl> controllers{VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC};
  GainPreset gains = GainPreset::kPaper;
  bool run_standalone = true;        ///< also fly the stand-alone FTC with the position law
  PlannerOptions planner_base;       ///< other planner settings (eps, hold time, ...)
  WaypointScenarioOptions();         ///< x0 = level at (0, 0, 3)
  void validate() const;
};

struct WaypointSide {
  RunFigures figures;
  std::optional<double> arrival_time_s;
  double final_distance_m = 0, min_distance_m = 0;
  bool inside_at_end = false;
  int replans = 0;
  bool collided = false;
  std::optional<double> collision_time_s;
  int collision_obstacle = -1;
  double min_clearance_m = 0;
  double t_end_s = 0;
  PlannerPhase final_phase = PlannerPhase::kIdle;
};
struct WaypointController {
  VirtualControl law = VirtualControl::kPD;
  std::optional<WaypointSide> standalone;
  WaypointSide planner;
};
struct [[nodiscard]] WaypointReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  std::vector<WaypointController> controllers;
};

/// `recorders` (may be empty): called per (law, with_planner) to get a Recorder* (or null).
WaypointReport run_waypoint_scenario(
    const Airframe& airframe, const WaypointScenarioOptions& options,
    const std::function<Recorder*(VirtualControl, bool with_planner)>& recorders = {});

/// Scenario II defaults (goal (25, -10) at z = 3, docs/authors-code.md A11).
WaypointScenarioOptions scenario2_options();
/// Scenario III: start (0, 0, 3) level, the authors' RRT* waypoints to (40, 44), the ten drawn
/// obstacles of docs/authors-code.md A13, inflation `inflation` (m), 5 ms step, 200 s,
/// planner_base.lookahead_distance = 2.5 m and switch_on_closest_approach = true; the heading
/// tolerance stays at the PlannerOptions default 0 (every PSMP leg starts at the exact yaw of
/// eq. (34)). A tolerance of 0.35 rad would let each leg's mean direction be off by up to
/// 0.35 rad (20 deg), and on this route the vehicle then touches an obstacle (scenario III test).
WaypointScenarioOptions scenario3_options(double inflation = 0.2);

/// Scenario III with waypoints planned by RRT* (the paper plans them with RRT*; the authors'
/// code flies a precomputed list). Planning inflation (m) around every raw obstacle, the sum of
///   0.20 m   vehicle radius (the collision check's inflation, scenario3_options),
///   0.2016 m PE orbit radius g tan(phi_PE) / psi_dot_PE^2 (eq. (19), phi_PE = 40 deg, heading
///            rate psi_dot_PE = r_PE / cos(phi_PE) = 4.8944 / 0.7660 = 6.389 rad/s): the PSMP
///            flies the mean path with this circle on top,
///   1.33 m   largest deviation from the commanded route seen in closed loop with PD (RRT* seeds
///            1-5 at a planning inflation of 1.5 m; the waypoint switch at 1.5 m (L1) cuts
///            corners; docs/results.md, scenario),
/// = 1.73 m, rounded up to 2.0 m.
inline constexpr double kScenario3PlanningInflation = 2.0;

/// RRT* problem of scenario III: box [-5, 50]^2 m, the ten obstacles of scenario3_options grown
/// by `planning_inflation`, start (0, 0), goal (40, 44) within 0.5 m, range 5 m, 3000
/// iterations, path simplification on, seed `seed`.
RrtStarOptions scenario3_rrt_problem(std::uint32_t seed = 1,
                                     double planning_inflation = kScenario3PlanningInflation);

/// Route for WaypointScenarioOptions::waypoints from a planned path: its points without the
/// start; the last is the goal. Empty when the path is not kSolved.
std::vector<Waypoint> waypoints_from_path(const PathReport& path);

/// Min Euclidean distance (m) between the polyline start -> waypoints[0] -> ... and the raw
/// obstacle rectangles (0 if a leg touches one): the clearance of the commanded route, to be
/// compared with the flown WaypointSide::min_clearance_m.
double route_min_clearance(const Waypoint& start, const std::vector<Waypoint>& waypoints,
                           const std::vector<Obstacle>& obstacles) noexcept;
/// Sum of the leg lengths of start -> waypoints[0] -> ... (m).
double route_length(const Waypoint& start, const std::vector<Waypoint>& waypoints) noexcept;

// ------------------------------------------------------------------------- scenario III: Table 4

/// Planner vs reference governor (paper ref. [26]) on the same waypoints, N noisy runs each
/// (Nam et al. Section 5.3, Table 4). Run k of both sides uses noise seed noise_seed + k.
struct GovernorComparisonOptions {
  WaypointScenarioOptions base = scenario3_options();  ///< route, obstacles, dt, duration
  VirtualControl law = VirtualControl::kPD;            ///< Fig. 22: PD
  int runs = 25;                                       ///< >= 1 (paper: 25)
  std::uint64_t noise_seed = 1;
  double position_noise_sd = 0.01;                     ///< m (paper: 0.01 m)
  double position_noise_period = 0.01;                 ///< s (code: 10 ms)
  ReferenceGovernorOptions governor;                   ///< defaults: 10 ms period and horizon
  double governor_filter_wn = 20.0;                    ///< rad/s, see ScenarioRunOptions
  /// End a run at its first collision (the collision rate only needs the first one).
  bool stop_on_collision = true;
  /// s after arrival in the safe zone at which a run ends (>= 0).
  double stop_after_arrival = 5.0;
  void validate() const;
};

struct ComparisonSide {
  int runs = 0, collisions = 0, arrivals = 0, crashes = 0;
  double collision_rate_percent = 0;
  SampleStats rmse_attitude_deg;        ///< per-run tracking RMSE (loop.rmse_attitude_rad)
  double compute_mean_s = 0;            ///< mean over every call of every run
  double compute_worst_s = 0;           ///< worst call over all runs
  long compute_calls = 0;
  long governor_failed_solves = 0;
  std::vector<WaypointSide> per_run;
  std::vector<double> per_run_compute_mean_s, per_run_compute_max_s;
};

struct [[nodiscard]] GovernorComparisonReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  ComparisonSide planner, governor;
};

GovernorComparisonReport run_governor_comparison(const Airframe& airframe, const GovernorComparisonOptions& options,
                                                 const std::function<void(int, int)>& progress = {});

/// Paper Table 4: collision rate %, attitude RMSE deg, mean and worst execution time s.
struct Table4Row {
  const char* name;
  double collision_percent, rmse_deg, mean_s, worst_s;
};
std::array<Table4Row, 2> paper_table4() noexcept;

}  // namespace ftmr
