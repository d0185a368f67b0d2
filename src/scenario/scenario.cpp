#include "ftmr/scenario/scenario.hpp"

#include <stdexcept>
#include <string>

#include "ftmr/core/format.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {

namespace {

/// Plans the route of `spec` with RRT* into spec.planner.waypoints when asked, and measures it.
RoutePlan plan_route(ScenarioSpec& spec, const ScenarioHooks& hooks) {
  RoutePlan r;
  r.start = {spec.x0(kX), spec.x0(kY)};
  if (spec.waypoint.plan_route) {
    r.planned = true;
    r.rrt_problem = rrt_star_problem(spec);
    if (hooks.progress)
      hooks.progress("scenario " + spec.name + ": RRT* (seed " + std::to_string(r.rrt_problem.seed) + ", inflation " +
                     format_number(r.rrt_problem.inflation) + " m, " + std::to_string(r.rrt_problem.max_iterations) +
                     " iterations) ...");
    r.rrt = plan_rrt_star(r.rrt_problem);
    if (r.rrt->status != PathStatus::kSolved)
      throw std::invalid_argument("ScenarioSpec.waypoint.rrt_star: RRT* did not solve the route of scenario " +
                                  spec.name + ": " + r.rrt->message);
    const std::vector<Waypoint> w = waypoints_from_path(*r.rrt);
    if (w.size() > static_cast<size_t>(kMaxWaypoints))
      throw std::invalid_argument("ScenarioSpec.waypoint.rrt_star: the RRT* route has " + std::to_string(w.size()) +
                                  " waypoints, expected <= " + std::to_string(kMaxWaypoints));
    spec.planner.num_waypoints = static_cast<int>(w.size());
    for (size_t i = 0; i < w.size(); ++i) spec.planner.waypoints[i] = w[i];
  }
  const std::vector<Waypoint> w(spec.planner.waypoints.begin(),
                                spec.planner.waypoints.begin() + spec.planner.num_waypoints);
  r.length_m = route_length(r.start, w);
  if (!spec.waypoint.field.obstacles.empty())
    r.min_clearance_m = route_min_clearance(r.start, w, spec.waypoint.field.obstacles);
  return r;
}

}  // namespace

ScenarioReport run_scenario(const ScenarioSpec& spec, const Airframe& airframe, const ScenarioHooks& hooks) {
  ValidateOrThrow(spec, "ScenarioSpec");
  ScenarioReport rep;
  rep.spec = spec;
  auto take = [&rep](ScenarioStatus status, const std::string& message) {
    rep.status = status;
    rep.message = message;
  };
  auto resolve = [&] {
    rep.vehicle = resolve_vehicle_values(rep.spec, airframe);
    if (hooks.progress)
      for (const std::string& line : rep.vehicle.lines) hooks.progress("scenario " + spec.name + ": " + line);
  };
  switch (spec.kind) {
    case ScenarioKind::kHoverMonteCarlo:
      resolve();
      rep.monte_carlo = run_hover_monte_carlo(airframe, rep.spec, hooks);
      take(rep.monte_carlo->status, rep.monte_carlo->message);
      break;
    case ScenarioKind::kGrid:
      resolve();
      rep.grid = run_grid(airframe, rep.spec, hooks);
      take(rep.grid->status, rep.grid->message);
      if (!spec.grid.upstream_grid.empty())
        rep.upstream = compare_with_upstream(*rep.grid, spec.loop.duration, spec.grid.upstream_grid);
      break;
    case ScenarioKind::kWaypoint:
      rep.route = plan_route(rep.spec, hooks);
      resolve();
      if (spec.compare_governor && spec.governor_comparison && !spec.governor_comparison->horizon_sweep_s.empty()) {
        rep.governor_sweep = run_governor_horizon_sweep(airframe, rep.spec, hooks);
        take(rep.governor_sweep->status, rep.governor_sweep->message);
      } else if (spec.compare_governor) {
        rep.governor_comparison = run_governor_comparison(airframe, rep.spec, hooks);
        take(rep.governor_comparison->status, rep.governor_comparison->message);
      } else {
        rep.waypoint = run_waypoint_scenario(airframe, rep.spec, hooks);
        take(rep.waypoint->status, rep.waypoint->message);
      }
      break;
  }
  // A sweep's shard without a case: say so instead of reporting statistics of nothing.
  const auto empty_shard = [&](long total, size_t cases) {
    if (cases == 0)
      take(ScenarioStatus::kEmpty, "no case in this shard (shard " + std::to_string(hooks.shard_index) + "/" +
                                       std::to_string(hooks.shard_count) + " of " + std::to_string(total) +
                                       " cases): nothing to summarise");
  };
  if (rep.monte_carlo) empty_shard(rep.monte_carlo->total_cases, rep.monte_carlo->cases.size());
  if (rep.grid) empty_shard(rep.grid->total_cases, rep.grid->cases.size());
  if (rep.governor_comparison) empty_shard(rep.governor_comparison->total_cases, rep.governor_comparison->cases.size());
  return rep;
}

}  // namespace ftmr
