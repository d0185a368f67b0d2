#pragma once
// The command line of simulate-scenario (apps/simulate-scenario.cpp): its flags (CLI11) and the
// resolution of what was typed into the ScenarioSpec to run, in one place so the app's main stays
// thin and the fuzz target tests/fuzz/fuzz_scenario_cli.cpp parses exactly what a user's command
// line reaches. Degrees and 1-based numbers as typed; the library sees SI and radians.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "ftmr/io/scenario_io.hpp"
#include "ftmr/scenario/spec.hpp"

namespace ftmr::io {

/// What the flags of simulate-scenario hold after parsing.
struct ScenarioCli {
  std::optional<std::string> scenario, scenario_file;  ///< --scenario NAME | --scenario-file FILE
  ScenarioOverrides set;                               ///< every flag that overrides the file
  std::string upstream;                                ///< --upstream (default: the data dir's copy)
  std::string out;                                     ///< --out DIR (none if empty)
  bool json = false;                                   ///< --json
  int threads = 2;                                     ///< --threads 1..kMaxThreads
  int record_every = 10;                               ///< --record-every >= 1
  std::optional<std::string> phi_pe;                   ///< --phi-pe DEG | paper | optimal
  std::string shard = "0/1";                           ///< --shard K/N (I, I-2, III --compare-governor; docs/sharding.md)
  std::string timings;                                 ///< --timings FILE (wall clock, never in stdout)
  /// Not a flag: ftmr-merge replays every case from the shards (the work limits then count what
  /// the merge holds, not what the shards flew; scenario/work.hpp WorkShare).
  bool replayed = false;
};

/// Adds every flag of simulate-scenario to `app`, bound to `c`. `data_dir` is the folder of the
/// shipped data (data/: scenarios/, reference/), used for the defaults named in the help.
void add_scenario_flags(CLI::App& app, ScenarioCli& c, const std::string& data_dir);

/// The scenario the parsed flags describe: the shipped data/scenarios/<name>.toml (or the user's
/// --scenario-file) with every flag applied, validated, and within the work limits of
/// scenario/work.hpp for the share of --shard (or, with c.replayed, of a merge). Opens the scenario file only (not the airframe). Throws BadInput naming the
/// flag (or file:line: key) and the violated condition.
struct ResolvedScenario {
  ScenarioSpec spec;
  std::string file;  ///< the scenario file read
};
ResolvedScenario resolve_scenario_cli(ScenarioCli c, const std::string& data_dir);

}  // namespace ftmr::io
