// RRT* waypoint planning in a 2-D rectangle field (see rrt_star.hpp). The only OMPL translation
// unit of the toolkit.
#include "ftmr/pathplan/rrt_star.hpp"
#include "ftmr/core/validation.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

namespace ftmr {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

bool fail(std::string* why, const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << key << ": expected " << cond << ", got " << got;
  return InvalidBecause(why, s.str());
}

// Local seeds of the three random streams of one run (all derived from options.seed; distinct so
// the streams are not the same sequence). OMPL's RNG wants a seed > 0.
std::uint32_t sub_seed(std::uint32_t seed, std::uint32_t k) noexcept {
  // splitmix32-style mixing of (seed, k); never 0.
  std::uint32_t z = seed + 0x9E3779B9u * (k + 1u);
  z = (z ^ (z >> 16)) * 0x85EBCA6Bu;
  z = (z ^ (z >> 13)) * 0xC2B2AE35u;
  z ^= z >> 16;
  return z == 0 ? 1u : z;
}

/// Uniform sampler of the box with a local seed (OMPL's default sampler draws its seed from the
/// process-wide seed generator).
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// RRT* whose own RNG (goal-bias draws) has a local seed.
class SeededRrtStar : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTstar(si) { rng_.setLocalSeed(seed); }
};

/// Path simplifier whose RNG (shortcut endpoints) has a local seed.
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

/// True if (x, y) is strictly inside r grown by m on every side (L_inf distance < m).
bool inside_grown(const Obstacle& r, double x, double y, double m) noexcept {
  return x > r.x_min - m && x < r.x_min + r.width + m && y > r.y_min - m && y < r.y_min + r.height + m;
}

std::vector<Waypoint> points_of(const og::PathGeometric& p) {
  std::vector<Waypoint> v;
  v.reserve(p.getStateCount());
  for (std::size_t i = 0; i < p.getStateCount(); ++i) {
    const auto* s = p.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    v.push_back({s->values[0], s->values[1]});
  }
  return v;
}

double length_of(const std::vector<Waypoint>& v) noexcept {
  double L = 0;
  for (std::size_t i = 1; i < v.size(); ++i) L += std::hypot(v[i].x - v[i - 1].x, v[i].y - v[i - 1].y);
  return L;
}

}  // namespace

const char* to_string(PathStatus s) noexcept {
  switch (s) {
    case PathStatus::kSolved: return "solved";
    case PathStatus::kApproximate: return "approximate";
    case PathStatus::kNoPath: return "no_path";
    case PathStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

bool RrtStarOptions::IsValid(std::string* why) const {
  const auto fin = [](double v) { return std::isfinite(v); };
  if (!(fin(x_min) && fin(x_max) && x_min < x_max)) return fail(why, "x_max", "finite and > x_min (m)", x_max);
  if (!(fin(y_min) && fin(y_max) && y_min < y_max)) return fail(why, "y_max", "finite and > y_min (m)", y_max);
  for (const Obstacle& r : obstacles) {
    if (!(fin(r.x_min) && fin(r.y_min))) return fail(why, "obstacles.x_min/y_min", "finite (m)", r.x_min);
    if (!(fin(r.width) && r.width > 0)) return fail(why, "obstacles.width", "finite and > 0 (m)", r.width);
    if (!(fin(r.height) && r.height > 0)) return fail(why, "obstacles.height", "finite and > 0 (m)", r.height);
  }
  if (!(fin(inflation) && inflation >= 0)) return fail(why, "inflation", "finite and >= 0 (m)", inflation);
  if (!(fin(start.x) && fin(start.y))) return fail(why, "start", "finite coordinates (m)", start.x);
  if (!(fin(goal.x) && fin(goal.y))) return fail(why, "goal", "finite coordinates (m)", goal.x);
  if (!(fin(goal_tolerance) && goal_tolerance > 0)) return fail(why, "goal_tolerance", "finite and > 0 (m)", goal_tolerance);
  if (!(fin(range) && range > 0)) return fail(why, "range", "finite and > 0 (m)", range);
  if (!(goal_bias >= 0 && goal_bias <= 1)) return fail(why, "goal_bias", "in [0, 1]", goal_bias);
  if (max_iterations < 1) return fail(why, "max_iterations", ">= 1", max_iterations);
  if (!(fin(time_limit) && time_limit > 0)) return fail(why, "time_limit", "finite and > 0 (s)", time_limit);
  if (seed < 1) return fail(why, "seed", ">= 1", seed);
  if (!(fin(collision_resolution) && collision_resolution > 0))
    return fail(why, "collision_resolution", "finite and > 0 (m)", collision_resolution);
  return true;
}

PathReport plan_rrt_star(const RrtStarOptions& o) {
  PathReport rep;
  std::string why;
  if (!o.IsValid(&why)) {
    rep.status = PathStatus::kInvalidInput;
    rep.message = "RrtStarOptions." + why;
    return rep;
  }
  // Sample spacing h <= collision_resolution; the validity margin inflation + h/2 makes every
  // accepted straight motion free of the obstacles grown by `inflation` (rrt_star.hpp).
  const double margin = o.inflation + 0.5 * o.collision_resolution;
  const std::vector<Obstacle> rects = o.obstacles;
  const double bx0 = o.x_min, bx1 = o.x_max, by0 = o.y_min, by1 = o.y_max;
  auto free_point = [rects, margin, bx0, bx1, by0, by1](double x, double y) {
    if (!(x >= bx0 && x <= bx1 && y >= by0 && y <= by1)) return false;
    for (const Obstacle& r : rects)
      if (inside_grown(r, x, y, margin)) return false;
    return true;
  };
  const auto where = [](const Waypoint& p) {
    std::ostringstream s;
    s << "(" << p.x << ", " << p.y << ")";
    return s.str();
  };
  if (!free_point(o.start.x, o.start.y)) {
    rep.status = PathStatus::kInvalidInput;
    rep.message = "RrtStarOptions.start: expected a point in the box outside every obstacle grown by inflation + "
                  "collision_resolution/2 = " + std::to_string(margin) + " m, got " + where(o.start);
    return rep;
  }
  if (!free_point(o.goal.x, o.goal.y)) {
    rep.status = PathStatus::kInvalidInput;
    rep.message = "RrtStarOptions.goal: expected a point in the box outside every obstacle grown by inflation + "
                  "collision_resolution/2 = " + std::to_string(margin) + " m, got " + where(o.goal);
    return rep;
  }

  // OMPL prints its per-solve progress at LOG_INFO; keep warnings and errors.
  if (ompl::msg::getLogLevel() < ompl::msg::LOG_WARN) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, o.x_min);
  bounds.setHigh(0, o.x_max);
  bounds.setLow(1, o.y_min);
  bounds.setHigh(1, o.y_max);
  space->setBounds(bounds);
  // Every sampler allocation gets its own seed, in allocation order (deterministic).
  auto sampler_count = std::make_shared<std::uint32_t>(0u);
  const std::uint32_t seed = o.seed;
  space->setStateSamplerAllocator([sampler_count, seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, sub_seed(seed, 10u + (*sampler_count)++));
  });
  // DiscreteMotionValidator: segment count ceil(d / (fraction * max extent)) -> spacing <= h.
  space->setLongestValidSegmentFraction(o.collision_resolution / space->getMaximumExtent());

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([free_point](const ob::State* st) {
    const auto* v = st->as<ob::RealVectorStateSpace::StateType>();
    return free_point(v->values[0], v->values[1]);
  });
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
  start[0] = o.start.x;
  start[1] = o.start.y;
  goal[0] = o.goal.x;
  goal[1] = o.goal.y;
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal, o.goal_tolerance);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

  auto planner = std::make_shared<SeededRrtStar>(si, sub_seed(seed, 1u));
  planner->setRange(o.range);
  planner->setGoalBias(o.goal_bias);
  planner->setProblemDefinition(pdef);
  planner->setup();

  // Termination: exactly max_iterations evaluations of the condition (RRT* evaluates it once
  // per iteration, `while (ptc == false)`), OR the wall-time safety cap.
  long evaluations = 0;
  const long max_it = o.max_iterations;
  const ob::PlannerTerminationCondition by_count([&evaluations, max_it] { return ++evaluations > max_it; });
  const auto t0 = std::chrono::steady_clock::now();
  const double cap = o.time_limit;
  const ob::PlannerTerminationCondition by_time([t0, cap] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= cap;
  });
  const ob::PlannerStatus solved = planner->solve(ob::plannerOrTerminationCondition(by_count, by_time));
  rep.iterations = static_cast<long>(planner->numIterations());
  rep.time_limit_hit = rep.iterations < max_it;

  const bool have_path = (solved == ob::PlannerStatus::EXACT_SOLUTION ||
                          solved == ob::PlannerStatus::APPROXIMATE_SOLUTION) && pdef->hasSolution();
  if (!have_path) {
    rep.status = PathStatus::kNoPath;
    rep.planning_time_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rep.message = std::string("no path: OMPL status '") + solved.asString() + "' after " +
                  std::to_string(rep.iterations) + " iterations" + (rep.time_limit_hit ? " (time limit hit)" : "");
    return rep;
  }
  og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
  const bool exact = solved == ob::PlannerStatus::EXACT_SOLUTION && !pdef->hasApproximateSolution();
  // Finish at the goal itself when the joining motion is free (the tree vertex is only within
  // goal_tolerance of it).
  if (exact) {
    const ob::State* last = path.getState(path.getStateCount() - 1);
    if (si->distance(last, goal.get()) > 1e-12 && si->checkMotion(last, goal.get())) path.append(goal.get());
  }
  rep.raw_waypoints = static_cast<int>(path.getStateCount());
  rep.raw_length_m = length_of(points_of(path));
  if (o.simplify && path.getStateCount() > 2) {
    SeededSimplifier simp(si, sub_seed(seed, 2u));
    // Alternate vertex reduction and shortcutting until neither shortens the path (bounded).
    for (int pass = 0; pass < 10; ++pass) {
      const bool a = simp.reduceVertices(path);
      const bool b = simp.shortcutPath(path);
      const bool c = simp.collapseCloseVertices(path);
      if (!a && !b && !c) break;
    }
  }
  rep.planning_time_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.waypoints = points_of(path);
  rep.length_m = length_of(rep.waypoints);
  const Waypoint& e = rep.waypoints.back();
  rep.distance_to_goal_m = std::hypot(e.x - o.goal.x, e.y - o.goal.y);

  std::ostringstream msg;
  if (exact) {
    rep.status = PathStatus::kSolved;
    msg << "solved";
  } else if (rep.waypoints.size() < 2 ||
             rep.distance_to_goal_m >= std::hypot(o.start.x - o.goal.x, o.start.y - o.goal.y) - 1e-9) {
    rep.status = PathStatus::kNoPath;
    msg << "no path: the tree got no closer to the goal than the start";
  } else {
    rep.status = PathStatus::kApproximate;
    msg << "approximate: no path reaches the goal; the path ends " << rep.distance_to_goal_m
        << " m from it (goal_tolerance " << o.goal_tolerance << " m)";
  }
  msg << "; " << rep.waypoints.size() << " waypoints, " << rep.length_m << " m, " << rep.iterations << " iterations";
  if (rep.time_limit_hit) msg << " (time limit " << o.time_limit << " s hit: result depends on wall time)";
  rep.message = msg.str();
  return rep;
}

}  // namespace ftmr
