#pragma once
// 2-D geometry in the horizontal plane of the world frame W (m, core/conventions.hpp), shared by
// the planner (waypoints), pathplan (RRT* routes) and scenario (routes, obstacle fields).

namespace ftmr {

/// A point (x, y) of the horizontal plane.
struct Waypoint {
  double x = 0, y = 0;  ///< m, world frame
};

/// Axis-aligned rectangle [x_min, x_min + width] x [y_min, y_min + height] in W (m), extruded
/// vertically.
struct Obstacle {
  double x_min = 0, y_min = 0, width = 0, height = 0;
};

}  // namespace ftmr
