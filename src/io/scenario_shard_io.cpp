// The scenario shard files (include/ftmr/io/scenario_shard_io.hpp).
#include "ftmr/io/scenario_shard_io.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "ftmr/io/cli.hpp"

namespace ftmr::io {

using nlohmann::json;
namespace fs = std::filesystem;

std::vector<std::string> scenario_flag_args(const CLI::App& app) {
  static const char* const runtime[] = {"--out", "--json", "--threads", "--record-every", "--shard", "--timings", "--help"};
  std::vector<std::string> v;
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0) continue;
    const std::string name = o->get_name();
    if (std::find(std::begin(runtime), std::end(runtime), name) != std::end(runtime)) continue;
    // "--name=value" (a flag too: "--replan=true" reads back as the flag); several values
    // (none of the scenario flags today) as "--name" then the values.
    const std::vector<std::string>& r = o->results();
    if (r.size() == 1) {
      v.push_back(name + "=" + r.front());
      continue;
    }
    v.push_back(name);
    for (const std::string& x : r) v.push_back(x);
  }
  return v;
}

PreparedScenario prepare_scenario(const ScenarioCli& c, const std::string& data_dir) {
  ResolvedScenario r = resolve_scenario_cli(c, data_dir);
  PreparedScenario p;
  p.file = r.file;
  p.spec = std::move(r.spec);
  p.set = c.set;
  p.set.upstream = c.upstream;
  if (c.phi_pe) set_phi_pe_flag(*c.phi_pe, p.set);
  p.airframe = load_airframe_arg(p.spec.airframe, c.set.airframe ? "--airframe" : "airframe (of " + p.file + ")");
  return p;
}

bool scenario_shards(const ScenarioSpec& spec) {
  return spec.kind == ScenarioKind::kHoverMonteCarlo || spec.kind == ScenarioKind::kGrid ||
         (spec.kind == ScenarioKind::kWaypoint && spec.compare_governor && spec.governor_comparison &&
          spec.governor_comparison->horizon_sweep_s.empty());
}

namespace {

constexpr const char* kFormat = "ftmr-scenario-shard";
constexpr int kVersion = 3;  // 2: I-2 early end (a version-1 grid shard flew the full duration);
                              // 3: header and case digests (io/shard_io.hpp)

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

json optional_exact(const std::optional<double>& v) { return v ? exact(*v) : json(nullptr); }

/// One run of the governor comparison, without its measured computation (ComparisonRun::timed).
json comparison_run_json(const ComparisonRun& r) {
  const WaypointSide& w = r.side;
  return {{"run", r.index},
          {"figures", figures_json(w.figures)},
          {"arrival_time_s", optional_exact(w.arrival_time_s)},
          {"final_distance_m", exact(w.final_distance_m)},
          {"min_distance_m", exact(w.min_distance_m)},
          {"inside_at_end", w.inside_at_end},
          {"replans", w.replans},
          {"collided", w.collided},
          {"collision_time_s", optional_exact(w.collision_time_s)},
          {"collision_obstacle", w.collision_obstacle},
          {"min_clearance_m", exact(w.min_clearance_m)},
          {"t_end_s", exact(w.t_end_s)},
          {"final_phase", to_string(w.final_phase)},
          {"compute_calls", r.compute_calls},
          {"governor_failed_solves", r.governor_failed_solves}};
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
  /// exact() for a figure that cannot be negative (times, errors, excesses, distances); "nan"
  /// stays allowed where the run did not produce the figure.
  double nonneg(const json& j, const std::string& key) const {
    const double v = exact(j, key);
    if (v < 0) fail(key, "a number >= 0, got " + at(j, key).dump());
    return v;
  }
  long long count(const json& j, const std::string& key) const {
    const long long v = integer(j, key);
    if (v < 0) fail(key, "an integer >= 0, got " + std::to_string(v));
    return v;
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
  f.rmse_attitude_rad = rd.nonneg(j, "rmse_attitude_rad");
  f.rmse_target_rad = rd.nonneg(j, "rmse_target_rad");
  f.max_attitude_error_rad = rd.nonneg(j, "max_attitude_error_rad");
  f.alt_err_signed_m = rd.exact(j, "alt_err_signed_m");
  f.sat_excess_max_N = rd.nonneg(j, "sat_excess_max_N");
  f.sat_time_s = rd.nonneg(j, "sat_time_s");
  f.crash_attitude = rd.boolean(j, "crash_attitude");
  f.crash_ground = rd.boolean(j, "crash_ground");
  if (!rd.at(j, "crash_time_s").is_null()) f.crash_time_s = rd.nonneg(j, "crash_time_s");
  f.controller_fail_steps = static_cast<long>(rd.count(j, "controller_fail_steps"));
  return f;
}

/// A time that may be absent (null): >= 0 when present.
std::optional<double> optional_time(const Reader& rd, const json& j, const std::string& key) {
  if (rd.at(j, key).is_null()) return std::nullopt;
  return rd.nonneg(j, key);
}

ComparisonRun comparison_run_from(const Reader& rd, const json& j) {
  ComparisonRun r;
  r.index = static_cast<long>(rd.integer(j, "run"));
  WaypointSide& w = r.side;
  w.figures = figures_from(rd, rd.at(j, "figures"));
  w.arrival_time_s = optional_time(rd, j, "arrival_time_s");
  w.final_distance_m = rd.nonneg(j, "final_distance_m");
  w.min_distance_m = rd.nonneg(j, "min_distance_m");
  w.inside_at_end = rd.boolean(j, "inside_at_end");
  w.replans = static_cast<int>(rd.count(j, "replans"));
  w.collided = rd.boolean(j, "collided");
  w.collision_time_s = optional_time(rd, j, "collision_time_s");
  w.collision_obstacle = static_cast<int>(rd.integer(j, "collision_obstacle"));
  w.min_clearance_m = rd.exact(j, "min_clearance_m");
  w.t_end_s = rd.nonneg(j, "t_end_s");
  const std::string phase = rd.string(j, "final_phase");
  bool known = false;
  for (PlannerPhase v : {PlannerPhase::kIdle, PlannerPhase::kAsmp, PlannerPhase::kPeHold, PlannerPhase::kPsmp,
                         PlannerPhase::kArrived})
    if (phase == to_string(v)) {
      w.final_phase = v;
      known = true;
    }
  if (!known) rd.fail("comparison.final_phase", "a planner phase (idle, asmp, ...)");
  r.compute_calls = rd.count(j, "compute_calls");
  r.governor_failed_solves = rd.count(j, "governor_failed_solves");
  return r;
}

ScenarioCase case_from(const Reader& rd, const json& j) {
  ScenarioCase cs;
  cs.index = static_cast<long>(rd.count(j, "case"));
  const json& runs = rd.at(j, "runs");
  if (!runs.is_array()) rd.fail("runs", "an array");
  for (const json& r : runs) cs.runs.push_back(figures_from(rd, r));
  const json& flags = rd.at(j, "flags");
  if (!flags.is_array()) rd.fail("flags", "an array of integers");
  for (const json& x : flags) {
    if (!x.is_number_integer()) rd.fail("flags", "an array of integers");
    cs.flags.push_back(x.get<int>());
  }
  if (j.contains("comparison")) {
    const json& cmp = j.at("comparison");
    if (!cmp.is_array()) rd.fail("comparison", "an array of runs");
    for (const json& r : cmp) cs.comparison.push_back(comparison_run_from(rd, r));
  }
  return cs;
}

const char* kind_name(const ScenarioSpec& s) {
  if (s.kind == ScenarioKind::kGrid) return "grid";
  return s.kind == ScenarioKind::kHoverMonteCarlo ? "monte_carlo" : "governor_comparison";
}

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
  if (r.governor_comparison) return r.governor_comparison->cases;
  return none;
}

long total_of(const ScenarioReport& r) {
  if (r.grid) return r.grid->total_cases;
  if (r.monte_carlo) return r.monte_carlo->total_cases;
  if (r.governor_comparison) return r.governor_comparison->total_cases;
  return 0;
}

}  // namespace

std::string scenario_shard_jsonl(const ScenarioReport& r, const PreparedScenario& p,
                                 const std::vector<std::string>& args, int shard_index, int shard_count) {
  if (!scenario_shards(r.spec))
    throw BadInput("--shard: expected scenario I, I-2 or III --compare-governor (a sweep), got scenario " +
                   r.spec.name);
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
  std::vector<std::string> lines;
  lines.reserve(cases.size());
  for (const ScenarioCase& cs : cases) {
    json j;
    j["case"] = cs.index;
    json runs = json::array();
    for (const RunFigures& f : cs.runs) runs.push_back(figures_json(f));
    j["runs"] = runs;
    j["flags"] = cs.flags;
    if (!cs.comparison.empty()) {
      json cmp = json::array();
      for (const ComparisonRun& c : cs.comparison) cmp.push_back(comparison_run_json(c));
      j["comparison"] = cmp;
    }
    lines.push_back(j.dump());
  }
  return shard_jsonl(std::move(h), lines);
}

MergedScenario merge_scenario_shards(const std::vector<ShardFile>& shards, const std::string& data_dir,
                                     const std::string& out, const ScenarioHooks& hooks) {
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
  {
    CLI::App app;
    add_scenario_flags(app, c, data_dir);
    std::vector<std::string> rev(m.args.rbegin(), m.args.rend());  // CLI11 parses a reversed list
    try {
      app.parse(rev);
    } catch (const CLI::ParseError& e) {
      rd.fail("args", std::string("simulate-scenario flags (") + e.what() + ")");
    }
  }
  c.out = out;
  c.replayed = true;  // the merge flies nothing: work limits on what it holds only
  m.prepared = prepare_scenario(c, data_dir);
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
