// End-to-end tests of the simulate-scenario CLI (apps/simulate-scenario.cpp): runs the built
// executable on the shipped scenario files (data/scenarios/*.toml) and on a user's file
// (tests/scenario/data/single_obstacle.toml), parses its JSON (nlohmann) and checks the figures
// against the paper's claims (Nam et al. Section 5); bad input (flags, scenario files) must exit
// with 2, name the flag / file:line: key, and leave no output file.
#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "run_process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using ftmr::test::slurp;

fs::path scratch(const std::string& name) { return ftmr::test::scratch_dir("sim", name); }

using ftmr::test::concat;
using ftmr::test::joined;
using ftmr::test::words;
using Run = ftmr::test::RunResult;
using Args = std::vector<std::string>;

/// Runs the CLI with the argument vector `args` (no shell).
Run run(const Args& args) { return ftmr::test::run_process(FTMR_SIMULATE_SCENARIO_EXE, args); }


/// Runs with --json and parses stdout as one JSON object (exit 0 required).
json run_json(const Args& args) {
  const Run r = run(concat({args, {"--json"}}));
  INFO(joined(args) << "\n" << r.err);
  REQUIRE(r.code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j.is_object());
  return j;
}

std::string user_field() { return std::string(FTMR_TEST_DIR) + "/../scenario/data/single_obstacle.toml"; }

bool empty_dir(const fs::path& dir) { return !fs::exists(dir) || fs::directory_iterator(dir) == fs::directory_iterator(); }

/// No null anywhere in `j` (every figure finite).
bool has_null(const json& j) {
  if (j.is_null()) return true;
  if (j.is_structured())
    for (const auto& v : j)
      if (has_null(v)) return true;
  return false;
}

}  // namespace

TEST_CASE("simulate-scenario II: the planner reaches the safe zone (PD), stand-alone does not", "[apps][simulate-scenario]") {
  const fs::path out = scratch("ii");
  const json j = run_json(concat({words("--scenario II --controller PD --duration 45"), {"--out", out.string()}}));
  CHECK(j.at("scenario") == "II");
  CHECK(j.at("settings").at("duration_s") == 45.0);             // flag overrides the file's 120 s
  CHECK(j.at("settings").at("safe_zone_radius_m") == 2.0);      // the file's value
  CHECK(j.at("settings").at("asmp_horizon") == "minimal_certified");
  CHECK(j.at("settings").at("asmp_horizon_s").is_null());
  const json& pd = j.at("controllers").at("PD");
  CHECK(pd.at("planner").at("inside_at_end") == true);
  CHECK(pd.at("planner").at("arrival_time_s").get<double>() < 45.0);
  // Table 3, scenario II, paired with the tracking RMSE over the stated window (published.hpp).
  CHECK(pd.at("planner").at("paper_table3").at("rmse_deg") == 0.8243);
  CHECK(pd.at("planner").at("paper_table3").at("metric") == "rmse_tracking");
  CHECK(pd.at("planner").at("paper_table3").at("ftmr_deg") == pd.at("planner").at("rmse_attitude_deg"));
  CHECK(pd.at("planner").at("paper_table3").at("window_s") == json::array({0.0, 45.0}));
  CHECK(j.at("settings").at("metrics_window_s") == json::array({0.0, 45.0}));
  // The failed run starts at the end of the healthy pre-failure flight (A10).
  CHECK(j.at("settings").at("pre_failure").at("failure_time_s") == 5.0);
  CHECK(j.at("pre_failure").at("status") == "completed");
  CHECK(j.at("pre_failure").at("state_at_failure").at("attitude_deg").at(1).get<double>() > 9.0);
  CHECK(pd.at("standalone").at("inside_at_end") == false);
  CHECK(pd.at("standalone").at("null_reasons").at("arrival_time_s") == "never within the safe zone");
  CHECK_FALSE(j.at("controllers").contains("SMC"));
  for (const char* f : {"scenario_II_summary.json", "scenario_II_PD_planner.csv", "scenario_II_PD_standalone.csv"})
    CHECK(fs::exists(out / f));
  CHECK(json::parse(slurp(out / "scenario_II_summary.json")) == j);
}

TEST_CASE("simulate-scenario III: authors' waypoints and an RRT* route, PD, no collision", "[apps][simulate-scenario]") {
  // Table 4: 0 % collisions with the proposed planner.
  const json a = run_json(words("--scenario III --controller PD --duration 110"));
  CHECK(a.at("route").at("source") == "file");
  CHECK(a.at("settings").at("obstacles") == 10);
  const json& pa = a.at("controllers").at("PD").at("planner");
  CHECK(pa.at("collided") == false);
  CHECK(pa.at("inside_at_end") == true);
  CHECK(pa.at("min_clearance_m").get<double>() > 0.2);

  const json b = run_json(words("--scenario III --controller PD --waypoints rrtstar --rrt-seed 1 --duration 130"));
  CHECK(b.at("route").at("source") == "rrtstar");
  CHECK(b.at("route").at("rrt_status") == "solved");
  CHECK(b.at("route").at("rrt_seed") == 1);
  CHECK(b.at("route").at("min_clearance_m").get<double>() >= 2.0 - 1e-9);  // planning inflation
  const json& pb = b.at("controllers").at("PD").at("planner");
  CHECK(pb.at("collided") == false);
  CHECK(pb.at("inside_at_end") == true);
}

TEST_CASE("simulate-scenario III --compare-governor: Table 4 as JSON with finite figures", "[apps][simulate-scenario]") {
  const json j = run_json(words("--scenario III --compare-governor --governor one_step --runs 2 --noise-seed 3 --duration 20"));
  CHECK_FALSE(has_null(j.at("comparison")));
  CHECK(j.at("settings").at("runs") == 2);
  CHECK(j.at("settings").at("noise_seed") == 3);
  CHECK(j.at("settings").at("controller") == "PD");
  // 20 s at 5 ms: the governor solves every 10 ms: 2001 calls per run.
  CHECK(j.at("comparison").at("governor").at("compute_calls") == 4002);
  CHECK(j.at("comparison").at("planner").at("runs") == 2);
  CHECK(j.at("comparison").at("governor").at("paper_table4").at("collision_rate_percent") == 75.0);
  CHECK(j.at("comparison").at("planner").at("paper_table4").at("mean_s") == 2.6141e-6);
}

/// True if `key` is a member name anywhere in `j`.
bool has_key(const json& j, const std::string& key) {
  if (j.is_object() && j.contains(key)) return true;
  if (j.is_structured())
    for (const auto& v : j)
      if (has_key(v, key)) return true;
  return false;
}

TEST_CASE("simulate-scenario III --compare-governor: the predictive governor, same seed byte-identical JSON, timing in --timings", "[apps][simulate-scenario]") {
  // The shipped III default (data/scenarios/III.toml: variant predictive, period 0.1 s).
  const Args args = words("--scenario III --compare-governor --runs 1 --noise-seed 2 --duration 4");
  const fs::path dir = scratch("iii_timings");
  const Run a = run(concat({args, {"--json", "--timings", (dir / "a.json").string()}}));
  INFO(a.err);
  REQUIRE(a.code == 0);
  const json j = json::parse(a.out);
  CHECK(j.at("settings").at("governor_variant") == "predictive");
  CHECK(j.at("settings").at("governor_period_s") == 0.1);
  // 4 s at 5 ms: the planner is called at every sample (801), the governor every 0.1 s (41).
  CHECK(j.at("comparison").at("planner").at("compute_calls") == 801);
  CHECK(j.at("comparison").at("governor").at("compute_calls") == 41);
  // No measured figure in the result: the same flags print the same bytes (times: stderr, --timings).
  for (const char* k : {"timing", "compute_mean_s", "compute_worst_s", "compute_max_s"}) {
    INFO(k);
    CHECK_FALSE(has_key(j, k));
  }
  const Run b = run(concat({args, {"--json"}}));
  REQUIRE(b.code == 0);
  CHECK(b.out == a.out);
  // Table 4's computation per period is in the --timings file (and on stderr).
  CHECK(a.err.find("Table 4 computation") != std::string::npos);
  const json t = json::parse(ftmr::test::slurp(dir / "a.json")).at("computation").at("comparison");
  CHECK(t.at("planner").at("timed_runs") == 1);
  CHECK(t.at("planner").at("timed_calls") == 801);   // every call of the run timed
  CHECK(t.at("governor").at("timed_calls") == 41);
  CHECK(t.at("governor").at("compute_mean_s").get<double>() > 0);
  CHECK(t.at("governor").at("compute_worst_s").get<double>() >= t.at("governor").at("compute_mean_s").get<double>());
  CHECK(t.at("governor").at("paper_table4").at("mean_s") == 4.068e-3);  // Table 4, governor row
  // The ratio is the quotient of the two means it is printed with.
  CHECK(t.at("governor_to_planner_per_period").get<double>() ==
        Approx(t.at("governor_mean_per_period_s").get<double>() / t.at("planner_mean_per_period_s").get<double>()));
}

TEST_CASE("simulate-scenario III --governor-horizon-sweep: JSON per horizon, SVG, bad horizons refused", "[apps][simulate-scenario]") {
  const fs::path out = scratch("sweep");
  const json j = run_json(concat({words("--scenario III --governor-horizon-sweep 0.2,0.5 --runs 1 --duration 3"),
                                  {"--out", out.string()}}));
  const json& pts = j.at("horizon_sweep");
  REQUIRE(pts.size() == 2);
  CHECK(pts[0].at("horizon_steps") == 2);  // 0.2 s / 0.1 s period
  CHECK(pts[1].at("horizon_steps") == 5);
  for (const json& p : pts) {
    CHECK(p.at("runs") == 1);
    CHECK(p.at("compute_calls") == 31);  // 3 s at 0.1 s: samples 0, 0.1, ..., 3.0
  }
  CHECK(fs::exists(out / "scenario_III_governor_horizon_sweep.json"));
  if (fs::exists(out / "scenario_III_governor_horizon_sweep.svg"))
    CHECK(slurp(out / "scenario_III_governor_horizon_sweep.svg").find("<svg") != std::string::npos);
  // 0.25 s is not a whole number of 0.1 s periods: exit 2, flag named.
  const Run r = run(words("--scenario III --governor-horizon-sweep 0.25 --runs 1 --duration 1"));
  CHECK(r.code == 2);
  CHECK(r.err.find("--governor-horizon-sweep: expected whole multiples") != std::string::npos);
}

TEST_CASE("simulate-scenario I and I-2: short runs pair the published figures", "[apps][simulate-scenario]") {
  const json i = run_json(words("--scenario I --runs 3 --seed 1 --controller BSC --duration 2 --window-end 2"));
  CHECK(i.at("settings").at("runs") == 3);
  CHECK(i.at("settings").at("rmse_window_s") == json::array({0.0, 2.0}));
  const json& bsc = i.at("controllers").at("BSC");
  CHECK(bsc.at("standalone").at("rmse_deg").at("n") == 3);
  // Table 3 scenario I pairs the error to the target state (phi_PE / level) over the window.
  CHECK(bsc.at("standalone").at("paper_table3").at("rmse_deg") == 6.3579);
  CHECK(bsc.at("planner").at("paper_table3").at("rmse_deg") == 5.7648);
  CHECK(bsc.at("planner").at("paper_table3").at("metric") == "rmse_to_target");
  CHECK(bsc.at("planner").at("paper_table3").at("ftmr_deg") == bsc.at("planner").at("rmse_target_deg").at("mean"));
  CHECK(bsc.at("planner").at("paper_table3").at("window_s") == json::array({0.0, 2.0}));
  CHECK(bsc.at("planner").at("rmse_target_deg").at("mean") != bsc.at("planner").at("rmse_deg").at("mean"));
  const json g = run_json(words("--scenario I-2 --grid-step 40 --controller PD --duration 2 --upstream /nonexistent.json"));
  CHECK(g.at("settings").at("cells_per_axis") == 3);
  CHECK(g.at("controllers").at("PD").at("authors_81x81").at("planner_att_err_deg") == 20.8);
  CHECK(g.at("upstream").at("status") == "file_missing");
}

TEST_CASE("simulate-scenario --scenario-file: a user's obstacle field", "[apps][simulate-scenario]") {
  // One block on the straight line start -> goal: the report states the collision honestly ...
  const json s = run_json({"--scenario-file", user_field()});
  CHECK(s.at("scenario") == "single_obstacle");
  CHECK(s.at("status") == "partial");
  const json& ps = s.at("controllers").at("PD").at("planner");
  CHECK(ps.at("collided") == true);
  CHECK(ps.at("collision_obstacle") == 0);
  CHECK(ps.at("collision_time_s").is_number());
  CHECK_FALSE(ps.contains("paper_table3"));  // published = "none"
  // ... and RRT* (the file's [rrt_star] table) flies around it.
  const json r = run_json({"--scenario-file", user_field(), "--waypoints", "rrtstar"});
  CHECK(r.at("status") == "ok");
  const json& pr = r.at("controllers").at("PD").at("planner");
  CHECK(pr.at("collided") == false);
  CHECK(pr.at("inside_at_end") == true);
  // Flags override the file's values.
  const json d = run_json(concat({{"--scenario-file", user_field()}, words("--duration 5 --inflation 0.5")}));
  CHECK(d.at("settings").at("duration_s") == 5.0);
  CHECK(d.at("settings").at("obstacle_inflation_m") == 0.5);
}

TEST_CASE("simulate-scenario: bad flags exit 2, name the flag, leave no output", "[apps][simulate-scenario]") {
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"--scenario IV", "error: --scenario: expected I, I-2, II, II-rest, III, III-tune-a or III-tune-b"},
      {"--window-start -1", "error: --window-start: expected >= 0 s"},
      {"--scenario II --window-start 90", "error: --window-start: expected < the window end 80 s"},
      {"--scenario II --window-end 0", "error: --window-end: expected > the window start 0 s"},
      {"--controller XYZ", "error: --controller: expected PD, SMC, BSC or all, got 'XYZ'"},
      {"--runs 0", "error: --runs: expected >= 1, got 0"},
      {"--scenario I-2 --grid-step 0", "error: --grid-step: expected > 0 (deg)"},
      {"--airframe /nonexistent/airframe.toml", "error: --airframe: /nonexistent/airframe.toml"},
      {"--scenario III --waypoints foo", "error: --waypoints: expected file (or authors), or rrtstar, got 'foo'"},
      {"--scenario II --waypoints rrtstar", "error: --waypoints: expected file for scenario II"},
      {"--scenario III --compare-governor --governor-set foo", "error: --governor-set: expected exact or code"},
      {"--scenario III --compare-governor --governor-model swap", "error: --governor-model: expected corrected or authors_swap, got 'swap'"},
      {"--scenario II --governor-model authors_swap", "error: --governor-model: expected a scenario with a [governor_comparison] table (III)"},
      {"--scenario III --compare-governor --governor foo", "error: --governor: expected one_step or predictive"},
      {"--scenario III --compare-governor --governor-horizon-steps 0", "error: --governor-horizon-steps: expected in [1, 400]"},
      {"--scenario II --compare-governor", "error: --compare-governor: expected a scenario with a [governor_comparison]"},
      {"--scenario II --dt 0", "error: --dt: expected > 0 s"},
      // The predictive governor predicts at the simulator's step: 0.1 s / 3 ms is not whole.
      {"--scenario III --compare-governor --dt 0.003",
       "error: --dt: expected a divisor of the predictive governor's period 0.1 s"},
      {"--scenario II --psmp-fixed-amplitude -1", "error: --psmp-fixed-amplitude: expected 0 <= a < 90 deg"},
      {"--scenario II --psmp-frequency-factor 3", "error: --psmp-frequency-factor: expected 0.5 <= factor <= 2"},
      {"--scenario II --bsc-c1 0", "error: --bsc-c1: expected > 0 (1/s)"},
      {"--scenario II --asmp-horizon -1", "error: --asmp-horizon: expected a horizon > 0 s"},
      {"--scenario II --heading-tol -1", "error: --heading-tol: expected 0 <= tolerance < 180"},
      {"--scenario II --threads 0", "error: --threads: expected 1..256, got 0"},
      // Resource bounds (docs/limits.md, include/ftmr/scenario/work.hpp), refused before
      // anything runs; the figures are hand counts (II-rest: 120 s): 120 s / 1e-9 s = 1.2e11 steps per run.
      {"--scenario II --threads 100000", "error: --threads: expected 1..256, got 100000"},
      {"--scenario II-rest --dt 1e-9", "error: loop.duration 120 s at --dt 1e-09 s gives 1.2e+11 steps per run; the limit is 1e+08"},
      {"--scenario II-rest --dt 1e-7", "error: loop.duration 120 s at --dt 1e-07 s gives 1.2e+09 steps per run"},
      // 120 s / 5e-6 s = 2.4e7 steps to record (--out) > 2e7.
      {"--scenario II-rest --dt 5e-6", "to record in memory (--out); the limit for a recorded run is 2e+07 steps"},
      {"--scenario II --duration 1e9", "error: --duration 1e+09 s at loop.dt 0.001 s gives 1e+12 steps per run"},
      // 80 deg / 1e-9 deg + 1 = 8e10 per side, 6.4e21 cells.
      {"--scenario I-2 --grid-step 1e-9", "error: --grid-step 1e-09 deg over grid.lo / grid.hi [-40, 40] deg gives 8e+10 x 8e+10 = 6.4e+21 cells; the limit is 1e+06 cells"},
      // 1e6 runs x 3 laws x 2 x 1e4 steps = 6e10 steps > 1e10.
      {"--scenario I --runs 1000000", "x 6e+06 runs = 6e+10 steps; the limit is 1e+10 steps"},
      {"--scenario III --waypoints rrtstar --rrt-iterations 2000000", "error: --rrt-iterations 2000000: the limit is 1000000"},
      // A value the library refuses for this vehicle is reported with the flag as typed, not the
      // library's option name (PlannerOptions.phi_pe in rad): the paper's quadrotor has its PE
      // range below 89 deg (docs/papers.md, the phi_PE range of Remark 4).
      {"--scenario II --phi-pe 89", "error: --phi-pe 89 deg: expected a feasible periodic equilibrium ("},
      // Seeds: digits that fit, never wrapped.
      {"--scenario I --seed -1", "--seed: expected a 64-bit seed: decimal digits, 0..18446744073709551615, got '-1'"},
      {"--scenario I --seed 18446744073709551616", "--seed: expected a 64-bit seed"},
      {"--scenario I --seed 1e3", "--seed: expected a 64-bit seed"},
      {"--scenario III --waypoints rrtstar --rrt-seed 4294967296", "--rrt-seed: expected a 32-bit seed"},
      {"--scenario II --scenario-file x.toml", "error: --scenario-file: expected either --scenario or --scenario-file"},
      {"--scenario-file /nonexistent/field.toml", "error: --scenario-file: /nonexistent/field.toml: cannot open"},
      {"--scenario-file /dev/zero", "error: --scenario-file: /dev/zero: not a regular file"},
      {"--no-such-flag", "simulate-scenario: The following argument was not expected: --no-such-flag"},
  };
  for (const Case& c : cases) {
    const fs::path out = scratch("bad");
    const Run r = run(concat({words(c.args), {"--json", "--out", (out / "o").string()}}));
    INFO(c.args << ": " << r.err);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains(c.message));
    CHECK(r.out.empty());
    CHECK(empty_dir(out / "o"));
  }
}

TEST_CASE("simulate-scenario: a bad scenario file exits 2 naming file, line and key", "[apps][simulate-scenario]") {
  const std::string dir = std::string(FTMR_TEST_DIR) + "/../scenario/bad_scenarios/";
  struct Case {
    const char* file;
    const char* message;  ///< after "<dir><file>.toml:"
  };
  const Case cases[] = {
      {"zero_width_obstacle", "22: field.obstacles_m[0]: width and height"},
      {"empty_waypoints", "17: route.waypoints_m: must list at least one waypoint"},
      {"unknown_key_top", "8: colour: unknown key"},
      {"nan_step", "10: simulation.step_s: expected a finite number, got nan"},
  };
  for (const Case& c : cases) {
    const fs::path out = scratch("badfile");
    const std::string path = dir + c.file + ".toml";
    const Run r = run({"--scenario-file", path, "--json", "--out", (out / "o").string()});
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("error: --scenario-file: " + path + ":" + c.message));
    CHECK(r.out.empty());
    CHECK(empty_dir(out / "o"));
  }
}

TEST_CASE("simulate-scenario: the same seed gives byte-identical JSON with 1 and 2 threads", "[apps][simulate-scenario][determinism]") {
  // Results are written by run index (scenario/scenarios.cpp parallel_for): neither the thread
  // count nor a second invocation may change a byte.
  const Args mc = words("--scenario I --runs 6 --duration 1 --window-end 1 --seed 7 --json");
  const Run a = run(concat({mc, {"--threads", "1"}})), b = run(concat({mc, {"--threads", "2"}})),
            c = run(concat({mc, {"--threads", "2"}}));
  REQUIRE(a.code == 0);
  CHECK_FALSE(a.out.empty());
  CHECK(a.out == b.out);
  CHECK(b.out == c.out);
  const Args grid = words("--scenario I-2 --grid-step 20 --duration 1 --json");
  const Run g1 = run(concat({grid, {"--threads", "1"}})), g2 = run(concat({grid, {"--threads", "2"}}));
  REQUIRE(g1.code == 0);
  CHECK(g1.out == g2.out);
  // A different seed changes the draws (the test can fail).
  const Run d = run(concat({words("--scenario I --runs 6 --duration 1 --window-end 1 --seed 8 --json"), {"--threads", "2"}}));
  CHECK(d.out != a.out);
}

TEST_CASE("simulate-scenario: SIGINT leaves earlier outputs complete and no temporaries, and says so", "[apps][simulate-scenario][signals]") {
  const fs::path out = scratch("interrupt");
  const std::string dir = (out / "o").string();
  // A short run writes its files; a long run into the same --out is interrupted after 1 s,
  // before it writes anything (its files are written at the end, atomically).
  REQUIRE(run(words("--scenario I --runs 2 --duration 1 --window-end 1 --json --out " + dir)).code == 0);
  const std::string summary = slurp(out / "o" / "scenario_I_summary.json");
  REQUIRE_FALSE(summary.empty());
  ftmr::test::RunOptions o;
  o.signal_after_s = 1.0;
  o.signal = SIGINT;
  const Run r = ftmr::test::run_process(FTMR_SIMULATE_SCENARIO_EXE, words("--scenario I --runs 100 --json --out " + dir), o);
  CHECK(r.code == 128 + SIGINT);
  CHECK_THAT(r.err, Catch::Contains("interrupted by SIGINT"));
  CHECK(r.out.empty());
  CHECK(slurp(out / "o" / "scenario_I_summary.json") == summary);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(out / "o")) {
    ++entries;
    CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
  }
  // scenario_I_runs.csv, scenario_I_summary.json and the sweep's shard file scenario_shard_0_of_1.jsonl
  // (docs/sharding.md), nothing else
  CHECK(entries == 3);
  CHECK(fs::exists(out / "o" / "scenario_shard_0_of_1.jsonl"));
}
