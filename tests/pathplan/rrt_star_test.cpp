// Tests of the OMPL RRT* waypoint planner (pathplan/rrt_star.hpp). Collision checks here are an
// independent exact segment-rectangle test (slab clipping), not OMPL's sampled motion check.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "ftmr/pathplan/rrt_star.hpp"
#include "ftmr/core/validation.hpp"

using namespace ftmr;

namespace {

/// True if some point of the segment a + t (b - a), t in [0, 1], is strictly inside
/// R = (x0 - m, x1 + m) x (y0 - m, y1 + m) (Liang-Barsky: intersect the open slabs in t).
bool segment_hits(const Waypoint& a, const Waypoint& b, const Obstacle& r, double m) {
  double t0 = 0, t1 = 1;
  const double d[2] = {b.x - a.x, b.y - a.y};
  const double p[2] = {a.x, a.y};
  const double lo[2] = {r.x_min - m, r.y_min - m}, hi[2] = {r.x_min + r.width + m, r.y_min + r.height + m};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (!(p[k] > lo[k] && p[k] < hi[k])) return false;  // parallel and outside the open slab
      continue;
    }
    double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;  // open interval of t strictly inside both open slabs
}

/// Min over the path of the L_inf distance to any raw rectangle, by dense sampling (1 mm): the
/// clearance printed for information; the pass/fail check is segment_hits.
double path_clearance(const std::vector<Waypoint>& w, const std::vector<Obstacle>& rects) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < w.size(); ++i) {
    const double L = std::hypot(w[i].x - w[i - 1].x, w[i].y - w[i - 1].y);
    const int n = std::max(1, static_cast<int>(L / 1e-3));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const double x = w[i - 1].x + t * (w[i].x - w[i - 1].x), y = w[i - 1].y + t * (w[i].y - w[i - 1].y);
      for (const Obstacle& r : rects) {
        const double dx = std::max({r.x_min - x, 0.0, x - r.x_min - r.width});
        const double dy = std::max({r.y_min - y, 0.0, y - r.y_min - r.height});
        best = std::min(best, std::max(dx, dy));
      }
    }
  }
  return best;
}

void require_free(const PathReport& r, const RrtStarOptions& o) {
  REQUIRE(r.waypoints.size() >= 2);
  CHECK(r.waypoints.front().x == o.start.x);
  CHECK(r.waypoints.front().y == o.start.y);
  for (size_t i = 1; i < r.waypoints.size(); ++i)
    for (size_t k = 0; k < o.obstacles.size(); ++k) {
      INFO("segment " << i << " obstacle " << k);
      CHECK_FALSE(segment_hits(r.waypoints[i - 1], r.waypoints[i], o.obstacles[k], o.inflation));
    }
  for (const Waypoint& p : r.waypoints) {
    CHECK(p.x >= o.x_min);
    CHECK(p.x <= o.x_max);
    CHECK(p.y >= o.y_min);
    CHECK(p.y <= o.y_max);
  }
}

/// docs/authors-code.md A13, A11 (scenario III): the ten drawn obstacles, start (0, 0), goal (40, 44).
RrtStarOptions scenario3_map() {
  RrtStarOptions o;
  o.x_min = -5;
  o.x_max = 50;
  o.y_min = -5;
  o.y_max = 50;
  o.obstacles = {{0, 35, 8, 5},  {10, 10, 7, 6}, {10, 0, 4, 8},   {19, 14, 7, 6}, {8, 17, 9, 7},
                 {10, 36, 7, 9}, {19, 30, 8, 5}, {20, 22, 12, 4}, {38, 20, 5, 6}, {36, 30, 5, 6}};
  o.start = {0, 0};
  o.goal = {40, 44};
  o.goal_tolerance = 0.5;
  o.inflation = 1.5;
  o.range = 5.0;
  o.max_iterations = 3000;
  return o;
}

}  // namespace

TEST_CASE("independent segment check agrees with hand cases", "[pathplan]") {
  // Hand geometry: unit square [0,1]^2, no inflation.
  const Obstacle sq{0, 0, 1, 1};
  CHECK(segment_hits({-1, 0.5}, {2, 0.5}, sq, 0));        // straight through the middle
  CHECK_FALSE(segment_hits({-1, 1.0}, {2, 1.0}, sq, 0));  // along the top edge: not strictly inside
  CHECK_FALSE(segment_hits({-1, 1.5}, {2, 1.5}, sq, 0));  // above
  CHECK(segment_hits({-1, 1.5}, {2, 1.5}, sq, 0.6));      // above, but inside the 0.6 m growth
  CHECK_FALSE(segment_hits({1.5, -1}, {3, 0.5}, sq, 0));  // passes right of the square
  CHECK(segment_hits({0.5, 0.5}, {0.6, 0.6}, sq, 0));     // entirely inside
  CHECK_FALSE(segment_hits({-1, 0.5}, {-0.1, 0.5}, sq, 0));  // stops short
}

TEST_CASE("free space: RRT* path is close to the straight line", "[pathplan]") {
  RrtStarOptions o;
  o.start = {1, 1};
  o.goal = {9, 8};
  const PathReport r = plan_rrt_star(o);
  INFO(r.message);
  REQUIRE(r.status == PathStatus::kSolved);
  require_free(r, o);
  // Free space: the optimum is the straight segment, |(8, 7)| = sqrt(113) = 10.630 m. RRT* with
  // 3000 iterations and shortcutting should be within 2 % of it (a path no shorter than the
  // segment is guaranteed by the triangle inequality).
  const double straight = std::hypot(8.0, 7.0);
  CHECK(r.length_m >= straight - 1e-9);
  CHECK(r.length_m <= 1.02 * straight);
  CHECK(r.waypoints.back().x == Approx(9).margin(1e-12));  // the exact goal is appended
  CHECK(r.waypoints.back().y == Approx(8).margin(1e-12));
  CHECK(r.waypoints.size() <= 4);  // simplification collapses the tree path
  CHECK(r.iterations == o.max_iterations);
  CHECK_FALSE(r.time_limit_hit);
}

TEST_CASE("wall with a gap: the path passes through the gap", "[pathplan]") {
  // Wall x in [4, 5] from y = 0 to 10 with a gap y in (4.5, 5.5): two rectangles.
  RrtStarOptions o;
  o.obstacles = {{4, 0, 1, 4.5}, {4, 5.5, 1, 4.5}};
  o.inflation = 0.2;  // gap left: 1.0 - 2 * 0.2 = 0.6 m
  o.start = {1, 2};
  o.goal = {9, 8};
  const PathReport r = plan_rrt_star(o);
  INFO(r.message);
  REQUIRE(r.status == PathStatus::kSolved);
  require_free(r, o);
  // The only free crossing of the wall's x band [3.8, 5.2] is y in [4.7, 5.3]: find the segment
  // crossing x = 4.5 and check its y there (hand geometry of the two rectangles + inflation).
  bool crossed = false;
  for (size_t i = 1; i < r.waypoints.size(); ++i) {
    const Waypoint& a = r.waypoints[i - 1];
    const Waypoint& b = r.waypoints[i];
    if ((a.x - 4.5) * (b.x - 4.5) <= 0 && a.x != b.x) {
      const double y = a.y + (4.5 - a.x) / (b.x - a.x) * (b.y - a.y);
      CHECK(y >= 4.7 - 1e-9);
      CHECK(y <= 5.3 + 1e-9);
      crossed = true;
    }
  }
  CHECK(crossed);
  // Lower bound: through the point (4.5, 5) at best, |(3.5, 3)| + |(4.5, 3)| = 4.610 + 5.408 m.
  CHECK(r.length_m >= std::hypot(3.5, 3.0) + std::hypot(4.5, 3.0) - 0.2);
}

TEST_CASE("goal enclosed: no exact path, clearly reported", "[pathplan]") {
  // Goal (8, 8) inside a closed box of four walls (the pocket (7, 9)^2 is free but unreachable).
  RrtStarOptions o;
  o.obstacles = {{6, 6, 4, 0.5}, {6, 9.5, 4, 0.5}, {6, 6, 0.5, 4}, {9.5, 6, 0.5, 4}};
  o.start = {1, 1};
  o.goal = {8, 8};
  o.max_iterations = 1500;
  const PathReport r = plan_rrt_star(o);
  INFO(r.message);
  CHECK(r.status != PathStatus::kSolved);
  CHECK((r.status == PathStatus::kApproximate || r.status == PathStatus::kNoPath));
  CHECK_FALSE(static_cast<bool>(r));
  // The closest reachable point is outside the walls: the box's outer boundary is 2 m from the
  // goal (hand: outer box [6, 10]^2 around (8, 8)), plus the 0.025 m motion-check margin.
  CHECK(r.distance_to_goal_m >= 2.0 - 1e-9);
  if (r.status == PathStatus::kApproximate) {
    CHECK(r.message.find("approximate") != std::string::npos);
    require_free(r, o);
  } else {
    CHECK(r.message.find("no path") != std::string::npos);
  }
}

TEST_CASE("same seed gives the same path, another seed another tree", "[pathplan]") {
  RrtStarOptions o = scenario3_map();
  o.max_iterations = 1500;
  const PathReport a = plan_rrt_star(o);
  const PathReport b = plan_rrt_star(o);
  REQUIRE(a.status == PathStatus::kSolved);
  REQUIRE(b.status == PathStatus::kSolved);
  REQUIRE(a.waypoints.size() == b.waypoints.size());
  for (size_t i = 0; i < a.waypoints.size(); ++i) {
    CHECK(a.waypoints[i].x == b.waypoints[i].x);  // bitwise: same random streams
    CHECK(a.waypoints[i].y == b.waypoints[i].y);
  }
  CHECK(a.raw_length_m == b.raw_length_m);
  o.seed = 7;
  const PathReport c = plan_rrt_star(o);
  REQUIRE(c.status == PathStatus::kSolved);
  // A different seed draws different samples, so the raw tree path differs (equal lengths to the
  // last bit would be a coincidence).
  CHECK(c.raw_length_m != a.raw_length_m);
}

TEST_CASE("scenario III map (docs/authors-code.md A13) is solvable with a 1.5 m inflation", "[pathplan]") {
  const RrtStarOptions o = scenario3_map();
  const PathReport r = plan_rrt_star(o);
  INFO(r.message);
  REQUIRE(r.status == PathStatus::kSolved);
  require_free(r, o);
  // Straight-line distance |(40, 44)| = 59.46 m is a lower bound; the map forces a detour.
  CHECK(r.length_m > std::hypot(40.0, 44.0));
  // The authors' route (docs/authors-code.md A14) is 9.99 + 14.58 + 13.76 + 14.07 + 9.07 +
  // 10.0 = 71.5 m (hand sums of the segment lengths); RRT* + shortcutting should not be much
  // longer (a larger inflation can force a wider detour: allow 15 %).
  CHECK(r.length_m < 1.15 * 71.5);
  CHECK(r.waypoints.size() <= 12);  // moderate count for the waypoint planner
  const double clear = path_clearance(r.waypoints, o.obstacles);
  CHECK(clear >= o.inflation - 1e-3);  // sampled L_inf clearance, consistent with segment_hits
  WARN("scenario III RRT*: " << r.waypoints.size() << " waypoints, " << r.length_m << " m, " << r.planning_time_ms
                             << " ms, clearance " << clear << " m");
}

TEST_CASE("invalid input is a status with the key named", "[pathplan]") {
  RrtStarOptions o;
  o.range = 0;
  PathReport r = plan_rrt_star(o);
  CHECK(r.status == PathStatus::kInvalidInput);
  CHECK(r.message.find("RrtStarOptions.range") != std::string::npos);
  CHECK_THROWS_WITH(ValidateOrThrow(o, "RrtStarOptions"), Catch::StartsWith("RrtStarOptions.range: expected"));
  o = RrtStarOptions{};
  o.obstacles = {{0.5, 0.5, 1, 1}};
  o.start = {1, 1};  // inside the obstacle
  r = plan_rrt_star(o);
  CHECK(r.status == PathStatus::kInvalidInput);
  CHECK(r.message.find("RrtStarOptions.start") != std::string::npos);
  o = RrtStarOptions{};
  o.goal = {20, 5};  // outside the 10 x 10 box
  r = plan_rrt_star(o);
  CHECK(r.status == PathStatus::kInvalidInput);
  CHECK(r.message.find("RrtStarOptions.goal") != std::string::npos);
  o = RrtStarOptions{};
  o.max_iterations = 0;
  std::string why;
  CHECK_FALSE(o.IsValid(&why));
  CHECK(why.find("max_iterations") != std::string::npos);
  CHECK(RrtStarOptions{}.IsValid(nullptr));
}
