#pragma once
// The shard files of the scenario sweeps (I hover Monte Carlo, I-2 grid, III governor comparison;
// docs/sharding.md).
//
// A scenario shard (io/shard_io.hpp layer, prefix "scenario") records the INVOCATION, not the
// set-up: the header holds the scenario-defining flags as typed (scenario_flag_args), the digests of the files they read
// (scenario file, airframe, authors' grid) and the number of cases; a case line holds the raw
// figures of one run / cell (ScenarioCase, scenario/scenarios.hpp), doubles that read back bit
// for bit. ftmr-merge parses the same flags again, prepares the same spec, and runs the scenario
// with ScenarioHooks::replay supplying every case from the shards: the report, and so the text,
// the JSON and the files, are those of the unsharded run (same code path, same numbers).
//   {"format":"ftmr-scenario-shard","version":1,"scenario":"I-2","kind":"grid","args":[...],
//    "inputs":{"scenario_file":{"path":...,"digest":...},...},"total_cases":n,"shard":{...},"cases":m}
//   {"case":i,"runs":[{...RunFigures...},...],"flags":[...]}
//   III: {"case":k,"runs":[],"flags":[],"comparison":[{"run":k,"figures":{...},...},{...}]}
//   (planner run k, governor run k, without their measured computation: never in a shard file)
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/io/scenario_cli.hpp"
#include "ftmr/io/scenario_io.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/scenario/scenario.hpp"

namespace ftmr::io {

/// The flags of `app` (io/scenario_cli.hpp add_scenario_flags) that define the scenario, as
/// given: "--name=value" (a flag "--name=true"), in the order of their definition; not the flags
/// of how it runs or where it writes (--out, --json, --threads, --record-every, --shard, --timings).
std::vector<std::string> scenario_flag_args(const CLI::App& app);

/// The scenario of the parsed flags (resolve_scenario_cli) with its airframe loaded and the
/// overrides as applied (for scenario_input_error). BadInput naming the flag or file.
struct PreparedScenario {
  std::string file;       ///< the scenario file read
  ScenarioOverrides set;  ///< the overrides as applied (--phi-pe, --upstream filled in)
  ScenarioSpec spec;
  Airframe airframe;
};
PreparedScenario prepare_scenario(const ScenarioCli& c, const std::string& data_dir);

/// True for the sweeps that shard: scenario I (hover Monte Carlo), I-2 (grid) and the governor
/// comparison of III (--compare-governor, without a horizon sweep).
bool scenario_shards(const ScenarioSpec& spec);

/// The shard file of a sweep report (I or I-2) run with `args` (scenario_flag_args) from the
/// file `p.file`.
std::string scenario_shard_jsonl(const ScenarioReport& r, const PreparedScenario& p,
                                 const std::vector<std::string>& args, int shard_index, int shard_count);

/// The merge of scenario shard files (read_shard_file, format "ftmr-scenario-shard"): checks one
/// sweep and every case once (check_one_sweep), re-prepares the spec from the recorded flags
/// (parsed by a CLI::App built with add_scenario_flags), checks the input
/// digests and replays the cases. `out` is the merge's --out (the work limits count the files
/// it keeps). BadInput naming the file and key, or the changed input.
struct MergedScenario {
  PreparedScenario prepared;
  std::vector<std::string> args;
  ScenarioReport report;
};
MergedScenario merge_scenario_shards(const std::vector<ShardFile>& shards, const std::string& data_dir,
                                     const std::string& out, const ScenarioHooks& hooks = {});

}  // namespace ftmr::io
