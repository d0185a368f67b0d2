// simulate-scenario's scenario flags and the scenario shard files (include/ftmr/io/scenario_shard_io.hpp).
#include "ftmr/io/scenario_shard_io.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "ftmr/core/validation.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/scenario/scenario_file.hpp"
#include "ftmr/scenario/work.hpp"

namespace ftmr::io {

using nlohmann::json;
namespace fs = std::filesystem;

void add_scenario_flags(CLI::App& app, ScenarioCli& c) {
  auto& s = c.set;
  app.option_defaults()->group(kScenarioFlagGroup);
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
  app.add_option("--setup", s.setup,
                 "paper (printed laws and gains, eq. (29) horizons, re-planning) | authors (the released code: SMC "
                 "tanh gains, fixed 1 s ASMP, no re-planning, phi_PE 40 deg, 15 s PE hold); applied before the "
                 "other flags (scenario/spec.hpp SetupPreset); default: the file's set-up");
  app.add_option("--gains", s.gains, "paper (Table 2 / A.6) | code (authors' SMC surface + tanh); shipped: paper");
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
  app.add_flag("--compare-governor", s.compare_governor,
               "III: planner vs reference governor (paper ref. [26], Table 4), --runs runs each (shipped 25)");
  app.add_option("--noise-seed", s.noise_seed, "--compare-governor: seed of the position noise (run k: seed + k; shipped 1)")
      ->check(ftmr::io::seed_text(64));
  app.add_option("--noise-sd", s.noise_sd, "--compare-governor: position noise sd (m; shipped 0.01 as the paper)");
  app.add_option("--governor-set", s.governor_set,
                 "--compare-governor: exact (0 <= F_i <= Fmax; shipped) | code (u_f in [mg, 2mg], u_p in [0, l mg])");
  app.option_defaults()->group("Options");
}

std::vector<std::string> scenario_flag_args(const CLI::App& app) {
  std::vector<std::string> v;
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_group() != kScenarioFlagGroup || o->count() == 0) continue;
    // "--name=value" (a flag too: "--replan=true" reads back as the flag); several values
    // (none of the scenario flags today) as "--name" then the values.
    const std::vector<std::string>& r = o->results();
    if (r.size() == 1) {
      v.push_back(o->get_name() + "=" + r.front());
      continue;
    }
    v.push_back(o->get_name());
    for (const std::string& x : r) v.push_back(x);
  }
  return v;
}

PreparedScenario prepare_scenario(ScenarioCli c, const std::string& data_dir, bool with_out) {
  if (c.scenario && c.scenario_file) throw BadInput("--scenario-file: expected either --scenario or --scenario-file");
  const std::string name = c.scenario.value_or("I");
  if (!c.scenario_file && name != "I" && name != "I-2" && name != "II" && name != "II-rest" && name != "III")
    throw BadInput("--scenario: expected I, I-2, II, II-rest or III (or --scenario-file FILE), got '" + name + "'");
  PreparedScenario p;
  p.file = c.scenario_file.value_or(data_dir + "/scenarios/" + name + ".toml");
  try {
    p.spec = load_scenario_file(p.file);
  } catch (const ScenarioFileError& e) {
    throw BadInput(std::string(c.scenario_file ? "--scenario-file" : "--scenario") + ": " + e.what());
  }
  c.set.upstream = c.upstream;
  if (c.phi_pe) set_phi_pe_flag(*c.phi_pe, c.set);
  apply_overrides(c.set, p.spec);
  ValidateOrThrow(p.spec, "ScenarioSpec");
  if (const std::string over = work_limit_violation(p.spec, with_out, {}, work_key_names(c.set)); !over.empty())
    throw BadInput(over);
  p.airframe = load_airframe_arg(p.spec.airframe, c.set.airframe ? "--airframe" : "airframe (of " + p.file + ")");
  p.set = c.set;
  return p;
}

bool scenario_shards(const ScenarioSpec& spec) {
  return spec.kind == ScenarioKind::kHoverMonteCarlo || spec.kind == ScenarioKind::kGrid;
}

namespace {

constexpr const char* kFormat = "ftmr-scenario-shard";
constexpr int kVersion = 1;

/// A double exactly: the shortest text that reads back to it (nlohmann), or "nan" / "inf" /
/// "-inf" for a non-finite value (kept apart: they print differently).
json exact(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

json figures_json(const RunFigures& f) {
  return {{"status", to_string(f.status)},
          {"rmse_attitude_rad", exact(f.rmse_attitude_rad)},
          {"rmse_target_rad", exact(f.rmse_target_rad)},
          {"max_attitude_error_rad", exact(f.max_attitude_error_rad)},
          {"alt_err_signed_m", exact(f.alt_err_signed_m)},
          {"sat_excess_max_N", exact(f.sat_excess_max_N)},
          {"sat_time_s", exact(f.sat_time_s)},
          {"crash_attitude", f.crash_attitude},
          {"crash_ground", f.crash_ground},
          {"crash_time_s", f.crash_time_s ? exact(*f.crash_time_s) : json(nullptr)},
          {"controller_fail_steps", f.controller_fail_steps}};
}

struct Reader {
  std::string where;
  [[noreturn]] void fail(const std::string& key, const std::string& cond) const {
    throw BadInput(where + ": " + key + ": expected " + cond);
  }
  const json& at(const json& j, const std::string& key) const {
    if (!j.is_object() || !j.contains(key)) fail(key, "present");
    return j.at(key);
  }
  double exact(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (v.is_number()) return v.get<double>();
    if (v == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (v == "inf") return std::numeric_limits<double>::infinity();
    if (v == "-inf") return -std::numeric_limits<double>::infinity();
    fail(key, "a number, \"nan\", \"inf\" or \"-inf\"");
  }
  bool boolean(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_boolean()) fail(key, "true or false");
    return v.get<bool>();
  }
  long long integer(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_number_integer()) fail(key, "an integer");
    return v.get<long long>();
  }
  std::string string(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_string()) fail(key, "a string");
    return v.get<std::string>();
  }
};

RunFigures figures_from(const Reader& rd, const json& j) {
  RunFigures f;
  const std::string st = rd.string(j, "status");
  bool known = false;
  for (ClosedLoopStatus v : {ClosedLoopStatus::kCompleted, ClosedLoopStatus::kCrashed,
                             ClosedLoopStatus::kControllerFailed, ClosedLoopStatus::kSimulatorRejected})
    if (st == to_string(v)) {
      f.status = v;
      known = true;
    }
  if (!known) rd.fail("runs.status", "a closed-loop status (completed, crashed, ...)");
  f.rmse_attitude_rad = rd.exact(j, "rmse_attitude_rad");
  f.rmse_target_rad = rd.exact(j, "rmse_target_rad");
  f.max_attitude_error_rad = rd.exact(j, "max_attitude_error_rad");
  f.alt_err_signed_m = rd.exact(j, "alt_err_signed_m");
  f.sat_excess_max_N = rd.exact(j, "sat_excess_max_N");
  f.sat_time_s = rd.exact(j, "sat_time_s");
  f.crash_attitude = rd.boolean(j, "crash_attitude");
  f.crash_ground = rd.boolean(j, "crash_ground");
  if (!rd.at(j, "crash_time_s").is_null()) f.crash_time_s = rd.exact(j, "crash_time_s");
  f.controller_fail_steps = static_cast<long>(rd.integer(j, "controller_fail_steps"));
  return f;
}

ScenarioCase case_from(const Reader& rd, const json& j) {
  ScenarioCase cs;
  cs.index = static_cast<long>(rd.integer(j, "case"));
  const json& runs = rd.at(j, "runs");
  if (!runs.is_array()) rd.fail("runs", "an array");
  for (const json& r : runs) cs.runs.push_back(figures_from(rd, r));
  const json& flags = rd.at(j, "flags");
  if (!flags.is_array()) rd.fail("flags", "an array of integers");
  for (const json& x : flags) {
    if (!x.is_number_integer()) rd.fail("flags", "an array of integers");
    cs.flags.push_back(x.get<int>());
  }
  return cs;
}

const char* kind_name(const ScenarioSpec& s) { return s.kind == ScenarioKind::kGrid ? "grid" : "monte_carlo"; }

/// The files the flags read: scenario file, airframe, and for the grid the authors' grid.
json inputs_json(const PreparedScenario& p) {
  json in;
  in["scenario_file"] = {{"path", p.file}, {"digest", file_digest(p.file)}};
  in["airframe"] = {{"path", p.spec.airframe}, {"digest", file_digest(p.spec.airframe)}};
  if (p.spec.kind == ScenarioKind::kGrid && !p.spec.grid.upstream_grid.empty())
    in["upstream_grid"] = {{"path", p.spec.grid.upstream_grid}, {"digest", file_digest(p.spec.grid.upstream_grid)}};
  return in;
}

const std::vector<ScenarioCase>& cases_of(const ScenarioReport& r) {
  static const std::vector<ScenarioCase> none;
  if (r.grid) return r.grid->cases;
  if (r.monte_carlo) return r.monte_carlo->cases;
  return none;
}

long total_of(const ScenarioReport& r) {
  if (r.grid) return r.grid->total_cases;
  if (r.monte_carlo) return r.monte_carlo->total_cases;
  return 0;
}

}  // namespace

std::string scenario_shard_jsonl(const ScenarioReport& r, const PreparedScenario& p,
                                 const std::vector<std::string>& args, int shard_index, int shard_count) {
  if (!scenario_shards(r.spec))
    throw BadInput("--shard: expected scenario I or I-2 (a sweep), got scenario " + r.spec.name);
  json h;
  h["format"] = kFormat;
  h["version"] = kVersion;
  h["scenario"] = r.spec.name;
  h["kind"] = kind_name(r.spec);
  h["args"] = args;
  h["inputs"] = inputs_json(p);
  h["total_cases"] = total_of(r);
  h["shard"] = {{"index", shard_index}, {"count", shard_count}};
  const std::vector<ScenarioCase>& cases = cases_of(r);
  h["cases"] = cases.size();
  std::string out = h.dump() + "\n";
  for (const ScenarioCase& cs : cases) {
    json j;
    j["case"] = cs.index;
    json runs = json::array();
    for (const RunFigures& f : cs.runs) runs.push_back(figures_json(f));
    j["runs"] = runs;
    j["flags"] = cs.flags;
    out += j.dump() + "\n";
  }
  return out;
}

MergedScenario merge_scenario_shards(const std::vector<ShardFile>& shards, const std::string& data_dir,
                                     const std::string& default_upstream, bool with_out, const ScenarioHooks& hooks) {
  if (shards.empty()) throw BadInput("DIR: expected at least one scenario shard file, got none");
  const ShardFile& first = shards.front();
  Reader rd;
  rd.where = first.file.string() + ":1";
  const json h = json::parse(first.header);
  if (first.format != kFormat) rd.fail("format", std::string("\"") + kFormat + "\"");
  if (rd.integer(h, "version") != kVersion) rd.fail("version", std::to_string(kVersion));
  const long total = static_cast<long>(rd.integer(h, "total_cases"));
  if (total < 0) rd.fail("total_cases", ">= 0");
  check_one_sweep(shards, total);  // equal headers, every case exactly once

  MergedScenario m;
  const json& args = rd.at(h, "args");
  if (!args.is_array()) rd.fail("args", "an array of strings");
  for (const json& a : args) {
    if (!a.is_string()) rd.fail("args", "an array of strings");
    m.args.push_back(a.get<std::string>());
  }
  ScenarioCli c;
  c.upstream = default_upstream;
  {
    CLI::App app;
    add_scenario_flags(app, c);
    std::vector<std::string> rev(m.args.rbegin(), m.args.rend());  // CLI11 parses a reversed list
    try {
      app.parse(rev);
    } catch (const CLI::ParseError& e) {
      rd.fail("args", std::string("simulate-scenario flags (") + e.what() + ")");
    }
  }
  m.prepared = prepare_scenario(c, data_dir, with_out);
  const json recorded = rd.at(h, "inputs");
  const json now = inputs_json(m.prepared);
  if (recorded != now)
    throw BadInput(first.file.string() + ": inputs: expected the files the shards read, unchanged (" + recorded.dump() +
                   "), got " + now.dump() + " (re-run the shards, or merge where they ran)");

  std::map<long, std::pair<const ShardFile*, size_t>> where;
  for (const ShardFile& s : shards)
    for (size_t i = 0; i < s.indices.size(); ++i) where[s.indices[i]] = {&s, i};
  ScenarioHooks hk = hooks;
  hk.shard_index = 0;
  hk.shard_count = 1;
  hk.replay = [&where](long index, ScenarioCase* out) {
    const auto it = where.find(index);
    if (it == where.end()) throw BadInput("case " + std::to_string(index) + ": expected in a shard file, got none");
    const ShardFile& s = *it->second.first;
    const size_t i = it->second.second;
    Reader r;
    r.where = s.file.string() + ":" + std::to_string(s.line_numbers[i]);
    *out = case_from(r, json::parse(s.case_lines[i]));
    return true;
  };
  try {
    m.report = run_scenario(m.prepared.spec, m.prepared.airframe, hk);
  } catch (const BadInput&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw BadInput(first.file.string() + ": " + scenario_input_error(e, m.prepared.set).what());
  }
  if (total_of(m.report) != total)
    throw BadInput(first.file.string() + ":1: total_cases: expected " + std::to_string(total_of(m.report)) +
                   " (the sweep of the recorded flags), got " + std::to_string(total));
  return m;
}

}  // namespace ftmr::io
