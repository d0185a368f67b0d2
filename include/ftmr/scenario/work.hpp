#pragma once
// How much a scenario would compute, and the limits it must stay inside, checked before anything
// is allocated (so a mistyped --dt 1e-9 or --grid-step 1e-9 is refused with the figures instead of
// running for days or ending in std::bad_alloc). All counts are doubles: they are computed before
// any integer conversion, so no count overflows.
//
// A closed-loop run integrates ceil(duration / dt) steps (control/closed_loop.hpp). Runs per kind:
//   hover Monte Carlo : runs x controllers x 2 (FTC stand-alone and with the planner)
//   grid              : n^2 cells x controllers x (phi_PE candidates + 1), n = floor((hi-lo)/step)+1
//   waypoint          : controllers x 2, or with the governor comparison 2 x comparison runs,
//                       or with its horizon sweep (horizons x comparison runs) governor runs;
//                       the predictive governor adds its model samples (ScenarioWork::prediction_steps)
// A recorded time series (--out of a waypoint scenario) holds every step of a run in memory.
// A sharded sweep (WorkShare; scenario I runs, I-2 cells, III comparison runs) counts only the
// cases of its shard: shard K/N of n cases flies ceil((n - K) / N) of them (0 if K >= n); a merge
// (WorkShare::replayed) flies none but holds every case.

#include <string>

#include "ftmr/scenario/spec.hpp"

namespace ftmr {

/// The share of a sweep one invocation computes (ScenarioHooks::shard_index / shard_count).
struct WorkShare {
  int shard_index = 0, shard_count = 1;  ///< 0 <= K < N: the cases with index % N == K
  /// Every case is supplied from earlier runs (ftmr-merge, ScenarioHooks::replay): nothing is
  /// flown, so only the limits on what is held (cells, runs) apply, to the whole sweep.
  bool replayed = false;
};

struct ScenarioWork {
  double steps_per_run = 0;  ///< ceil(duration / dt)
  /// Cases of the whole sweep (I: runs, I-2: cells, III --compare-governor: runs; 0 for a
  /// scenario that does not shard) and those of this share (all of them when replayed).
  double sweep_cases = 0, share_cases = 0;
  double runs = 0;           ///< closed-loop runs flown by this share (0 when replayed)
  /// Model samples the predictive governor integrates (a bound: every solve at its evaluation
  /// budget); 0 for the other sources.
  double prediction_steps = 0;
  double total_steps = 0;    ///< runs x steps_per_run + prediction_steps
  double grid_side = 0;      ///< grid: n (0 for other kinds)
  double grid_cells = 0;     ///< grid: n^2 (the whole grid)
};

/// The documented limits (docs/limits.md). Shipped scenarios use at most: 1.5e4 steps per run
/// (II at 1 ms over 120 s: 1.2e5), 1.5e8 steps in all (I-2), 6561 cells.
struct WorkLimits {
  double max_steps_per_run = 1e8;      ///< one run (about a minute of CPU at ~1 us per step)
  double max_total_steps = 1e10;       ///< all runs of one invocation (hours of CPU; shard beyond)
  double max_grid_cells = 1e6;         ///< I-2 cells (phi0 x theta0) of one invocation's share
  double max_runs = 1e6;               ///< Monte Carlo / comparison runs of one invocation's share
  double max_recorded_steps = 2e7;     ///< per recorded run (--out of II / III), ~4 GB at most
  int max_rrt_iterations = 1000000;    ///< RRT* iterations (OMPL keeps every sample)

  bool IsValid(std::string* why) const;
};

/// The work `spec` implies for `share`. Non-finite or non-positive dt / duration / step give +inf counts
/// (validation reports those separately). An invalid share (not 0 <= K < N) counts the whole sweep.
ScenarioWork estimate_work(const ScenarioSpec& spec, const WorkShare& share = {}) noexcept;

/// Names of the settings a limit message refers to (the CLI passes its flags, e.g. "--dt";
/// the library default is the scenario-file key, e.g. "loop.dt").
struct WorkKeyNames {
  std::string dt = "loop.dt";
  std::string duration = "loop.duration";
  std::string runs = "monte_carlo.runs";
  std::string grid_step = "grid.step";
  std::string grid_range = "grid.lo / grid.hi";
  std::string comparison_runs = "governor_comparison.runs";
  std::string rrt_iterations = "waypoint.rrt_star.iterations";
  bool grid_in_degrees = false;  ///< print the grid step and range in degrees (as the CLI takes them)
};

/// "" when `spec` stays inside `limits` (recording: whether time series are kept in memory);
/// otherwise one message naming the setting, its value, the limit and the work it would imply,
/// e.g. "grid.step 1e-09 rad gives 1.9e18 cells; the limit is 1e+06".
std::string work_limit_violation(const ScenarioSpec& spec, bool recording, const WorkLimits& limits = {},
                                 const WorkKeyNames& keys = {}, const WorkShare& share = {});

}  // namespace ftmr
