// scenario/work.hpp: the work a scenario implies (hand counts of the shipped files) and the
// limit messages, checked before anything runs.
#include <catch2/catch.hpp>

#include <string>

#include "ftmr/scenario/scenario_file.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/scenario/scenario.hpp"
#include "ftmr/scenario/work.hpp"

using namespace ftmr;

namespace {
ScenarioSpec shipped(const char* name) { return load_scenario_file(std::string(FTMR_DATA_DIR) + "/scenarios/" + name + ".toml"); }
}  // namespace

TEST_CASE("estimate_work of the shipped scenarios (hand counts from the files)", "[scenario][work]") {
  // I: 100 runs x 3 laws x 2 (stand-alone, planner), 10 s / 1 ms = 1e4 steps each.
  const ScenarioWork i = estimate_work(shipped("I"));
  CHECK(i.steps_per_run == 1e4);
  CHECK(i.runs == 600);
  CHECK(i.total_steps == 6e6);
  // I-2: n = 80 deg / 1 deg + 1 = 81, 6561 cells x 3 laws x (4 phi_PE + stand-alone),
  // 15 s / 10 ms = 1500 steps.
  const ScenarioWork g = estimate_work(shipped("I-2"));
  CHECK(g.grid_side == 81);
  CHECK(g.grid_cells == 6561);
  CHECK(g.runs == 6561.0 * 3 * 5);
  CHECK(g.steps_per_run == 1500);
  // II-rest: 3 laws x 2, 120 s / 1 ms; II: 80 s after the failure / 1 ms.
  const ScenarioWork w = estimate_work(shipped("II-rest"));
  CHECK(w.runs == 6);
  CHECK(w.steps_per_run == 120000);
  CHECK(estimate_work(shipped("II")).steps_per_run == 80000);
  for (const char* n : {"I", "I-2", "II", "II-rest", "III"}) {
    INFO(n);
    CHECK(work_limit_violation(shipped(n), true).empty());
  }
}

TEST_CASE("estimate_work of the governor comparison and its horizon sweep counts the predictive model", "[scenario][work]") {
  ScenarioSpec s = shipped("III");
  s.compare_governor = true;
  // Comparison: 25 runs x 2 sides x 200 s / 5 ms = 4e4 steps, plus the predictive governor's model
  // samples: 200 s / 0.1 s = 2000 periods x (60 + 1) predictions x 1 s / 5 ms = 200 samples, x 25 runs.
  const ScenarioWork c = estimate_work(s);
  CHECK(c.runs == 50);
  CHECK(c.steps_per_run == 40000);
  CHECK(c.prediction_steps == Approx(2000.0 * 61 * 200 * 25));
  CHECK(c.total_steps == Approx(50 * 40000.0 + 2000.0 * 61 * 200 * 25));
  // Sweep of 3 horizons: 3 x 25 governor runs, each bounded by the largest horizon (2 s: 400 samples).
  s.governor_comparison->horizon_sweep_s = {0.5, 1.0, 2.0};
  const ScenarioWork w = estimate_work(s);
  CHECK(w.runs == 75);
  CHECK(w.prediction_steps == Approx(2000.0 * 61 * 400 * 25 * 3));
  // A sweep that would integrate too much is refused, naming the governor's share.
  s.governor_comparison->horizon_sweep_s = {40.0};
  s.governor_comparison->runs = 1000;
  const std::string m = work_limit_violation(s, false);
  CHECK_THAT(m, Catch::Contains("governor model samples"));
  CHECK_THAT(m, Catch::Contains("the limit is 1e+10 steps in one invocation"));
}

TEST_CASE("work limits name the setting, the value, the limit and the implied work", "[scenario][work]") {
  ScenarioSpec g = shipped("I-2");
  g.grid.step = 1e-9;  // rad: 1.396 / 1e-9 + 1 = 1.4e9 per side, 1.9e18 cells
  const std::string m = work_limit_violation(g, false);
  CHECK(m.find("grid.step 1e-09 rad") != std::string::npos);
  CHECK(m.find("cells; the limit is 1e+06") != std::string::npos);
  WorkKeyNames flags;
  flags.grid_step = "--grid-step";
  flags.grid_in_degrees = true;
  const std::string f = work_limit_violation(g, false, {}, flags);
  CHECK(f.find("--grid-step 5.72958e-08 deg") != std::string::npos);  // 1e-9 rad in degrees

  ScenarioSpec ii = shipped("II-rest");
  ii.loop.dt = 1e-7;  // 120 s / 1e-7 s = 1.2e9 steps per run > 1e8
  CHECK(work_limit_violation(ii, false).find("gives 1.2e+09 steps per run; the limit is 1e+08") != std::string::npos);
  ii.loop.dt = 1e-5;  // 1.2e7 steps: inside the run limit, but > 2e7? no: 1.2e7 < 2e7, passes
  CHECK(work_limit_violation(ii, true).empty());
  ii.loop.dt = 5e-6;  // 2.4e7 steps: over the recording limit only
  CHECK(work_limit_violation(ii, false).empty());
  CHECK(work_limit_violation(ii, true).find("to record in memory") != std::string::npos);

  ScenarioSpec i = shipped("I");
  i.monte_carlo.runs = 1000000;  // 6e6 runs x 1e4 steps = 6e10 steps > 1e10
  CHECK(work_limit_violation(i, false).find("x 6e+06 runs = 6e+10 steps; the limit is 1e+10") != std::string::npos);
  i.monte_carlo.runs = 2000000;
  CHECK(work_limit_violation(i, false).find("monte_carlo.runs 2000000: the limit is 1e+06 runs") != std::string::npos);

  ScenarioSpec bad = shipped("I");
  bad.loop.dt = 0;  // not finite work: refused, never a division by zero
  CHECK_FALSE(work_limit_violation(bad, false).empty());

  std::string why;
  WorkLimits l;
  CHECK(l.IsValid(&why));
  l.max_total_steps = 1;
  CHECK_FALSE(l.IsValid(&why));
  CHECK(why.find("max_total_steps") != std::string::npos);
}

TEST_CASE("work limits of a shard count its own cases, a merge flies nothing but holds every case", "[scenario][work]") {
  // Cases of shard K/N among n: #{i < n : i % N == K} = ceil((n - K) / N). Hand counts for n = 7,
  // N = 3: {0, 3, 6}, {1, 4}, {2, 5}.
  ScenarioSpec i = shipped("I");
  i.monte_carlo.runs = 7;
  for (int k = 0; k < 3; ++k) {
    const ScenarioWork w = estimate_work(i, WorkShare{k, 3, false});
    CHECK(w.sweep_cases == 7);
    CHECK(w.share_cases == (k == 0 ? 3 : 2));
    CHECK(w.runs == w.share_cases * 3 * 2);  // x 3 laws x (stand-alone, planner)
  }
  CHECK(estimate_work(i, WorkShare{7, 8, false}).share_cases == 0);  // a shard past the last case
  // 1e6 runs x 6 x 1e4 steps = 6e10 > 1e10 in one invocation; shard 0/8 flies 125000 runs:
  // 125000 x 6 x 1e4 = 7.5e9 steps, inside. A merge flies none.
  i.monte_carlo.runs = 1000000;
  const std::string whole = work_limit_violation(i, false);
  CHECK_THAT(whole, Catch::Contains("x 6e+06 runs = 6e+10 steps; the limit is 1e+10"));
  CHECK(work_limit_violation(i, false, {}, {}, WorkShare{0, 8, false}).empty());
  CHECK(estimate_work(i, WorkShare{0, 8, false}).total_steps == 125000.0 * 6 * 1e4);
  // Shard 0/2: 500000 runs x 6 x 1e4 = 3e10 steps, refused naming the shard's cases.
  CHECK_THAT(work_limit_violation(i, false, {}, {}, WorkShare{0, 2, false}),
             Catch::Contains("x 3e+06 runs (500000 cases in shard 0/2) = 3e+10 steps"));
  CHECK(work_limit_violation(i, false, {}, {}, WorkShare{0, 1, true}).empty());
  CHECK(estimate_work(i, WorkShare{0, 1, true}).total_steps == 0);
  // The runs limit (1e6) counts the shard's runs; a merge holds all of them.
  i.monte_carlo.runs = 1500000;
  i.loop.duration = 0.5;  // 500 steps: 750000 x 6 x 500 = 2.25e9 steps per shard of 2
  CHECK_THAT(work_limit_violation(i, false), Catch::Contains("monte_carlo.runs 1500000: the limit is 1e+06 runs"));
  CHECK(work_limit_violation(i, false, {}, {}, WorkShare{1, 2, false}).empty());
  CHECK_THAT(work_limit_violation(i, false, {}, {}, WorkShare{0, 1, true}),
             Catch::Contains("the limit is 1e+06 runs in a merge"));

  // I-2 with n = 2000 values per axis (step = span / 1999): 4e6 cells > 1e6; shard K/4 holds
  // ceil((4e6 - K) / 4) = 1e6 cells, at the limit.
  ScenarioSpec g = shipped("I-2");
  g.controllers = {VirtualControl::kPD};
  g.loop.duration = 0.1;  // 10 steps at 10 ms
  g.grid.step = (g.grid.hi - g.grid.lo) / 1999;
  REQUIRE(estimate_work(g).grid_cells == 4e6);
  CHECK_THAT(work_limit_violation(g, false), Catch::Contains("= 4e+06 cells; the limit is 1e+06 cells"));
  for (int k : {0, 3}) {
    INFO(k);
    CHECK(estimate_work(g, WorkShare{k, 4, false}).share_cases == 1e6);
    CHECK(work_limit_violation(g, false, {}, {}, WorkShare{k, 4, false}).empty());
  }
  CHECK_THAT(work_limit_violation(g, false, {}, {}, WorkShare{0, 3, false}),
             Catch::Contains("cells (1.33333e+06 cases in shard 0/3); the limit is 1e+06 cells"));

  // III --compare-governor: case k = run k of both sides; shard 1/2 of 25 runs flies 12 of them,
  // with the predictive governor's model samples of 12 governor runs (hand count above).
  ScenarioSpec c = shipped("III");
  c.compare_governor = true;
  const ScenarioWork w = estimate_work(c, WorkShare{1, 2, false});
  CHECK(w.share_cases == 12);
  CHECK(w.runs == 24);
  CHECK(w.prediction_steps == Approx(2000.0 * 61 * 200 * 12));
}

TEST_CASE("a scenario whose every run the simulator rejects reports no_result, never ok", "[scenario][status]") {
  ScenarioSpec s = shipped("II-rest");  // no pre-failure flight: the failed runs start at x0
  s.controllers = {VirtualControl::kPD};
  s.loop.duration = 0.05;
  // A roll rate of 1e200 rad/s: omega x I omega overflows to inf in the first step, so the
  // simulator refuses every run at t = 0 (ClosedLoopStatus::kSimulatorRejected).
  s.x0(kP) = 1e200;
  const Airframe a = load_airframe(s.airframe);
  const ScenarioReport r = run_scenario(s, a);
  REQUIRE(r.waypoint);
  CHECK(r.waypoint->controllers.at(0).planner.figures.status == ClosedLoopStatus::kSimulatorRejected);
  CHECK(r.status == ScenarioStatus::kNoResult);
  CHECK(r.message.find("no result: 2 of 2 runs were rejected by the simulator") == 0);
  CHECK(std::string(to_string(r.status)) == "no_result");
  // With the pre-failure flight (II) the same start cannot even fly healthy: a run-time error
  // naming the key, not a report.
  ScenarioSpec p = shipped("II");
  p.controllers = {VirtualControl::kPD};
  p.loop.duration = 0.05;
  p.x0(kP) = 1e200;
  CHECK_THROWS_WITH(run_scenario(p, a), Catch::Contains("ScenarioSpec.waypoint.pre_failure: the healthy flight"));
}
