#pragma once
// The simulation scenarios of Nam et al. Section 5 as set up in the authors' released code
// (docs/authors-code.md A11), each for a list of FTC laws,
// stand-alone and with the planner:
//   I    hover Monte Carlo: phi0 ~ N(20 deg, 10 deg), theta0 = 0, rates 0, z = 3 m, 100 runs,
//        1 ms, 10 s; RMSE of [phi - phi_ref, theta] over a window (Table 3, "scenario I");
//   I-2  initial-condition grid phi0, theta0 in [-40, 40] deg, 10 ms, 15 s, planner with the
//        best of phi_PE in {0, 20, 40, 60} deg per cell (Figs. 14-19, data/reference/README.md);
//   II   waypoint: goal (25, -10), safe zone 2 m (Table 3 "scenario II", Figs. 20-21), from the
//        end of a healthy pre-failure flight (A10; II-rest: level at rest at (0, 0, 3));
//   III  obstacle field with the authors' RRT* waypoints and collision checks (Fig. 22, Table 4).
// The set-ups are data (scenario/spec.hpp, data/scenarios/*.toml); the entry point is
// run_scenario (scenario/scenario.hpp), which calls the function of the spec's kind below.
// All functions are offline tools (they allocate). Every random draw comes from a seed of the spec.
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
#include "ftmr/scenario/published.hpp"
#include "ftmr/scenario/spec.hpp"

namespace ftmr {

struct ScenarioCase;  // below

/// How a scenario is run (not what it is): threads, progress lines, time-series recorders,
/// which cases of a sweep (I, I-2) run and where their results come from.
struct ScenarioHooks {
  int threads = 1;  ///< >= 1 worker threads (results do not depend on it)
  /// Progress lines (may be empty), called from the calling thread. An exception it throws (a
  /// caller cancelling) stops the run at that point and propagates out of run_scenario.
  std::function<void(const std::string&)> progress;
  /// II / III (may be empty): called per (law, with_planner) to get a Recorder* (or null).
  std::function<Recorder*(VirtualControl, bool with_planner)> recorders;
  /// I, I-2, III --compare-governor: run only the cases with index % shard_count == shard_index
  /// (0 <= K < N); the report then holds those cases only (its figures are over them). Nothing
  /// in a case depends on the shard or the thread: scenario I's draw k is the k-th normal of the
  /// seed's stream, computed in full by every shard (hover_initial_rolls), I-2 has no random
  /// draw, III's run k is seeded noise.seed + k.
  int shard_index = 0, shard_count = 1;
  /// I, I-2, III --compare-governor (may be empty): supplies case `index` (results of an earlier run, e.g. ftmr-merge's
  /// shards) instead of simulating it. Returns false if it has no such case (then it is
  /// simulated). A case whose sizes do not fit the spec is std::invalid_argument.
  std::function<bool(long index, ScenarioCase* out)> replay;
};

/// Mean, sample standard deviation (n - 1), min, max of a list; n = 0 gives zeros.
struct SampleStats {
  int n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;
};
SampleStats sample_stats(const std::vector<double>& v);

// ------------------------------------------------------------------------- scenario I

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

struct ComparisonRun;  // scenario III, below

/// The raw results of one case of a sweep (docs/sharding.md): scenario I run k,
/// scenario I-2 cell k or run k of the scenario III governor comparison. Layout per controller c
/// (spec.controllers order):
///   I:   runs = [standalone_c, planner_c] for every c, flags = [first ASMP uncertified_c];
///   I-2: runs = [standalone_c, planner_c,0, ..., planner_c,np-1] for every c (np usable
///        phi_PE candidates), flags empty;
///   III --compare-governor: runs and flags empty, comparison = [planner run k, governor run k].
/// A sharded run reports the cases it ran; a merge feeds them back through ScenarioHooks::replay.
struct ScenarioCase {
  long index = 0;
  std::vector<RunFigures> runs;
  std::vector<int> flags;
  std::vector<ComparisonRun> comparison;
};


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
  /// Published attitude RMSE (deg) of the same law (PaperFigures::kTable3ScenarioI), if any.
  std::optional<double> paper_standalone_rmse_deg, paper_planner_rmse_deg;
};

/// kPartial: some runs crashed / failed / were rejected; kNoResult: the simulator rejected every
/// run (the figures describe nothing: never reported as ok).
/// kEmpty: a sweep's shard K/N that holds no case (K beyond the cases): no statistics at all.
enum class ScenarioStatus { kOk, kPartial, kNoResult, kEmpty };
const char* to_string(ScenarioStatus s) noexcept;  ///< "ok", "partial", "no_result", "empty"
struct [[nodiscard]] HoverMonteCarloReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  std::vector<double> phi0_rad;     ///< the draws of the runs reported, shared by all controllers
  std::vector<long> run_index;      ///< the run (draw) number of each entry of phi0_rad / runs
  std::vector<HoverMonteCarloController> controllers;
  long total_cases = 0;             ///< runs of the whole sweep (all shards)
  std::vector<ScenarioCase> cases;  ///< the runs of this report as cases (ScenarioCase layout)
};

/// The initial rolls of the runs (rad): phi0_k = phi0_mean + phi0_sd * n_k, n_k the k-th draw
/// of std::normal_distribution<double>(0, 1) on std::mt19937_64(seed). Deterministic for a given
/// standard library (the distribution's algorithm is implementation-defined).
std::vector<double> hover_initial_rolls(const MonteCarloSpec& spec);

/// Scenario I (spec.kind kHoverMonteCarlo).
HoverMonteCarloReport run_hover_monte_carlo(const Airframe& airframe, const ScenarioSpec& spec,
                                            const ScenarioHooks& hooks = {});

// ------------------------------------------------------------------------- scenario I-2

/// Number of grid values lo, lo + step, ..., <= hi (+1e-9 step tolerance).
int grid_count(const GridSpec& grid) noexcept;

struct GridCell {
  long index = 0;                    ///< i_phi * n + i_theta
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
  std::vector<GridCell> cells;       ///< by increasing index (row-major: i_phi * n + i_theta)
  GridMeans standalone, planner_best;
  std::vector<GridMeans> planner;    ///< per usable phi_PE candidate
  /// The authors' 81 x 81 means of the same law (PaperFigures::kAuthorsGrid), if any.
  std::optional<AuthorsGridMeans> authors;
};

struct [[nodiscard]] GridReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  int n = 0;                         ///< cells per axis
  std::vector<double> values;        ///< rad, the phi0 (= theta0) values
  std::vector<double> phi_pe;        ///< rad, usable candidates
  std::vector<double> phi_pe_rejected;  ///< rad, candidates the Planner rejected
  std::vector<GridController> controllers;
  long total_cases = 0;             ///< cells of the whole grid (all shards)
  std::vector<ScenarioCase> cases;  ///< the cells of this report as cases (ScenarioCase layout)
};

/// Scenario I-2 (spec.kind kGrid). hooks.progress gets a line every 5 % of the cells.
GridReport run_grid(const Airframe& airframe, const ScenarioSpec& spec, const ScenarioHooks& hooks = {});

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
/// over the cells of `grid` (runs of `duration` s) whose (phi0, theta0) are on their 1-deg lattice. A missing or
/// malformed file is a status (not an exception). Their sat_time is "any excess > 0".
UpstreamComparison compare_with_upstream(const GridReport& grid, double duration, const std::string& path);

// ------------------------------------------------------------------------- scenario II / III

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
  /// Published attitude RMSE (deg) of the same law (PaperFigures::kTable3ScenarioII), if any.
  std::optional<double> paper_standalone_rmse_deg, paper_planner_rmse_deg;
};
struct [[nodiscard]] WaypointReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  std::vector<WaypointController> controllers;
  /// The healthy flight before the failure (spec.waypoint.pre_failure), shared by every run.
  std::optional<HealthyFlightReport> pre_failure;
};

/// The state the failed runs of a waypoint scenario start from (t = 0 at the failure): spec.x0,
/// or, with spec.waypoint.pre_failure, the end state of the healthy flight flown from spec.x0
/// (control/healthy_flight.hpp; docs/authors-code.md A10).
struct FaultStart {
  State x0 = State::Zero();
  std::optional<HealthyFlightReport> pre_failure;
};
/// Throws std::runtime_error if the healthy flight does not complete (crash, rejected step).
FaultStart fault_start(const Airframe& airframe, const ScenarioSpec& spec);

/// Scenario II / III (spec.kind kWaypoint): the route of spec.planner, stand-alone and with
/// the planner, per law; hooks.recorders receive the time series.
WaypointReport run_waypoint_scenario(const Airframe& airframe, const ScenarioSpec& spec,
                                     const ScenarioHooks& hooks = {});

/// The RRT* problem of spec.waypoint.rrt_star with the spec's obstacles (raw; the problem's
/// own inflation grows them), the start (x0) and the goal (last waypoint of spec.planner).
/// Throws std::invalid_argument if the spec has no rrt_star table or no route.
RrtStarOptions rrt_star_problem(const ScenarioSpec& spec);

/// Route (PlannerOptions::waypoints) from a planned path: its points without the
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

/// One run of one side of the comparison: run k flies with the noise seed noise.seed + k. The
/// measured computation (steady_clock, machine-dependent) is not part of the run's record: a run
/// replayed from a shard (ScenarioHooks::replay) has timed == false and zero times.
struct ComparisonRun {
  long index = 0;                       ///< run k
  WaypointSide side;
  long compute_calls = 0;               ///< Planner::step() / governor step() calls
  long governor_failed_solves = 0;      ///< ScenarioRunReport::governor_failed_solves
  bool timed = false;                   ///< flown (and timed) by this process
  double compute_mean_s = 0, compute_max_s = 0;  ///< s, per call (timed only)
};

struct ComparisonSide {
  int runs = 0, collisions = 0, arrivals = 0, crashes = 0;
  double collision_rate_percent = 0;
  SampleStats rmse_attitude_deg;        ///< per-run tracking RMSE (loop.rmse_attitude_rad)
  long compute_calls = 0;               ///< calls of every run
  long governor_failed_solves = 0;
  // Measured computation over the timed runs only (ComparisonRun::timed; the CLI writes these
  // to --timings, never to its --json, so two runs of one comparison are byte-identical):
  int timed_runs = 0;
  double compute_mean_s = 0;            ///< s, mean over every call of every timed run (0: none)
  double compute_worst_s = 0;           ///< s, worst call over the timed runs
  std::vector<ComparisonRun> per_run;   ///< by increasing run index
  std::optional<Table4Row> paper;  ///< PaperFigures::kTable4: the published row of this side
};

struct [[nodiscard]] GovernorComparisonReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  ComparisonSide planner, governor;
  std::optional<HealthyFlightReport> pre_failure;  ///< as WaypointReport::pre_failure
  long total_cases = 0;             ///< runs of the whole comparison (all shards)
  std::vector<ScenarioCase> cases;  ///< the runs of this report as cases (ScenarioCase layout)
};

/// One horizon of the governor's horizon sweep: the governor side flown at that horizon.
struct GovernorSweepPoint {
  double horizon_s = 0;       ///< s
  int horizon_steps = 0;      ///< kPredictive: N; kOneStep: 1 (one step of length horizon_s)
  ComparisonSide governor;    ///< runs, collisions, arrivals, RMSE, computation
};

struct [[nodiscard]] GovernorSweepReport {
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  GovernorVariant variant = GovernorVariant::kOneStep;
  std::vector<GovernorSweepPoint> points;  ///< in the order of horizon_sweep_s
  std::optional<HealthyFlightReport> pre_failure;
};

/// The horizon sweep of spec.governor_comparison (horizon_sweep_s non-empty): the governor alone,
/// `runs` noisy runs (seeds noise.seed + k, as the comparison) at each horizon.
GovernorSweepReport run_governor_horizon_sweep(const Airframe& airframe, const ScenarioSpec& spec,
                                               const ScenarioHooks& hooks = {});

/// Scenario III, Table 4 (spec.governor_comparison): planner vs reference governor (paper ref.
/// [26]) on the route of spec.planner, N noisy runs each. hooks.progress gets a line per run.
/// Case k = run k of both sides (noise seed + k, nothing else differs): hooks.shard_index /
/// shard_count select the runs flown and hooks.replay supplies runs (ScenarioHooks; the runs are
/// flown one after the other on the calling thread, whatever hooks.threads, so the measured
/// computation is not shared with other runs).
GovernorComparisonReport run_governor_comparison(const Airframe& airframe, const ScenarioSpec& spec,
                                                 const ScenarioHooks& hooks = {});

}  // namespace ftmr
