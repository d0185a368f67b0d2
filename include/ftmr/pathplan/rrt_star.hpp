#pragma once
// Offline 2-D obstacle-field path planning with RRT* (Karaman & Frazzoli 2011, as implemented by
// OMPL 1.5 `ompl::geometric::RRTstar`): the waypoint generator of Nam et al. Scenario III.
//
// Workspace: the box [x_min, x_max] x [y_min, y_max] (m, world frame W). Obstacles: axis-aligned
// rectangles [x_min, x_min + width] x [y_min, y_min + height], extruded vertically, each grown by
// `inflation` on every side (square corners: the grown set is the L_inf ball of radius
// `inflation` around the rectangle, conservative at the corners).
//
// Guarantee: no point of a straight segment between consecutive returned waypoints is strictly
// inside an obstacle grown by `inflation`.
// The motion check samples each edge with spacing h <= collision_resolution and rejects a sample
// whose L_inf distance to a rectangle is < inflation + h/2: a point of the segment is within
// Euclidean (hence L_inf) distance h/2 of a sample, so its L_inf distance is >= inflation.
//
// Determinism: RRT* runs for exactly `max_iterations` iterations (a counting termination
// condition; `time_limit` is only a safety cap, reported if it is hit). Every random number the
// run draws (state sampler, RRT* goal bias, path simplifier) comes from an OMPL RNG with a local
// seed derived from `seed`, so a given seed gives the same path whatever else used OMPL in the
// process. This header does not include OMPL (it is private to rrt_star.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "ftmr/core/geometry2d.hpp"

namespace ftmr {

struct RrtStarOptions {
  double x_min = 0, x_max = 10, y_min = 0, y_max = 10;  ///< m, workspace box, x_min < x_max, y_min < y_max
  std::vector<Obstacle> obstacles;    ///< width, height > 0
  double inflation = 0.0;             ///< m, >= 0, grown on every side of every obstacle
  Waypoint start{0, 0};               ///< m, inside the box and outside the grown obstacles
  Waypoint goal{10, 10};              ///< m, inside the box and outside the grown obstacles
  double goal_tolerance = 0.1;        ///< m, > 0: a tree vertex this close to `goal` solves
  double range = 3.0;                 ///< m, > 0: RRT* maximum edge length (OMPL setRange)
  double goal_bias = 0.05;            ///< [0, 1]: probability of sampling the goal (OMPL default)
  int max_iterations = 3000;          ///< >= 1: RRT* iterations (the termination rule)
  double time_limit = 10.0;           ///< s, > 0: safety cap on wall time (status message if hit)
  std::uint32_t seed = 1;             ///< >= 1: seed of every random draw of the run
  double collision_resolution = 0.05; ///< m, > 0: maximum spacing of the motion-check samples
  /// Shortcut the raw RRT* path (OMPL PathSimplifier: reduceVertices, shortcutPath,
  /// collapseCloseVertices), checked with the same motion validator: fewer waypoints, shorter.
  bool simplify = true;
  /// true if valid, else false and "<key>: expected <condition>, got <value>" in *why (first
  /// violation; numbers only, the geometry of start/goal is checked by plan_rrt_star).
  /// ValidateOrThrow(o, "RrtStarOptions") throws it (core/validation.hpp).
  bool IsValid(std::string* why) const;
};

enum class PathStatus {
  kSolved,        ///< the last waypoint is within goal_tolerance of the goal
  kApproximate,   ///< no exact solution: the path ends at the tree vertex closest to the goal
  kNoPath,        ///< no path at all (the tree never left the start, or time cap without any path)
  kInvalidInput,  ///< bad options, or start / goal outside the box or inside a grown obstacle
};
const char* to_string(PathStatus s) noexcept;

struct [[nodiscard]] PathReport {
  PathStatus status = PathStatus::kNoPath;
  std::string message;
  /// m, start first; the last is the goal itself when kSolved (the exact goal replaces the tree
  /// vertex if the joining segment is collision-free) or the closest vertex when kApproximate.
  std::vector<Waypoint> waypoints;
  double length_m = 0;                ///< sum of the segment lengths (0 if no path)
  double raw_length_m = 0;            ///< before simplification
  int raw_waypoints = 0;              ///< before simplification
  double distance_to_goal_m = 0;      ///< from the last waypoint
  double planning_time_ms = 0;        ///< wall time of solve + simplification
  long iterations = 0;                ///< RRT* iterations run
  bool time_limit_hit = false;        ///< the safety cap ended the search (result then wall-time dependent)
  explicit operator bool() const noexcept { return status == PathStatus::kSolved; }
};

/// Plans from options.start to options.goal. Never throws for bad options: kInvalidInput + message.
PathReport plan_rrt_star(const RrtStarOptions& options);

}  // namespace ftmr
