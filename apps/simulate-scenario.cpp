// simulate-scenario: the simulation scenarios of Nam et al. Section 5 for the quadrotor that has
// lost rotor R4, under the NDI FTC (PD / SMC / BSC), stand-alone and with the fault-tolerant
// motion planner (Algorithm 1). The set-ups are data: --scenario NAME flies the shipped
// data/scenarios/NAME.toml (I hover Monte Carlo, I-2 initial-condition grid, II waypoint flight,
// III obstacle field), --scenario-file FILE a user's own file (format:
// include/ftmr/scenario/scenario_file.hpp); every other flag overrides one value of the file.
// phi_PE, the ASMP horizon and the PSMP amplitude a file does not give (or all of them, when
// --airframe replaces the file's airframe) are derived for the airframe flown
// (scenario/vehicle_values.hpp, docs/vehicle-defaults.md); the choices go to stderr and the JSON.
// Library call: ftmr::run_scenario (scenario/scenario.hpp); output: io/scenario_io.hpp.
//
// stdout: a text table, or ONE JSON object with --json (never NaN: null + reason); stderr:
// progress and errors; --out DIR: per-run / per-cell CSV, time series and the summary JSON.
// Exit codes: 0 ok, 2 bad input (flag, scenario or airframe file), 1 run-time failure.
#include <iostream>
#include <optional>
#include <string>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/scenario_io.hpp"
#include "ftmr/scenario/scenario_file.hpp"
#include "ftmr/core/validation.hpp"
#include "ftmr/scenario/work.hpp"

namespace {

constexpr const char* kProg = "simulate-scenario";

struct Cli {
  std::optional<std::string> scenario, scenario_file;
  ftmr::io::ScenarioOverrides set;
  std::string upstream = std::string(FTMR_DATA_DIR) + "/reference/upstream_grid.json";
  std::string out;
  bool json = false;
  int threads = 2;
  int record_every = 10;
  std::optional<std::string> phi_pe;  ///< --phi-pe DEG | paper | optimal
};

int run(Cli c) {
  using ftmr::io::BadInput;
  if (c.scenario && c.scenario_file) throw BadInput("--scenario-file: expected either --scenario or --scenario-file");
  const std::string name = c.scenario.value_or("I");
  if (!c.scenario_file && name != "I" && name != "I-2" && name != "II" && name != "II-rest" && name != "III")
    throw BadInput("--scenario: expected I, I-2, II, II-rest or III (or --scenario-file FILE), got '" + name + "'");
  if (c.threads < 1 || c.threads > ftmr::io::kMaxThreads)
    throw BadInput("--threads: expected 1.." + std::to_string(ftmr::io::kMaxThreads) + ", got " + std::to_string(c.threads));
  if (c.record_every < 1) throw BadInput("--record-every: expected >= 1, got " + std::to_string(c.record_every));
  const std::string file = c.scenario_file.value_or(std::string(FTMR_DATA_DIR) + "/scenarios/" + name + ".toml");
  ftmr::ScenarioSpec spec;
  try {
    spec = ftmr::load_scenario_file(file);
  } catch (const ftmr::ScenarioFileError& e) {
    throw BadInput(std::string(c.scenario_file ? "--scenario-file" : "--scenario") + ": " + e.what());
  }
  c.set.upstream = c.upstream;
  if (c.phi_pe) ftmr::io::set_phi_pe_flag(*c.phi_pe, c.set);
  ftmr::io::apply_overrides(c.set, spec);
  ValidateOrThrow(spec, "ScenarioSpec");
  if (const std::string over = ftmr::work_limit_violation(spec, !c.out.empty(), {}, ftmr::io::work_key_names(c.set));
      !over.empty())
    throw BadInput(over);
  const ftmr::Airframe airframe =
      ftmr::io::load_airframe_arg(spec.airframe, c.set.airframe ? "--airframe" : "airframe (of " + file + ")");
  if (!c.out.empty()) ftmr::io::ensure_directory(c.out, "--out");

  // CSV command columns are in N when the commands are rotor thrusts (thrust_coefficient 1).
  bool thrusts = true;
  for (const ftmr::Rotor& r : airframe.rotors) thrusts = thrusts && r.thrust_coefficient == 1.0;
  std::optional<ftmr::io::ScenarioRecorders> recs;
  ftmr::ScenarioHooks hooks;
  hooks.threads = c.threads;
  hooks.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  if (!c.out.empty() && spec.kind == ftmr::ScenarioKind::kWaypoint) {
    recs.emplace(spec, thrusts ? "N" : "");
    hooks.recorders = [&recs](ftmr::VirtualControl law, bool planner) { return (*recs)(law, planner); };
  }
  const ftmr::ScenarioReport report = [&] {
    try {
      return ftmr::run_scenario(spec, airframe, hooks);
    } catch (const std::invalid_argument& e) {  // an option the library refuses for this vehicle
      throw ftmr::io::scenario_input_error(e, c.set);
    }
  }();
  if (!c.out.empty())
    for (const auto& p : ftmr::io::write_scenario_files(c.out, report, recs ? &*recs : nullptr, c.record_every))
      std::cerr << "wrote " << p.string() << "\n";
  ftmr::io::write_stdout(c.json ? ftmr::io::scenario_json(report) : ftmr::io::scenario_text(report));
  return ftmr::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate the fault scenarios of Nam et al. Section 5 (I, I-2, II, III) or a scenario file of your own"};
  Cli c;
  auto& s = c.set;
  app.add_option("--scenario", c.scenario,
                 "I | I-2 | II | II-rest | III: the shipped data/scenarios/<name>.toml (default I; II flies the "
                 "healthy pre-failure flight first, II-rest starts at rest)");
  app.add_option("--scenario-file", c.scenario_file, "a scenario TOML file of your own (instead of --scenario)");
  app.add_option("--airframe", s.airframe, "airframe TOML (a '+' or X quadrotor; default: the scenario file's)");
  app.add_option("--controller", s.controller, "PD | SMC | BSC | all (default: the file's; shipped: all)");
  app.add_option("--runs", s.runs, "I: Monte Carlo runs (shipped 100); III --compare-governor: runs each (25)");
  app.add_option("--seed", s.seed, "I: std::mt19937_64 seed of the phi0 draws (shipped 1)")
      ->check(ftmr::io::seed_text(64));
  app.add_option("--grid-step", s.grid_step_deg, "I-2: grid step (deg; shipped 1)");
  app.add_option("--grid-range", s.grid_range_deg, "I-2: phi0, theta0 in [-range, range] (deg; shipped 40)");
  app.add_option("--upstream", c.upstream, "I-2: the authors' grids to compare with (default: the shipped "
                 "data/reference/upstream_grid.json; the comparison is skipped with a message if the file is absent)")
      ->capture_default_str();
  app.add_option("--out", c.out, "directory for CSV / time series / summary JSON (none if empty)");
  app.add_flag("--json", c.json, "JSON summary on stdout (default: a text table)");
  app.add_option("--setup", s.setup,
                 "paper (printed laws and gains, eq. (29) horizons, re-planning) | authors (the released code: SMC "
                 "tanh gains, fixed 1 s ASMP, no re-planning, phi_PE 40 deg, 15 s PE hold); applied before the "
                 "other flags (scenario/spec.hpp SetupPreset); default: the file's set-up");
  app.add_option("--gains", s.gains, "paper (Table 2 / A.6) | code (authors' SMC surface + tanh); shipped: paper");
  app.add_option("--threads", c.threads, "worker threads (results do not depend on it)")->capture_default_str();
  app.add_flag("--replan", s.replan, "I, I-2: Algorithm 1 event re-planning during the ASMP (authors: off)");
  app.add_option("--dt", s.dt, "step (s, > 0; shipped I, II: 1 ms; I-2: 10 ms; III: 5 ms)");
  app.add_option("--duration", s.duration,
                 "run length (s, > 0, after the fault; shipped I: 10, I-2: 15, II: 80, II-rest: 120, III: 200)");
  app.add_option("--window-start", s.window_start, "metrics window start (s from the fault, >= 0; shipped 0)");
  app.add_option("--window-end", s.window_end,
                 "metrics window end (s from the fault, > start; shipped I: 5, II: 80, others: the whole run)");
  app.add_option("--excess-threshold", s.excess_threshold, "N; a step is saturated if its excess is > this (shipped 1e-9)");
  app.add_option("--inflation", s.inflation, "II, III: obstacle inflation of the collision check (m; shipped III 0.2)");
  app.add_option("--phi-pe", c.phi_pe,
                 "I, II, III: phi_PE: degrees | paper (40 deg, Nam et al.) | optimal (Remark 4 optimum of this "
                 "airframe and failed rotor). Default: the file's value (shipped: 40 = paper) for the file's airframe; "
                 "optimal when the file has none or --airframe replaces its airframe");
  app.add_option("--psmp-amplitude", s.psmp_amplitude,
                 "II, III: margin (a <= 0.8 x bound (35) and keeps --margin along the PSMP) | bound35 (the paper's "
                 "0.8 x bound (35) only) | DEG (a cap). Default: the file's (shipped: bound35) for its airframe, "
                 "margin otherwise");
  app.add_option("--bsc-filter", s.bsc_filter,
                 "BSC command-filter bandwidth: spin_scaled (10 x the PE spin rate of this vehicle) | code (100 "
                 "rad/s, authors' code A8) | RAD_S. Default: the file's (shipped: 100) for its airframe, "
                 "spin_scaled otherwise");
  app.add_option("--thrust-allocation", s.thrust_allocation,
                 "NDI command outside the rotor limits: unclipped (the paper's: the plant clips each rotor) | "
                 "limit_aware (thrusts within [0, F_max], attitude before altitude) | derived. Default: the file's "
                 "(shipped: unclipped) for its airframe, limit_aware otherwise");
  app.add_option("--margin", s.margin,
                 "II, III: saturation margin kept by --psmp-amplitude margin: newtons (0.5, 0.5N) or a "
                 "percentage of the rotor limit F_max (10%); default: the file's, else 10%");
  app.add_option("--asmp-horizon", s.asmp_horizon,
                 "ASMP horizon: seconds > 0, or 0 / certified = the minimal certified horizon of eq. (29) "
                 "(shipped I, I-2: 1 s; II, III: certified; certified when the file has none or --airframe "
                 "replaces its airframe)");
  app.add_option("--heading-tol", s.heading_tol_deg,
                 "II, III: PSMP heading tolerance (deg, >= 0) at a leg start (PlannerOptions::heading_tolerance; "
                 "shipped II, III: 0)");
  app.add_option("--waypoints", s.waypoints,
                 "II, III: file (or authors: the file's list; shipped III: the authors' precomputed RRT* list) | "
                 "rrtstar (plan with OMPL RRT* from the file's [rrt_star] table)");
  app.add_option("--rrt-seed", s.rrt_seed, "--waypoints rrtstar: seed of every RRT* random draw (>= 1; shipped 1)")
      ->check(ftmr::io::seed_text(32));
  app.add_option("--rrt-inflation", s.rrt_inflation,
                 "--waypoints rrtstar: planning inflation around every obstacle (m; shipped 2.0 = vehicle 0.2 + PE "
                 "orbit radius 0.2016 + largest tracking deviation seen 1.33 = 1.73, rounded up; see "
                 "data/scenarios/III.toml)");
  app.add_option("--rrt-iterations", s.rrt_iterations, "--waypoints rrtstar: RRT* iterations (shipped 3000)");
  app.add_option("--record-every", c.record_every, "II, III: write every k-th step of the time series to --out")
      ->capture_default_str();
  app.add_flag("--compare-governor", s.compare_governor,
               "III: planner vs reference governor (paper ref. [26], Table 4), --runs runs each (shipped 25)");
  app.add_option("--noise-seed", s.noise_seed, "--compare-governor: seed of the position noise (run k: seed + k; shipped 1)")
      ->check(ftmr::io::seed_text(64));
  app.add_option("--noise-sd", s.noise_sd, "--compare-governor: position noise sd (m; shipped 0.01 as the paper)");
  app.add_option("--governor-set", s.governor_set,
                 "--compare-governor: exact (0 <= F_i <= Fmax; shipped) | code (u_f in [mg, 2mg], u_p in [0, l mg])");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
