// simulate-scenario: the simulation scenarios of Nam et al. Section 5 for the quadrotor that has
// lost rotor R4, under the NDI FTC (PD / SMC / BSC), stand-alone and with the fault-tolerant
// motion planner (Algorithm 1). The set-ups are data: --scenario NAME flies the shipped
// data/scenarios/NAME.toml (I hover Monte Carlo, I-2 initial-condition grid, II waypoint flight,
// III obstacle field), --scenario-file FILE a user's own file (format:
// include/ftmr/scenario/scenario_file.hpp); every other flag overrides one value of the file.
// phi_PE, the ASMP horizon and the PSMP amplitude a file does not give (or all of them, when
// --airframe replaces the file's airframe) are derived for the airframe flown
// (scenario/vehicle_values.hpp, docs/vehicle-defaults.md); the choices go to stderr and the JSON.
// Flags: io/scenario_cli.hpp; library call: ftmr::run_scenario (scenario/scenario.hpp); output:
// io/scenario_io.hpp.
//
// stdout: a text table, or ONE JSON object with --json (never NaN: null + reason); stderr:
// progress and errors; --out DIR: per-run / per-cell CSV, time series and the summary JSON, and
// for the sweeps I, I-2 and III --compare-governor the shard file scenario_shard_K_of_N.jsonl
// (--shard K/N runs the cases with index % N == K and writes only that file; ftmr-merge combines
// the shards into this output, docs/sharding.md); --timings FILE: the wall-clock figures, with
// Table 4's computation per period (never in stdout: also printed on stderr).
// Exit codes: 0 ok, 2 bad input (flag, scenario or airframe file), 1 run-time failure.
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/scenario_cli.hpp"
#include "ftmr/io/scenario_io.hpp"
#include "ftmr/io/scenario_shard_io.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/io/timings.hpp"

namespace {

constexpr const char* kProg = "simulate-scenario";

int run(const ftmr::io::ScenarioCli& c, const std::vector<std::string>& args) {
  using ftmr::io::BadInput;
  int shard_k = 0, shard_n = 1;
  ftmr::io::parse_shard_arg(c.shard, "--shard", &shard_k, &shard_n);
  const ftmr::io::PreparedScenario p = ftmr::io::prepare_scenario(c, FTMR_DATA_DIR);
  const ftmr::ScenarioSpec& spec = p.spec;
  const ftmr::Airframe& airframe = p.airframe;
  const bool sweep = ftmr::io::scenario_shards(spec);
  if (shard_n > 1 && !sweep)
    throw BadInput("--shard: expected scenario I, I-2 or III --compare-governor without --governor-horizon-sweep "
                   "(the sweeps that shard), got scenario " + spec.name +
                   (spec.compare_governor ? " --compare-governor" : "") +
                   (spec.governor_comparison && !spec.governor_comparison->horizon_sweep_s.empty()
                        ? " --governor-horizon-sweep" : ""));
  if (!c.out.empty()) ftmr::io::ensure_directory(c.out, "--out");
  if (!c.timings.empty()) ftmr::io::check_output_file(c.timings, "--timings");  // before the work

  // CSV command columns are in N when the commands are rotor thrusts (thrust_coefficient 1).
  bool thrusts = true;
  for (const ftmr::Rotor& r : airframe.rotors) thrusts = thrusts && r.thrust_coefficient == 1.0;
  std::optional<ftmr::io::ScenarioRecorders> recs;
  ftmr::ScenarioHooks hooks;
  hooks.threads = c.threads;
  hooks.shard_index = shard_k;
  hooks.shard_count = shard_n;
  hooks.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  if (!c.out.empty() && spec.kind == ftmr::ScenarioKind::kWaypoint) {
    recs.emplace(spec, thrusts ? "N" : "");
    hooks.recorders = [&recs](ftmr::VirtualControl law, bool planner) { return (*recs)(law, planner); };
  }
  const ftmr::io::WallClock clock;
  const ftmr::ScenarioReport report = [&] {
    try {
      return ftmr::run_scenario(spec, airframe, hooks);
    } catch (const std::invalid_argument& e) {  // an option the library refuses for this vehicle
      throw ftmr::io::scenario_input_error(e, p.set);
    }
  }();
  const double wall = clock.seconds();
  if (!c.out.empty()) {
    if (sweep) {
      const std::filesystem::path f = std::filesystem::path(c.out) / ftmr::io::shard_file_name("scenario", shard_k, shard_n);
      ftmr::io::write_file_atomic(f, ftmr::io::scenario_shard_jsonl(report, p, args, shard_k, shard_n));
      std::cerr << "wrote " << f.string() << "\n";
    }
    if (shard_n == 1) {
      std::vector<std::string> warnings;
      for (const auto& path :
           ftmr::io::write_scenario_files(c.out, report, recs ? &*recs : nullptr, c.record_every, &warnings))
        std::cerr << "wrote " << path.string() << "\n";
      for (const std::string& w : warnings) std::cerr << w << "\n";
    }
  }
  // Measured figures (Table 4's computation per period, an RRT* planning time): stderr and
  // --timings only, so stdout and --json are the same on every run.
  std::cerr << ftmr::io::scenario_timings_text(report);
  if (!c.timings.empty()) {
    ftmr::io::Timings t{kProg, wall, c.threads, shard_k, shard_n, -1};
    if (report.grid) t.cases = static_cast<long>(report.grid->cases.size());
    if (report.monte_carlo) t.cases = static_cast<long>(report.monte_carlo->cases.size());
    if (report.governor_comparison) {
      t.cases = static_cast<long>(report.governor_comparison->cases.size());
      t.threads = 1;  // its runs fly one after the other (scenario/scenarios.hpp)
    }
    t.computation = ftmr::io::scenario_timings_json(report);
    ftmr::io::write_timings(c.timings, t);
    std::cerr << "wrote " << c.timings << "\n";
  }
  ftmr::io::write_stdout(c.json ? ftmr::io::scenario_json(report) : ftmr::io::scenario_text(report));
  return ftmr::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate the fault scenarios of Nam et al. Section 5 (I, I-2, II, III) or a scenario file of your own"};
  ftmr::io::ScenarioCli c;
  ftmr::io::add_scenario_flags(app, c, FTMR_DATA_DIR);
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  const std::vector<std::string> args = ftmr::io::scenario_flag_args(app);  // the shard header's invocation
  return ftmr::io::run_cli(kProg, [&] { return run(c, args); });
}
