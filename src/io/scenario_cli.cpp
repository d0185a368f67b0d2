// The command line of simulate-scenario: flags and their resolution into a ScenarioSpec
// (io/scenario_cli.hpp).
#include "ftmr/io/scenario_cli.hpp"

#include "ftmr/core/validation.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/scenario/scenario_file.hpp"
#include "ftmr/scenario/work.hpp"

namespace ftmr::io {

void add_scenario_flags(CLI::App& app, ScenarioCli& c, const std::string& data_dir) {
  auto& s = c.set;
  if (c.upstream.empty()) c.upstream = data_dir + "/reference/upstream_grid.json";
  app.add_option("--scenario", c.scenario,
                 "I | I-2 | II | II-rest | III | III-tune-a | III-tune-b: the shipped data/scenarios/<name>.toml "
                 "(default I; II flies the healthy pre-failure flight first, II-rest starts at rest; III-tune-*: "
                 "the governor's tuning fields)");
  app.add_option("--scenario-file", c.scenario_file, "a scenario TOML file of your own (instead of --scenario)");
  app.add_option("--airframe", s.airframe, "airframe TOML (a '+' or X quadrotor; default: the scenario file's)");
  app.add_option("--controller", s.controller, "PD | SMC | BSC | all (default: the file's; shipped: all)");
  app.add_option("--runs", s.runs, "I: Monte Carlo runs (shipped 100); III --compare-governor: runs each (25)");
  app.add_option("--seed", s.seed, "I: std::mt19937_64 seed of the phi0 draws (shipped 1)")
      ->check(seed_text(64));
  app.add_option("--grid-step", s.grid_step_deg, "I-2: grid step (deg; shipped 1)");
  app.add_option("--grid-range", s.grid_range_deg, "I-2: phi0, theta0 in [-range, range] (deg; shipped 40)");
  app.add_option("--upstream", c.upstream, "I-2: the authors' grids to compare with (default: the shipped "
                 "data/reference/upstream_grid.json; the comparison is skipped with a message if the file is absent)")
      ->capture_default_str();
  app.add_option("--out", c.out, "directory for CSV / time series / summary JSON (none if empty)");
  app.add_flag("--json", c.json, "JSON summary on stdout (default: a text table)");
  app.add_option("--setup", s.setup,
                 "paper (printed laws and gains, eq. (29) horizons, re-planning) | authors (the released code: SMC "
                 "tanh gains, fixed 1 s ASMP, no re-planning, phi_PE 40 deg, 15 s PE hold, PSMP a = 0.02 rad at omega_p = "
                 "1.0004 psi_dot_PSMP, BSC c1 = 22 with the 100/(s + 100) filter, saturated = any excess > 0 N); applied before the "
                 "other flags (scenario/spec.hpp SetupPreset) | ftmr (the paper's laws with every vehicle value computed for "
                 "the airframe: optimal phi_PE, certified horizons, PSMP amplitude keeping the margin, spin-scaled "
                 "BSC filter); default: the file's set-up");
  app.add_option("--gains", s.gains, "paper (Table 2 / A.6) | code (authors' SMC surface + tanh); shipped: paper");
  app.add_option("--threads", c.threads, "worker threads (results do not depend on it)")->capture_default_str();
  app.add_option("--shard", c.shard,
                 "K/N: I, I-2, III --compare-governor: run the cases (runs, cells) with index % N == K (0 <= K < N); with --out the shard "
                 "file scenario_shard_K_of_N.jsonl (ftmr-merge combines the shards, docs/sharding.md)")
      ->capture_default_str();
  app.add_option("--timings", c.timings,
                 "write the wall-clock figures (JSON) to this file (never in --json); III --compare-governor: "
                 "with Table 4's computation per period (\"computation\")");
  app.add_flag("--full-duration", s.full_duration,
               "I-2: fly every run for --duration (default: end a run once it has held the periodic equilibrium of "
               "its target for 2 PE periods, docs/envelope.md \"Early end\"; --setup authors: off)");
  app.add_flag("--replan", s.replan, "I, I-2: Algorithm 1 event re-planning during the ASMP (authors: off)");
  app.add_option("--dt", s.dt,
                 "step (s, > 0; shipped I, II: 1 ms; I-2: 10 ms; III: 5 ms); III --compare-governor: also the "
                 "predictive governor's model step (must divide its 0.1 s period)");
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
  app.add_option("--psmp-fixed-amplitude", s.psmp_fixed_amplitude_deg,
                 "II, III: a constant PSMP amplitude (deg, 0 <= a < 90) at every leg instead of (34)-(35); bound (35) "
                 "is evaluated, not enforced (--setup authors: 0.02 rad = 1.146 deg, the authors' code A1); 0 = "
                 "designed (not with --psmp-amplitude)");
  app.add_option("--psmp-frequency-factor", s.psmp_frequency_factor,
                 "II, III: omega_p = factor x psi_dot_PSMP (0.5..2; eq. (34): 1, shipped; --setup authors: 1.0004)");
  app.add_option("--bsc-filter", s.bsc_filter,
                 "BSC command-filter bandwidth: spin_scaled (10 x the PE spin rate of this vehicle) | code (100 "
                 "rad/s, authors' code A8) | RAD_S. Default: the file's (shipped: 100) for its airframe, "
                 "spin_scaled otherwise");
  app.add_option("--bsc-c1", s.bsc_c1,
                 "BSC roll / pitch virtual-control gain c1 (1/s, > 0; default 22, the authors' code A8)");
  app.add_option("--bsc-k", s.bsc_k, "BSC roll / pitch gain K_BSC (1/s, > 0; default 4, Table 2)");
  app.add_option("--thrust-allocation", s.thrust_allocation,
                 "NDI command outside the rotor limits: unclipped (the paper's: the plant clips each rotor) | "
                 "limit_aware (thrusts within [0, F_max] closest to the commanded accelerations) | derived. Default: the file's "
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
      ->check(seed_text(32));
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
      ->check(seed_text(64));
  app.add_option("--noise-sd", s.noise_sd, "--compare-governor: position noise sd (m; shipped 0.01 as the paper)");
  app.add_option("--governor", s.governor,
                 "--compare-governor: one_step (the authors' one-step governor) | predictive (N-step, "
                 "baselines/predictive_governor.hpp; the shipped III default)");
  app.add_option("--governor-horizon-steps", s.governor_horizon_steps,
                 "--compare-governor, predictive: prediction horizon N in governor periods (1-400)");
  app.add_option("--governor-horizon-sweep", s.governor_horizon_sweep,
                 "III: fly the governor alone at each horizon (s, comma-separated; predictive: multiples of its "
                 "period), --runs runs each; JSON + SVG with --out")
      ->delimiter(',');
  app.add_option("--governor-set", s.governor_set,
                 "--compare-governor: exact (0 <= F_i <= Fmax; shipped) | code (u_f in [mg, 2mg], u_p in [0, l mg])");
  app.add_option("--governor-model", s.governor_model,
                 "--compare-governor, one_step: the roll prediction corrected (shipped) | authors_swap (the authors' "
                 "phi/theta swap, docs/authors-code.md A17, for reproducing Table 4's governor)");
}

ResolvedScenario resolve_scenario_cli(ScenarioCli c, const std::string& data_dir) {
  if (c.scenario && c.scenario_file) throw BadInput("--scenario-file: expected either --scenario or --scenario-file");
  const std::string name = c.scenario.value_or("I");
  if (!c.scenario_file && name != "I" && name != "I-2" && name != "II" && name != "II-rest" && name != "III" &&
      name != "III-tune-a" && name != "III-tune-b")
    throw BadInput("--scenario: expected I, I-2, II, II-rest, III, III-tune-a or III-tune-b (or --scenario-file FILE), got '" +
                   name + "'");
  if (c.threads < 1 || c.threads > kMaxThreads)
    throw BadInput("--threads: expected 1.." + std::to_string(kMaxThreads) + ", got " + std::to_string(c.threads));
  if (c.record_every < 1) throw BadInput("--record-every: expected >= 1, got " + std::to_string(c.record_every));
  ResolvedScenario r;
  r.file = c.scenario_file.value_or(data_dir + "/scenarios/" + name + ".toml");
  try {
    r.spec = load_scenario_file(r.file);
  } catch (const ScenarioFileError& e) {
    throw BadInput(std::string(c.scenario_file ? "--scenario-file" : "--scenario") + ": " + e.what());
  }
  c.set.upstream = c.upstream;
  if (c.phi_pe) set_phi_pe_flag(*c.phi_pe, c.set);
  apply_overrides(c.set, r.spec);
  ValidateOrThrow(r.spec, "ScenarioSpec");
  WorkShare share;  // a shard counts only its own cases (scenario/work.hpp)
  parse_shard_arg(c.shard, "--shard", &share.shard_index, &share.shard_count);
  share.replayed = c.replayed;
  if (const std::string over = work_limit_violation(r.spec, !c.out.empty(), {}, work_key_names(c.set), share);
      !over.empty())
    throw BadInput(over);
  return r;
}

}  // namespace ftmr::io
