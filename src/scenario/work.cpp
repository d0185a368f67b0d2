// Work estimate and limits of a scenario (include/ftmr/scenario/work.hpp).
#include "ftmr/scenario/work.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "ftmr/core/constants.hpp"

namespace ftmr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// 6 significant digits: a limit message is read, not parsed.
std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Cases of shard K/N among n: #{i in [0, n) : i % N == K} = ceil((n - K) / N), 0 if K >= n.
double share_of(double n, const WorkShare& share) noexcept {
  if (share.replayed || share.shard_count < 1 || share.shard_index < 0 || share.shard_index >= share.shard_count)
    return n;
  const double k = share.shard_index, N = share.shard_count;
  return n > k ? std::ceil((n - k) / N) : 0.0;
}

}  // namespace

bool WorkLimits::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(max_steps_per_run >= 1)) return fail("max_steps_per_run: expected >= 1");
  if (!(max_total_steps >= max_steps_per_run)) return fail("max_total_steps: expected >= max_steps_per_run");
  if (!(max_grid_cells >= 1)) return fail("max_grid_cells: expected >= 1");
  if (!(max_runs >= 1)) return fail("max_runs: expected >= 1");
  if (!(max_recorded_steps >= 1)) return fail("max_recorded_steps: expected >= 1");
  if (max_rrt_iterations < 1) return fail("max_rrt_iterations: expected >= 1");
  return true;
}

ScenarioWork estimate_work(const ScenarioSpec& spec, const WorkShare& share) noexcept {
  ScenarioWork w;
  const double dt = spec.loop.dt, T = spec.loop.duration;
  w.steps_per_run = (dt > 0 && std::isfinite(dt) && T >= 0 && std::isfinite(T)) ? std::ceil(T / dt) : kInf;
  const double nc = static_cast<double>(spec.controllers.size());
  // Runs per case of a sweep (and the whole sweep's cases); the share scales them below.
  double runs_per_case = 0;
  switch (spec.kind) {
    case ScenarioKind::kHoverMonteCarlo:
      w.sweep_cases = static_cast<double>(spec.monte_carlo.runs);
      runs_per_case = nc * 2;
      break;
    case ScenarioKind::kGrid: {
      const GridSpec& g = spec.grid;
      const double span = g.hi - g.lo;
      w.grid_side = (g.step > 0 && std::isfinite(g.step) && span >= 0 && std::isfinite(span))
                        ? std::floor(span / g.step + 1e-9) + 1
                        : kInf;
      w.grid_cells = w.grid_side * w.grid_side;
      w.sweep_cases = w.grid_cells;
      runs_per_case = nc * (static_cast<double>(g.phi_pe.size()) + 1);
      break;
    }
    case ScenarioKind::kWaypoint:
      if (spec.compare_governor && spec.governor_comparison) {
        // Comparison: planner + governor per run; sweep: the governor at each horizon.
        const GovernorComparisonSpec& g = *spec.governor_comparison;
        const double nh = static_cast<double>(g.horizon_sweep_s.size());
        w.runs = nh * g.runs;  // the horizon sweep (one invocation)
        if (nh == 0) {         // the comparison: case k = run k of both sides
          w.sweep_cases = g.runs;
          runs_per_case = 2.0;
        }
        // The predictive governor also integrates its model: per period at most max_evaluations + 1
        // predictions of horizon / model_step samples each (the largest swept horizon bounds all).
        if (g.governor.variant == GovernorVariant::kPredictive) {
          const PredictiveGovernorOptions& p = g.governor.predictive;
          double horizon = p.horizon_steps * p.period;
          for (double h : g.horizon_sweep_s) horizon = std::fmax(horizon, h);
          const double periods = (p.period > 0 && std::isfinite(T)) ? std::ceil(T / p.period) : kInf;
          const double per_run = periods * (p.max_evaluations + 1.0) * (p.model_step > 0 ? horizon / p.model_step : kInf);
          // governor runs: nh x runs for the sweep, one per case for the comparison (scaled below)
          w.prediction_steps = nh > 0 ? per_run * g.runs * nh : per_run;
        }
      } else {
        w.runs = nc * (spec.waypoint.run_standalone ? 2 : 1);
      }
      break;
  }
  if (w.sweep_cases > 0 || runs_per_case > 0) {  // a sweep that shards
    w.share_cases = share_of(w.sweep_cases, share);
    const double flown = share.replayed ? 0.0 : w.share_cases;
    w.runs = flown * runs_per_case;
    if (spec.kind == ScenarioKind::kWaypoint) w.prediction_steps = flown > 0 ? w.prediction_steps * flown : 0.0;
  }
  w.total_steps = (w.runs > 0 ? w.runs * w.steps_per_run : 0.0) + w.prediction_steps;  // 0 x inf is not 0
  return w;
}

std::string work_limit_violation(const ScenarioSpec& spec, bool recording, const WorkLimits& limits,
                                 const WorkKeyNames& keys, const WorkShare& share) {
  const ScenarioWork w = estimate_work(spec, share);
  std::ostringstream m;
  const std::string steps_of = keys.duration + " " + num(spec.loop.duration) + " s at " + keys.dt + " " +
                               num(spec.loop.dt) + " s gives " + num(w.steps_per_run) + " steps per run";
  // "" for the whole sweep, else " (n cases in shard K/N)": the limits count the share's cases.
  const bool part = !share.replayed && share.shard_count > 1 && w.share_cases != w.sweep_cases;
  const std::string in_shard = part ? " (" + num(w.share_cases) + " cases in shard " + std::to_string(share.shard_index) +
                                          "/" + std::to_string(share.shard_count) + ")"
                                    : "";
  if (spec.kind == ScenarioKind::kGrid && !(w.share_cases <= limits.max_grid_cells)) {
    const double k = keys.grid_in_degrees ? 1 / kRadPerDeg : 1.0;
    const char* unit = keys.grid_in_degrees ? " deg" : " rad";
    m << keys.grid_step << " " << num(k * spec.grid.step) << unit << " over " << keys.grid_range << " ["
      << num(k * spec.grid.lo) << ", " << num(k * spec.grid.hi) << "]" << unit << " gives " << num(w.grid_side) << " x "
      << num(w.grid_side) << " = " << num(w.grid_cells) << " cells" << in_shard << "; the limit is "
      << num(limits.max_grid_cells) << " cells" << (share.replayed ? " in a merge" : "")
      << ": use a larger step or a smaller range" << (share.replayed ? "" : ", or more shards");
    return m.str();
  }
  if (spec.kind == ScenarioKind::kHoverMonteCarlo && !(w.share_cases <= limits.max_runs)) {
    m << keys.runs << " " << spec.monte_carlo.runs << in_shard << ": the limit is " << num(limits.max_runs) << " runs"
      << (share.replayed ? " in a merge" : "");
    return m.str();
  }
  if (spec.compare_governor && spec.governor_comparison) {
    const double runs = w.sweep_cases > 0 ? w.share_cases : spec.governor_comparison->runs;
    if (!(runs <= limits.max_runs)) {
      m << keys.comparison_runs << " " << spec.governor_comparison->runs << in_shard << ": the limit is "
        << num(limits.max_runs) << " runs" << (share.replayed ? " in a merge" : "");
      return m.str();
    }
  }
  if (share.replayed) return "";  // nothing is flown
  if (spec.kind == ScenarioKind::kWaypoint && spec.waypoint.rrt_star &&
      spec.waypoint.rrt_star->max_iterations > limits.max_rrt_iterations) {
    m << keys.rrt_iterations << " " << spec.waypoint.rrt_star->max_iterations << ": the limit is "
      << limits.max_rrt_iterations << " iterations";
    return m.str();
  }
  if (!(w.steps_per_run <= limits.max_steps_per_run)) {
    m << steps_of << "; the limit is " << num(limits.max_steps_per_run) << " steps per run";
    return m.str();
  }
  if (recording && spec.kind == ScenarioKind::kWaypoint && !(w.steps_per_run <= limits.max_recorded_steps)) {
    m << steps_of << " to record in memory (--out); the limit for a recorded run is "
      << num(limits.max_recorded_steps) << " steps: use a larger " << keys.dt << " or a shorter " << keys.duration;
    return m.str();
  }
  if (!(w.total_steps <= limits.max_total_steps)) {
    m << steps_of << ", x " << num(w.runs) << " runs" << in_shard;
    if (w.prediction_steps > 0) m << " + " << num(w.prediction_steps) << " governor model samples";
    m << " = " << num(w.total_steps) << " steps; the limit is " << num(limits.max_total_steps)
      << " steps in one invocation";
    return m.str();
  }
  return "";
}

}  // namespace ftmr
