// Tests of io/scenario_io.hpp: the flags that override a scenario file (degrees in, radians in the
// spec, BadInput naming the flag), the JSON of a report (null + reason, never NaN), thinned time
// series and the files written into --out.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/scenario_io.hpp"
#include "ftmr/scenario/scenario_file.hpp"

using namespace ftmr;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

ScenarioSpec shipped(const std::string& name) {
  return load_scenario_file(std::string(FTMR_DATA_DIR) + "/scenarios/" + name + ".toml");
}

std::string bad_input_message(const io::ScenarioOverrides& o, ScenarioSpec s) {
  try {
    io::apply_overrides(o, s);
  } catch (const io::BadInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("apply_overrides: flags replace the file's values, degrees become radians", "[io][scenario]") {
  ScenarioSpec s = shipped("III");
  io::ScenarioOverrides o;
  o.phi_pe_deg = 30.0;
  o.heading_tol_deg = 10.0;
  o.asmp_horizon = "1.5";
  o.duration = 20.0;
  o.inflation = 0.4;
  o.controller = "SMC";
  o.runs = 3;
  o.noise_sd = 0.02;
  o.governor_set = "code";
  o.governor = "one_step";
  o.governor_horizon_steps = 4;  // below the file's blocks (5): blocks follow
  o.governor_horizon_sweep = {0.2, 0.4};
  o.waypoints = "rrtstar";
  o.rrt_seed = 7;
  io::apply_overrides(o, s);
  CHECK(s.planner.phi_pe == 30.0 * kScenarioDeg);
  CHECK(s.planner.heading_tolerance == 10.0 * kScenarioDeg);
  CHECK(s.planner.asmp_horizon == std::optional<double>(1.5));
  CHECK(s.loop.duration == 20.0);
  CHECK(s.loop.dt == 5e-3);  // not given: the file's
  CHECK(s.waypoint.field.inflation == 0.4);
  CHECK(s.controllers == std::vector<VirtualControl>{VirtualControl::kSMC});
  CHECK(s.governor_comparison->law == VirtualControl::kSMC);  // one law given: the comparison flies it
  CHECK(s.governor_comparison->runs == 3);
  CHECK(s.governor_comparison->noise.sd == 0.02);
  CHECK(s.governor_comparison->governor.options.input_set == GovernorInputSet::kCodeBox);
  CHECK(s.governor_comparison->governor.variant == GovernorVariant::kOneStep);
  CHECK(s.governor_comparison->governor.predictive.horizon_steps == 4);
  CHECK(s.governor_comparison->governor.predictive.blocks == 4);
  CHECK(s.governor_comparison->horizon_sweep_s == std::vector<double>{0.2, 0.4});
  CHECK(s.compare_governor);  // the sweep is a governor mode
  CHECK(s.waypoint.plan_route);
  CHECK(s.waypoint.rrt_star->seed == 7);
  // "all" keeps the file's comparison law (Fig. 22: PD); "0" and "certified" select eq. (29).
  ScenarioSpec t = shipped("III");
  io::ScenarioOverrides all;
  all.controller = "all";
  all.asmp_horizon = "0";
  io::apply_overrides(all, t);
  CHECK(t.controllers.size() == 3);
  CHECK(t.governor_comparison->law == VirtualControl::kPD);
  CHECK_FALSE(t.planner.asmp_horizon);
  ScenarioSpec one = shipped("I");
  io::ScenarioOverrides r;
  r.runs = 7;
  r.replan = true;
  r.asmp_horizon = "certified";
  r.window_end = 4.0;
  io::apply_overrides(r, one);
  CHECK(one.monte_carlo.runs == 7);
  CHECK(one.attitude_replanning);
  CHECK_FALSE(one.planner.asmp_horizon);
  CHECK(one.loop.metrics_end == 4.0);
  ScenarioSpec grid = shipped("I-2");
  io::ScenarioOverrides g;
  g.grid_step_deg = 10.0;
  g.grid_range_deg = 20.0;
  io::apply_overrides(g, grid);
  CHECK(grid.grid.step == 10.0 * kScenarioDeg);
  CHECK(grid.grid.lo == -20.0 * kScenarioDeg);
  CHECK(grid.grid.hi == 20.0 * kScenarioDeg);
  CHECK(grid_count(grid.grid) == 5);
}

TEST_CASE("apply_overrides --setup: the named presets, applied before the other flags", "[io][scenario]") {
  // scenario/spec.hpp SetupPreset; values: docs/authors-code.md A1 (fixed 1 s ASMP, no eps_2
  // re-planning, phi_PE 40 deg, 15 s PE hold), A7 (the code's SMC surface + tanh).
  ScenarioSpec a = shipped("II");
  REQUIRE_FALSE(a.planner.asmp_horizon);  // the file: eq. (29)
  io::ScenarioOverrides o;
  o.setup = "authors";
  io::apply_overrides(o, a);
  CHECK(a.setup == std::optional<SetupPreset>(SetupPreset::kAuthors));
  CHECK(a.gains == GainPreset::kCode);
  CHECK(a.planner.asmp_horizon == std::optional<double>(1.0));
  CHECK_FALSE(a.attitude_replanning);
  CHECK(a.planner.phi_pe == Approx(40 * kScenarioDeg));
  CHECK(a.planner.hold_time == 15.0);
  // A1: the code's constant PSMP amplitude 0.02 rad at omega_p = 1.0004 psi_dot_PSMP; A8: BSC
  // with BscGains' 100/(s + 100) filter and c1 = 22.
  CHECK(a.planner.psmp_fixed_amplitude == 0.02);
  CHECK(a.loop.excess_threshold == 0.0);  // A3: any excess > 0 counts (the file: 1e-9 N)
  CHECK(a.planner.psmp_frequency_factor == 1.0004);
  CHECK(a.vehicle.amplitude == ValueSource::kGiven);
  CHECK(controller_options(a, VirtualControl::kBSC).bsc.filter_bandwidth == 100.0);
  CHECK(controller_options(a, VirtualControl::kBSC).bsc.c1_attitude == 22.0);
  CHECK(a.loop.metrics_end == 80.0);  // the window stays the file's
  CHECK(json::parse(io::scenario_json([&] {
          ScenarioReport r;
          r.spec = a;
          return r;
        }())).at("setup") == "authors");
  {
    // A flag after the preset wins: a typed amplitude rule drops the constant amplitude.
    ScenarioSpec b = shipped("II");
    io::ScenarioOverrides ob;
    ob.setup = "authors";
    ob.psmp_amplitude = "bound35";
    ob.psmp_frequency_factor = 1.0;
    io::apply_overrides(ob, b);
    CHECK(b.planner.psmp_fixed_amplitude == 0.0);
    CHECK(b.planner.psmp_frequency_factor == 1.0);
    CHECK(b.vehicle.amplitude == ValueSource::kPaper);
    io::ScenarioOverrides bad;
    bad.psmp_fixed_amplitude_deg = -1.0;
    CHECK_THROWS_WITH(io::apply_overrides(bad, b), Catch::Contains("--psmp-fixed-amplitude") && Catch::Contains("0 <= a < 90"));
    bad = io::ScenarioOverrides{};
    bad.psmp_frequency_factor = 2.5;
    CHECK_THROWS_WITH(io::apply_overrides(bad, b), Catch::Contains("--psmp-frequency-factor") && Catch::Contains("0.5 <= factor <= 2"));
    // Another airframe re-derives the vehicle values: the authors' 0.02 rad was chosen for theirs.
    ScenarioSpec other = shipped("II");
    io::ScenarioOverrides oa;
    oa.setup = "authors";
    oa.airframe = std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper_x.toml";
    io::apply_overrides(oa, other);
    CHECK(other.planner.psmp_fixed_amplitude == 0.0);
    CHECK(other.vehicle.amplitude == ValueSource::kDerived);
    ScenarioSpec hover = shipped("I");
    bad = io::ScenarioOverrides{};
    bad.psmp_fixed_amplitude_deg = 1.0;
    CHECK_THROWS_WITH(io::apply_overrides(bad, hover), Catch::Contains("--psmp-fixed-amplitude") && Catch::Contains("waypoint"));
  }
  ScenarioSpec p = shipped("I");
  o.setup = "paper";
  o.gains = "code";  // a flag after the preset wins
  io::apply_overrides(o, p);
  CHECK(p.setup == std::optional<SetupPreset>(SetupPreset::kPaper));
  CHECK(p.gains == GainPreset::kCode);
  CHECK_FALSE(p.planner.asmp_horizon);
  CHECK(p.attitude_replanning);
  CHECK_FALSE(shipped("I").setup);
  // ftmr: the paper's laws, every vehicle value derived (scenario/spec.hpp kFtmr), although
  // data/scenarios/II.toml gives phi_PE 40 deg, bound35 and the 100 rad/s BSC filter.
  ScenarioSpec f = shipped("II");
  REQUIRE(f.vehicle.phi_pe == ValueSource::kGiven);
  io::ScenarioOverrides of;
  of.setup = "ftmr";
  io::apply_overrides(of, f);
  CHECK(f.setup == std::optional<SetupPreset>(SetupPreset::kFtmr));
  CHECK(f.gains == GainPreset::kPaper);
  CHECK(f.vehicle.phi_pe == ValueSource::kDerived);
  CHECK(f.vehicle.amplitude == ValueSource::kDerived);
  CHECK(f.vehicle.bsc_filter == ValueSource::kDerived);
  CHECK(f.vehicle.allocation == ValueSource::kDerived);
  CHECK_FALSE(f.vehicle.horizon_given);
  CHECK_FALSE(f.planner.asmp_horizon);
  CHECK(f.attitude_replanning);
}

TEST_CASE("apply_overrides --dt: the predictive governor's model step follows the simulator's", "[io][scenario][governor]") {
  // baselines/predictive_governor.hpp: the prediction is the simulated closed loop at its step;
  // data/scenarios/III.toml: step_s = model_step_s = 0.005 s.
  ScenarioSpec s = shipped("III");
  REQUIRE(s.governor_comparison);
  REQUIRE(s.governor_comparison->governor.predictive.model_step == s.loop.dt);
  io::ScenarioOverrides o;
  o.dt = 0.0025;  // 0.1 s / 2.5 ms = 40 model steps per period
  io::apply_overrides(o, s);
  CHECK(s.loop.dt == 0.0025);
  CHECK(s.governor_comparison->governor.predictive.model_step == 0.0025);
  std::string why;
  CHECK(s.IsValid(&why));
  // The one-step governor flies: a step the predictive model cannot take is not refused, and
  // the unused predictive model keeps its step (the spec stays valid).
  ScenarioSpec one = shipped("III");
  io::ScenarioOverrides g;
  g.governor = "one_step";
  g.dt = 0.003;
  io::apply_overrides(g, one);
  CHECK(one.loop.dt == 0.003);
  CHECK(one.governor_comparison->governor.predictive.model_step == 0.005);
  CHECK(one.IsValid(&why));
}

TEST_CASE("apply_overrides: bad values are BadInput naming the flag", "[io][scenario]") {
  struct Case {
    const char* scenario;
    void (*set)(io::ScenarioOverrides&);
    const char* message;
  };
  const Case cases[] = {
      {"II", [](io::ScenarioOverrides& o) { o.dt = 0.0; }, "--dt: expected > 0 s"},
      {"II", [](io::ScenarioOverrides& o) { o.duration = -1.0; }, "--duration: expected > 0 s"},
      {"II", [](io::ScenarioOverrides& o) { o.asmp_horizon = "-2"; }, "--asmp-horizon: expected a horizon > 0 s"},
      {"II", [](io::ScenarioOverrides& o) { o.asmp_horizon = "1s"; }, "--asmp-horizon: expected"},
      {"II", [](io::ScenarioOverrides& o) { o.waypoints = "rrtstar"; }, "--waypoints: expected file for scenario II"},
      {"I", [](io::ScenarioOverrides& o) { o.waypoints = "file"; }, "--waypoints: expected a waypoint scenario"},
      {"II", [](io::ScenarioOverrides& o) { o.compare_governor = true; }, "--compare-governor: expected"},
      {"III", [](io::ScenarioOverrides& o) { o.rrt_iterations = 0; }, "--rrt-iterations: RrtStarOptions.max_iterations: expected >= 1"},
      {"III", [](io::ScenarioOverrides& o) { o.rrt_seed = 0; }, "--rrt-seed: RrtStarOptions.seed: expected >= 1"},
      {"III", [](io::ScenarioOverrides& o) { o.rrt_inflation = -1.0; }, "--rrt-inflation: RrtStarOptions.inflation: expected finite and >= 0"},
      {"III", [](io::ScenarioOverrides& o) { o.noise_sd = -0.1; }, "--noise-sd: expected >= 0 (m)"},
      // 0.1 s / 3 ms is not whole: the predictive governor cannot predict at the simulator's step.
      {"III", [](io::ScenarioOverrides& o) { o.dt = 0.003; },
       "--dt: expected a divisor of the predictive governor's period 0.1 s"},
      {"I", [](io::ScenarioOverrides& o) { o.window_end = 0.0; }, "--window-end: expected > the window start"},
      {"II", [](io::ScenarioOverrides& o) { o.window_start = -1.0; }, "--window-start: expected >= 0 s"},
      {"II", [](io::ScenarioOverrides& o) { o.window_start = NAN; }, "--window-start: expected >= 0 s"},
      {"I", [](io::ScenarioOverrides& o) { o.window_start = 7.0; }, "--window-start: expected < the window end 5 s"},
      {"I", [](io::ScenarioOverrides& o) { o.gains = "fast"; }, "--gains: expected paper or code, got 'fast'"},
      {"I", [](io::ScenarioOverrides& o) { o.setup = "fastest"; }, "--setup: expected paper, authors or ftmr, got 'fastest'"},
      {"I", [](io::ScenarioOverrides& o) { o.thrust_allocation = "clip"; },
       "--thrust-allocation: expected unclipped, limit_aware or derived, got 'clip'"},
      {"I-2", [](io::ScenarioOverrides& o) { o.grid_range_deg = 90.0; }, "--grid-range: expected 0 <= range < 90"},
      {"I", [](io::ScenarioOverrides& o) { o.phi_pe_deg = NAN; }, "--phi-pe: expected a finite |phi_PE| < 90 deg"},
      // A flag the scenario has no use for is refused (it was silently ignored).
      {"II", [](io::ScenarioOverrides& o) { o.seed = 3; }, "--seed: expected a Monte Carlo scenario (I), got scenario II"},
      {"II", [](io::ScenarioOverrides& o) { o.runs = 3; }, "--runs: expected a Monte Carlo (I) or governor-comparison"},
      {"II", [](io::ScenarioOverrides& o) { o.grid_step_deg = 1.0; }, "--grid-step: expected an initial-condition grid (I-2)"},
      {"I", [](io::ScenarioOverrides& o) { o.inflation = 0.2; }, "--inflation: expected a waypoint scenario (II, III)"},
      {"II", [](io::ScenarioOverrides& o) { o.rrt_seed = 2; }, "--rrt-seed: expected a scenario with an [rrt_star] table"},
      {"II", [](io::ScenarioOverrides& o) { o.noise_sd = 0.1; }, "--noise-sd: expected a scenario with a [governor_comparison]"},
  };
  for (const Case& c : cases) {
    io::ScenarioOverrides o;
    c.set(o);
    const std::string msg = bad_input_message(o, shipped(c.scenario));
    INFO(c.scenario << ": " << msg);
    CHECK_THAT(msg, Catch::StartsWith(c.message));
  }
}

TEST_CASE("scenario_json: undefined figures are null with a reason, never NaN", "[io][scenario]") {
  ScenarioReport r;
  r.spec = shipped("II");
  r.status = ScenarioStatus::kPartial;
  r.message = "1 planner runs did not end inside the safe zone";
  r.route = RoutePlan{};
  r.route->length_m = 26.9;
  WaypointReport w;
  WaypointController c;
  c.law = VirtualControl::kPD;
  c.planner.final_distance_m = 7.5;
  c.planner.figures.rmse_attitude_rad = NAN;  // undefined
  c.paper_planner_rmse_deg = 0.8243;
  w.controllers.push_back(c);
  r.waypoint = w;
  const std::string text = io::scenario_json(r);
  CHECK(text.find("nan") == std::string::npos);
  const json j = json::parse(text);
  const json& p = j.at("controllers").at("PD").at("planner");
  CHECK(p.at("arrival_time_s").is_null());
  CHECK(p.at("null_reasons").at("arrival_time_s") == "never within the safe zone");
  CHECK(p.at("rmse_attitude_deg").is_null());
  CHECK(p.at("final_distance_m") == 7.5);
  CHECK(p.at("paper_table3").at("rmse_deg") == 0.8243);
  CHECK(p.at("paper_table3").at("metric") == "rmse_tracking");
  CHECK(p.at("paper_table3").at("ftmr_deg").is_null());  // the undefined tracking RMSE
  CHECK(j.at("status") == "partial");
  CHECK(j.at("scenario_file") == r.spec.file);
  CHECK_FALSE(p.contains("collided"));  // no obstacles: no collision fields
  CHECK_THAT(io::scenario_text(r), Catch::Contains("PD   planner     arrival never"));
}

TEST_CASE("thinned_time_series_csv keeps every k-th step and the last", "[io][scenario]") {
  Recorder rec(4, 8, "N");
  for (int k = 0; k < 5; ++k) rec.record(0.1 * k, State::Zero(), RotorVec::Zero(4), RotorVec::Zero(4), 0.0);
  auto rows = [](const std::string& csv) {
    std::vector<std::string> t;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) t.push_back(line.substr(0, line.find(',')));
    return t;
  };
  CHECK(io::thinned_time_series_csv(rec, 2).rfind(Recorder::csv_header(4, "N") + "\n", 0) == 0);
  CHECK(rows(io::thinned_time_series_csv(rec, 2)) == std::vector<std::string>{"0", "0.20000000000000001", "0.40000000000000002"});
  CHECK(rows(io::thinned_time_series_csv(rec, 3)) ==
        std::vector<std::string>{"0", "0.30000000000000004", "0.40000000000000002"});
  CHECK(rows(io::thinned_time_series_csv(rec, 1)).size() == 5);
  CHECK_THROWS_AS(io::thinned_time_series_csv(rec, 0), io::BadInput);
}

TEST_CASE("write_scenario_files: per-run CSV and summary JSON, named after the scenario", "[io][scenario]") {
  const fs::path dir = fs::temp_directory_path() / ("ftmr_scenario_io_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ScenarioReport r;
  r.spec = shipped("I");
  HoverMonteCarloReport m;
  m.phi0_rad = {0.3};
  HoverMonteCarloController c;
  c.law = VirtualControl::kBSC;
  c.standalone.runs.resize(1);
  c.planner.runs.resize(1);
  c.planner.runs[0].crash_time_s = 1.25;
  m.controllers.push_back(c);
  r.monte_carlo = m;
  const std::vector<fs::path> files = io::write_scenario_files(dir, r, nullptr, 10);
  REQUIRE(files.size() == 2);
  CHECK(files[0] == dir / "scenario_I_runs.csv");
  CHECK(files[1] == dir / "scenario_I_summary.json");
  std::ifstream csv(files[0]);
  std::string header, row1, row2;
  std::getline(csv, header);
  std::getline(csv, row1);
  std::getline(csv, row2);
  CHECK(header.rfind("controller,run,phi0_deg,side,", 0) == 0);
  CHECK(row1.rfind("BSC,0,", 0) == 0);
  CHECK(row2.substr(row2.rfind(',') + 1) == "1.25");  // crash time of the planner run
  std::ifstream js(files[1]);
  const json j = json::parse(js);
  CHECK(j.at("settings").at("runs") == 100);
  fs::remove_all(dir);
}
