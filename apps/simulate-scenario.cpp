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
// progress and errors; --out DIR: per-run / per-cell CSV, time series and the summary JSON.
// Exit codes: 0 ok, 2 bad input (flag, scenario or airframe file), 1 run-time failure.
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/scenario_cli.hpp"
#include "ftmr/io/scenario_io.hpp"

namespace {

constexpr const char* kProg = "simulate-scenario";

int run(ftmr::io::ScenarioCli c) {
  const ftmr::io::ResolvedScenario resolved = ftmr::io::resolve_scenario_cli(c, FTMR_DATA_DIR);
  const ftmr::ScenarioSpec& spec = resolved.spec;
  const std::string& file = resolved.file;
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
  if (!c.out.empty()) {
    std::vector<std::string> warnings;
    for (const auto& p : ftmr::io::write_scenario_files(c.out, report, recs ? &*recs : nullptr, c.record_every, &warnings))
      std::cerr << "wrote " << p.string() << "\n";
    for (const std::string& w : warnings) std::cerr << w << "\n";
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
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
