#pragma once
// The one library entry point of the scenarios: a ScenarioSpec (scenario/spec.hpp, usually read
// from data/scenarios/<name>.toml by scenario/scenario_file.hpp, then overridden by a CLI) goes
// in, a ScenarioReport comes out. run_scenario plans the route first when the spec asks for an
// RRT* route, then runs the kind's scenario (scenario/scenarios.hpp) and, for the grid, the
// comparison with the authors' data. The reports carry the published figures of
// spec.paper next to their own (scenario/published.hpp).
#include <optional>
#include <string>

#include "ftmr/core/airframe.hpp"
#include "ftmr/pathplan/rrt_star.hpp"
#include "ftmr/scenario/scenarios.hpp"
#include "ftmr/scenario/spec.hpp"
#include "ftmr/scenario/vehicle_values.hpp"

namespace ftmr {

/// The route a waypoint scenario flew (II / III).
struct RoutePlan {
  bool planned = false;              ///< planned by RRT* (spec.waypoint.plan_route)
  std::optional<PathReport> rrt;     ///< the RRT* result when planned
  RrtStarOptions rrt_problem;        ///< the problem solved when planned
  Waypoint start;                    ///< m, (x0, y0)
  double length_m = 0;               ///< start -> waypoints
  /// m, clearance of the commanded route to the raw obstacles (set when there are obstacles).
  std::optional<double> min_clearance_m;
};

struct [[nodiscard]] ScenarioReport {
  ScenarioSpec spec;                 ///< as run (with the planned route and the resolved vehicle values)
  /// Which phi_PE, ASMP horizon and PSMP amplitude were flown and why, and the expected progress
  /// (scenario/vehicle_values.hpp).
  VehicleValuesReport vehicle;
  ScenarioStatus status = ScenarioStatus::kOk;
  std::string message;
  std::optional<HoverMonteCarloReport> monte_carlo;           ///< kHoverMonteCarlo
  std::optional<GridReport> grid;                             ///< kGrid
  std::optional<UpstreamComparison> upstream;                 ///< kGrid with grid.upstream_grid
  std::optional<RoutePlan> route;                             ///< kWaypoint
  std::optional<WaypointReport> waypoint;                     ///< kWaypoint
  std::optional<GovernorComparisonReport> governor_comparison;  ///< kWaypoint + compare_governor
  /// kWaypoint + compare_governor with governor_comparison->horizon_sweep_s (instead of the comparison)
  std::optional<GovernorSweepReport> governor_sweep;
};

/// Runs `spec` on `airframe`: resolves spec.vehicle first (resolve_vehicle_values; its lines go to
/// hooks.progress before anything is flown). Throws std::invalid_argument for an invalid spec (naming the key),
/// an airframe the scenario cannot fly, or an RRT* problem without a solution.
ScenarioReport run_scenario(const ScenarioSpec& spec, const Airframe& airframe, const ScenarioHooks& hooks = {});

}  // namespace ftmr
