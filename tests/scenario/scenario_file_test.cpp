// Tests of the scenario-file loader (scenario/scenario_file.hpp): the shipped set-ups
// (data/scenarios/*.toml) against the paper / the authors' code, the bad-file corpus
// (tests/scenario/bad_scenarios/: every message names file, line, key and condition), and a
// user's own obstacle field (tests/scenario/data/single_obstacle.toml) flown by run_scenario.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/scenario/scenario.hpp"
#include "ftmr/scenario/scenario_file.hpp"

using namespace ftmr;

namespace {

constexpr double kDeg = kScenarioDeg;

std::string data(const std::string& rel) { return std::string(FTMR_DATA_DIR) + "/" + rel; }
std::string test_file(const std::string& rel) { return std::string(FTMR_TEST_DIR) + "/" + rel; }

/// The message of the ScenarioFileError thrown by loading `path` ("" if none was thrown).
std::string load_error(const std::string& path) {
  try {
    (void)load_scenario_file(path);
  } catch (const ScenarioFileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Shipped scenario files hold the set-ups of the paper and the authors' code", "[scenario][file]") {
  // Values: docs/authors-code.md A11-A15 (scenario set-ups as coded) and Nam et al. Section 5.
  const ScenarioSpec one = load_scenario_file(data("scenarios/I.toml"));
  CHECK(one.name == "I");
  CHECK(one.kind == ScenarioKind::kHoverMonteCarlo);
  CHECK(one.paper == PaperFigures::kTable3ScenarioI);
  CHECK(one.airframe == data("airframes/quadrotor_paper.toml"));  // relative path resolved
  CHECK(one.loop.failed_rotor == 3);                               // R4, 0-based
  CHECK(one.loop.dt == 1e-3);
  CHECK(one.loop.duration == 10.0);
  CHECK(one.loop.metrics_start == 0.0);
  CHECK(one.loop.metrics_end == 5.0);  // the window that reproduces Table 3 (A12)
  CHECK(one.monte_carlo.runs == 100);
  CHECK(one.monte_carlo.phi0_mean == 20 * kDeg);
  CHECK(one.monte_carlo.phi0_sd == 10 * kDeg);
  CHECK(one.x0(kZ) == 3.0);
  CHECK(one.planner.phi_pe == 40 * kDeg);
  CHECK(one.planner.asmp_horizon == std::optional<double>(1.0));
  CHECK_FALSE(one.attitude_replanning);
  CHECK(one.controllers.size() == 3);

  const ScenarioSpec grid = load_scenario_file(data("scenarios/I-2.toml"));
  CHECK(grid.kind == ScenarioKind::kGrid);
  CHECK(grid.grid.lo == -40 * kDeg);
  CHECK(grid.grid.hi == 40 * kDeg);
  CHECK(grid.grid.step == 1 * kDeg);
  CHECK(grid_count(grid.grid) == 81);
  CHECK(grid.grid.phi_pe == std::vector<double>{0.0, 20 * kDeg, 40 * kDeg, 60 * kDeg});
  CHECK(grid.loop.dt == 1e-2);
  CHECK(grid.loop.duration == 15.0);
  CHECK(std::isinf(grid.loop.metrics_end));  // the whole run

  const ScenarioSpec two = load_scenario_file(data("scenarios/II.toml"));
  CHECK(two.kind == ScenarioKind::kWaypoint);
  REQUIRE(two.planner.num_waypoints == 1);
  CHECK(two.planner.waypoints[0].x == 25.0);
  CHECK(two.planner.waypoints[0].y == -10.0);
  CHECK(two.planner.safe_zone_radius == 2.0);
  CHECK(two.planner.switching_radius == 1.5);
  CHECK_FALSE(two.planner.asmp_horizon);  // minimal certified
  CHECK(two.waypoint.field.obstacles.empty());
  CHECK(two.waypoint.position_gain == 0.1);
  CHECK_FALSE(two.governor_comparison);
  // A10: healthy flight toward (10, 0), commands within +-10 deg, R4 fails at 5 s; about 80 s
  // after the failure (A11), metrics over the whole failed run.
  REQUIRE(two.waypoint.pre_failure);
  CHECK(two.waypoint.pre_failure->duration == 5.0);
  CHECK(two.waypoint.pre_failure->goal.x == 10.0);
  CHECK(two.waypoint.pre_failure->goal.y == 0.0);
  CHECK(two.waypoint.pre_failure->tilt_limit == 10 * kDeg);
  CHECK(two.waypoint.pre_failure->dt == two.loop.dt);
  CHECK(two.loop.duration == 80.0);
  CHECK(two.loop.metrics_start == 0.0);
  CHECK(two.loop.metrics_end == 80.0);
  CHECK(two.paper == PaperFigures::kTable3ScenarioII);
  // The start-at-rest variant stays available by name; it is not Table 3's set-up.
  const ScenarioSpec rest = load_scenario_file(data("scenarios/II-rest.toml"));
  CHECK(rest.name == "II-rest");
  CHECK_FALSE(rest.waypoint.pre_failure);
  CHECK(rest.loop.duration == 120.0);
  CHECK(rest.paper == PaperFigures::kNone);
  CHECK(rest.planner.waypoints[0].x == 25.0);

  const ScenarioSpec three = load_scenario_file(data("scenarios/III.toml"));
  CHECK(three.planner.num_waypoints == 6);
  CHECK(three.planner.waypoints[5].x == 40.0);
  CHECK(three.planner.waypoints[5].y == 44.0);
  REQUIRE(three.waypoint.field.obstacles.size() == 10);
  CHECK(three.waypoint.field.obstacles[2].x_min == 10.0);  // [10, 0, 4, 8]
  CHECK(three.waypoint.field.obstacles[2].height == 8.0);
  CHECK(three.waypoint.field.inflation == 0.2);
  CHECK(three.loop.dt == 5e-3);
  CHECK(three.loop.duration == 200.0);
  CHECK(three.planner.lookahead_distance == 2.5);
  CHECK(three.planner.switch_on_closest_approach);
  REQUIRE(three.waypoint.rrt_star);
  CHECK(three.waypoint.rrt_star->inflation == 2.0);
  CHECK(three.waypoint.rrt_star->max_iterations == 3000);
  REQUIRE(three.governor_comparison);
  CHECK(three.governor_comparison->runs == 25);
  CHECK(three.governor_comparison->noise.sd == 0.01);
  CHECK(three.governor_comparison->governor.options.roll_max == ReferenceGovernorOptions{}.roll_max);
  CHECK(three.governor_comparison->stop.after_arrival == 5.0);
  // The predictive governor is III's default (data/scenarios/III.toml [governor_comparison.predictive]).
  CHECK(three.governor_comparison->governor.variant == GovernorVariant::kPredictive);
  CHECK(three.governor_comparison->governor.predictive.period == 0.1);
  CHECK(three.governor_comparison->governor.predictive.model_step == three.loop.dt);
  CHECK(three.governor_comparison->governor.predictive.roll_max == Approx(40.0 * kRadPerDeg));
  // The tuning fields fly the same vehicle, noise and governor on other obstacles (RRT* routes).
  for (const char* tune : {"scenarios/III-tune-a.toml", "scenarios/III-tune-b.toml"}) {
    const ScenarioSpec t = load_scenario_file(data(tune));
    REQUIRE(t.governor_comparison);
    CHECK(t.waypoint.plan_route);
    CHECK(t.governor_comparison->runs == three.governor_comparison->runs);
    CHECK(t.governor_comparison->governor.predictive.horizon_steps == three.governor_comparison->governor.predictive.horizon_steps);
    CHECK(t.waypoint.field.obstacles.size() >= 8);
    CHECK(t.waypoint.field.obstacles[0].x_min != three.waypoint.field.obstacles[0].x_min);
  }
  // The RRT* problem takes start, goal and obstacles from the scenario.
  const RrtStarOptions rp = rrt_star_problem(three);
  CHECK(rp.obstacles.size() == 10);
  CHECK(rp.goal.x == 40.0);
  CHECK(rp.goal.y == 44.0);
  CHECK(rp.start.x == 0.0);
}

TEST_CASE("Bad scenario files: every message names file, line, key and condition", "[scenario][file]") {
  struct Case {
    const char* file;
    int line;         ///< 0: no line check
    const char* what;  ///< "<key>: <condition>" part of the message
  };
  // Line numbers of the offending value in tests/scenario/bad_scenarios/<file>.toml.
  const Case cases[] = {
      {"syntax_error", 11, ":14: TOML syntax error"},
      {"unknown_key_top", 8, "colour: unknown key (allowed: name, source"},
      {"unknown_key_route", 20, "route.radius_m: unknown key (allowed: waypoints_m"},
      {"table_of_other_kind", 16, "grid: table not allowed for kind \"waypoint\""},
      {"wrong_type_duration", 11, "simulation.duration_s: expected a number, got string"},
      {"nan_step", 10, "simulation.step_s: expected a finite number, got nan"},
      {"inf_inflation", 22, "field.inflation_m: expected a finite number, got inf"},
      {"negative_duration", 11, "simulation.duration_s: must be > 0 s, got -5"},
      {"duration_below_step", 11, "simulation.duration_s: must be >= step_s (0.005 s), got 0.001"},
      {"empty_waypoints", 17, "route.waypoints_m: must list at least one waypoint"},
      {"waypoint_three_coordinates", 17, "route.waypoints_m[0]: expected an array of 2 numbers, got 3 elements"},
      {"zero_width_obstacle", 22, "field.obstacles_m[0]: width and height (3rd and 4th of [x_min, y_min, width, "
                                  "height]) must be > 0 m, got 0 x 2"},
      {"negative_height_obstacle", 24, "field.obstacles_m[1]: width and height"},
      {"negative_safe_zone", 18, "route.safe_zone_radius_m: must be > 0 m, got -2"},
      {"missing_source", 0, "source: required key is missing"},
      {"missing_route", 0, "route: required key is missing"},
      {"unknown_controller", 7, "controllers[0]: expected one of \"PD\", \"SMC\", \"BSC\", got \"PID\""},
      {"duplicate_controller", 7, "controllers[1]: listed twice"},
      {"bad_kind", 4, "kind: expected one of \"hover_monte_carlo\", \"initial_condition_grid\", \"waypoint\", got \"orbit\""},
      {"failed_rotor_zero", 6, "failed_rotor: must be in [1, 12], got 0"},
      {"bad_name", 2, "name: must be non-empty letters, digits, '_', '-' or '.', got \"my field/1\""},
      {"zero_asmp_horizon", 17, "planner.asmp_horizon_s: must be > 0 s (or \"minimal_certified\"), got 0"},
      {"rrt_star_without_table", 16, "route.plan_with_rrt_star: needs an [rrt_star] table"},
      {"start_below_ground", 14, "start.position_m[2]: must be > 0 m (altitude, z up), got -1"},
      {"metrics_window_reversed", 12, "simulation.metrics_window_s: must be [start, end] with 0 <= start < end s"},
      {"pre_failure_tilt_90", 24, "pre_failure.tilt_limit_deg: must be in (0, 90) deg, got 90"},
      {"pre_failure_no_goal", 0, "pre_failure.goal_m: required key is missing"},
      {"pre_failure_below_step", 22, "pre_failure.duration_s: must be >= simulation.step_s (0.005 s), got 0.001"},
      {"pre_failure_unknown_key", 24, "pre_failure.failure_time_s: unknown key (allowed: duration_s, goal_m"},
      {"pre_failure_negative_gain", 24, "pre_failure.velocity_gain_rad_s_per_m: must be >= 0 rad s/m, got -0.1"},
      {"predictive_blocks_above_horizon", 24,
       "governor_comparison.predictive: blocks: expected in [1, min(horizon_steps, 16)], got 6"},
  };
  REQUIRE(std::size(cases) >= 12);
  for (const Case& c : cases) {
    const std::string path = test_file(std::string("bad_scenarios/") + c.file + ".toml");
    const std::string msg = load_error(path);
    INFO(c.file << ": " << msg);
    REQUIRE_FALSE(msg.empty());
    if (c.line > 0) {
      CHECK(msg.rfind(path + ":" + std::to_string(c.line) + ":", 0) == 0);  // starts with file:line:
    } else {
      CHECK(msg.rfind(path + ":", 0) == 0);
    }
    CHECK_THAT(msg, Catch::Contains(c.what));
  }
}

TEST_CASE("Scenario files: unreadable file, absolute airframe path, parse from text", "[scenario][file]") {
  CHECK_THAT(load_error("/nonexistent/field.toml"), Catch::Contains("/nonexistent/field.toml: cannot open"));
  // Never read: a device (it would never end), a directory.
  CHECK_THAT(load_error("/dev/zero"), Catch::Contains("/dev/zero: not a regular file"));
  CHECK_THAT(load_error(FTMR_DATA_DIR), Catch::Contains("not a regular file"));
  const std::string text = R"(
name = "inline"
source = "test"
kind = "waypoint"
airframe = "/abs/quad.toml"
failed_rotor = 1
controllers = ["BSC"]
[simulation]
step_s = 0.01
duration_s = 1
[start]
position_m = [1, 2, 5]
attitude_deg = [10, 0, 90]
[route]
waypoints_m = [[3, 4]]
safe_zone_radius_m = 1
switching_radius_m = 1
)";
  const ScenarioSpec s = parse_scenario(text, "/some/dir/inline.toml");
  CHECK(s.airframe == "/abs/quad.toml");
  CHECK(s.loop.failed_rotor == 0);
  CHECK(s.controllers == std::vector<VirtualControl>{VirtualControl::kBSC});
  CHECK(s.x0(kX) == 1.0);
  CHECK(s.x0(kZ) == 5.0);
  CHECK(s.x0(kPhi) == 10 * kDeg);
  CHECK(s.x0(kPsi) == 90 * kDeg);
  CHECK(s.paper == PaperFigures::kNone);
  CHECK(s.loop.duration == 1.0);  // integers are numbers
  CHECK_THROWS_AS(parse_scenario(text + "extra = 1\n", "x.toml"), ScenarioFileError);
  // No model_step_s: the predictive governor predicts at the simulator's step (10 ms here), not
  // at PredictiveGovernorOptions' 5 ms default; a step that does not divide its period is refused.
  const std::string gov = "[governor_comparison]\nruns = 1\n[governor_comparison.governor]\nvariant = \"predictive\"\n";
  CHECK(parse_scenario(text + gov, "g.toml").governor_comparison->governor.predictive.model_step == 0.01);
  std::string odd = text;
  odd.replace(odd.find("step_s = 0.01"), 13, "step_s = 0.003");
  try {
    (void)parse_scenario(odd + gov, "g.toml");
    FAIL("step 3 ms with a predictive governor of period 0.1 s was accepted");
  } catch (const ScenarioFileError& e) {
    CHECK_THAT(e.what(), Catch::Contains("governor_comparison.predictive.model_step_s") && Catch::Contains("0.003"));
  }
}

TEST_CASE("Scenario files: obstacles and waypoints are limited at the door, at and past the bound",
          "[scenario][file][limits]") {
  // Limits of docs/limits.md: kMaxObstacles obstacles, kMaxWaypoints waypoints.
  const std::string head = R"(
name = "limits"
source = "test"
kind = "waypoint"
airframe = "/abs/quad.toml"
failed_rotor = 1
controllers = ["BSC"]
[simulation]
step_s = 0.01
duration_s = 1
[start]
position_m = [0, 0, 5]
attitude_deg = [0, 0, 0]
)";
  auto route = [](size_t n) {
    std::string w = "[route]\nwaypoints_m = [";
    for (size_t i = 0; i < n; ++i) w += (i ? ", [" : "[") + std::to_string(i + 1) + ", 0]";
    return w + "]\nsafe_zone_radius_m = 1\nswitching_radius_m = 1\n";
  };
  auto field = [](size_t n) {
    std::string f = "[field]\nobstacles_m = [";
    for (size_t i = 0; i < n; ++i) f += (i ? ", [" : "[") + std::to_string(100 + 3 * i) + ", 50, 1, 1]";
    return f + "]\n";
  };
  CHECK(parse_scenario(head + route(1) + field(kMaxObstacles), "f.toml").waypoint.field.obstacles.size() ==
        kMaxObstacles);
  try {
    (void)parse_scenario(head + route(1) + field(kMaxObstacles + 1), "f.toml");
    FAIL("1001 obstacles were accepted");
  } catch (const ScenarioFileError& e) {
    CHECK_THAT(e.what(), Catch::Contains("field.obstacles_m") && Catch::Contains("at most 1000 obstacles") &&
                             Catch::Contains("got 1001"));
  }
  CHECK(parse_scenario(head + route(kMaxWaypoints), "w.toml").planner.num_waypoints == kMaxWaypoints);
  CHECK_THROWS_WITH(parse_scenario(head + route(kMaxWaypoints + 1), "w.toml"),
                    Catch::Contains("route.waypoints_m") && Catch::Contains("at most 32 waypoints"));
}

TEST_CASE("A user's obstacle field: straight through is reported as a collision, RRT* flies around",
          "[scenario][file][III]") {
  // tests/scenario/data/single_obstacle.toml: one 4 m x 4 m block [8, 12] x [-2, 2] on the
  // straight line from (0, 0) to the goal (20, 0).
  ScenarioSpec spec = load_scenario_file(test_file("data/single_obstacle.toml"));
  const Airframe airframe = load_airframe(spec.airframe);
  const ScenarioReport straight = run_scenario(spec, airframe);
  REQUIRE(straight.route);
  CHECK(straight.route->min_clearance_m == std::optional<double>(0.0));  // the route crosses it
  REQUIRE(straight.waypoint);
  const WaypointSide& s = straight.waypoint->controllers.at(0).planner;
  CHECK(s.collided);
  CHECK(s.collision_obstacle == 0);
  REQUIRE(s.collision_time_s);
  CHECK(straight.status == ScenarioStatus::kPartial);  // the report says so
  CHECK_THAT(straight.message, Catch::Contains("collided"));

  spec.waypoint.plan_route = true;
  const ScenarioReport around = run_scenario(spec, airframe);
  REQUIRE(around.route->rrt);
  CHECK(around.route->rrt->status == PathStatus::kSolved);
  CHECK(*around.route->min_clearance_m >= spec.waypoint.rrt_star->inflation - 1e-9);
  const WaypointSide& a = around.waypoint->controllers.at(0).planner;
  INFO("min clearance " << a.min_clearance_m);
  CHECK_FALSE(a.collided);
  CHECK(a.min_clearance_m > spec.waypoint.field.inflation);
  REQUIRE(a.arrival_time_s);
  CHECK(a.inside_at_end);
  CHECK(around.status == ScenarioStatus::kOk);
}

TEST_CASE("Scenario parser: every line prefix and byte flip of the shipped and bad files is a spec or a "
          "ScenarioFileError", "[scenario][file]") {
  // A deterministic stand-in for fuzzing: truncations at each line end and single-byte changes
  // of every file the loader sees in the repository. Any other exception, or a spec that does
  // not validate, is a bug.
  std::vector<std::string> files;
  for (const char* n : {"I", "I-2", "II", "III"}) files.push_back(data(std::string("scenarios/") + n + ".toml"));
  files.push_back(test_file("data/single_obstacle.toml"));
  for (const auto& e : std::filesystem::directory_iterator(test_file("bad_scenarios"))) files.push_back(e.path().string());
  REQUIRE(files.size() >= 30);
  long inputs = 0, accepted = 0;
  auto feed = [&](const std::string& text, const std::string& name) {
    ++inputs;
    try {
      const ScenarioSpec s = parse_scenario(text, name);
      std::string why;
      const bool valid = s.IsValid(&why);
      INFO(why);
      CHECK(valid);
      ++accepted;
    } catch (const ScenarioFileError&) {
      // rejected with a message: fine
    }
  };
  for (const std::string& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream buf;
    buf << in.rdbuf();
    const std::string text = buf.str();
    INFO(f);
    for (size_t pos = text.find('\n'); pos != std::string::npos; pos = text.find('\n', pos + 1))
      feed(text.substr(0, pos + 1), f);
    for (size_t i = 0; i < text.size(); i += 7) {
      for (char c : {'\0', '"', '[', '-', '9', 'x'}) {
        std::string t = text;
        t[i] = c;
        feed(t, f);
      }
    }
  }
  CHECK(inputs > 1000);
  CHECK(accepted > 0);
}
