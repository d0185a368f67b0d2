#pragma once
// simulate-scenario's scenario-defining flags, shared with ftmr-merge, and the shard files of the
// scenario sweeps (I hover Monte Carlo, I-2 grid; issue 10 part 2, docs/sharding.md).
//
// A scenario shard (io/shard_io.hpp layer, prefix "scenario") records the INVOCATION, not the
// set-up: the header holds the scenario-defining flags as typed (scenario_flag_args: every
// option of the group kScenarioFlagGroup that was given), the digests of the files they read
// (scenario file, airframe, authors' grid) and the number of cases; a case line holds the raw
// figures of one run / cell (ScenarioCase, scenario/scenarios.hpp), doubles that read back bit
// for bit. ftmr-merge parses the same flags again, prepares the same spec, and runs the scenario
// with ScenarioHooks::replay supplying every case from the shards: the report, and so the text,
// the JSON and the files, are those of the unsharded run (same code path, same numbers).
//   {"format":"ftmr-scenario-shard","version":1,"scenario":"I-2","kind":"grid","args":[...],
//    "inputs":{"scenario_file":{"path":...,"digest":...},...},"total_cases":n,"shard":{...},"cases":m}
//   {"case":i,"runs":[{...RunFigures...},...],"flags":[...]}
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/io/scenario_io.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/scenario/scenario.hpp"

namespace ftmr::io {

/// The CLI11 group of the flags that define a scenario (recorded in a shard header).
inline constexpr const char* kScenarioFlagGroup = "Scenario";

/// The scenario-defining flags as typed.
struct ScenarioCli {
  std::optional<std::string> scenario, scenario_file;
  ScenarioOverrides set;
  std::string upstream;               ///< --upstream (the caller sets the default)
  std::optional<std::string> phi_pe;  ///< --phi-pe DEG | paper | optimal
};

/// Adds the scenario-defining flags (group kScenarioFlagGroup) to `app`, bound to `c`.
void add_scenario_flags(CLI::App& app, ScenarioCli& c);

/// The given options of `app` in group kScenarioFlagGroup as an argument list ("--name=value" as
/// typed, a flag as "--name=true"), in the order of the options' definition.
std::vector<std::string> scenario_flag_args(const CLI::App& app);

/// The spec and airframe of the flags: the scenario file (or data_dir/scenarios/<name>.toml),
/// the overrides, validation and the work limits (`with_out`: time series are kept). BadInput
/// naming the flag or file.
struct PreparedScenario {
  std::string file;  ///< the scenario file read
  ScenarioOverrides set;  ///< the overrides as applied (--phi-pe, --upstream filled in)
  ScenarioSpec spec;
  Airframe airframe;
};
PreparedScenario prepare_scenario(ScenarioCli c, const std::string& data_dir, bool with_out);

/// True for the sweeps that shard: scenario I (hover Monte Carlo) and I-2 (grid).
bool scenario_shards(const ScenarioSpec& spec);

/// The shard file of a sweep report (I or I-2) run with `args` (scenario_flag_args) from the
/// file `p.file`.
std::string scenario_shard_jsonl(const ScenarioReport& r, const PreparedScenario& p,
                                 const std::vector<std::string>& args, int shard_index, int shard_count);

/// The merge of scenario shard files (read_shard_file, format "ftmr-scenario-shard"): checks one
/// sweep and every case once (check_one_sweep), re-prepares the spec from the recorded flags
/// (parsed by a CLI::App built with add_scenario_flags and `default_upstream`), checks the input
/// digests and replays the cases. BadInput naming the file and key, or the changed input.
struct MergedScenario {
  PreparedScenario prepared;
  std::vector<std::string> args;
  ScenarioReport report;
};
MergedScenario merge_scenario_shards(const std::vector<ShardFile>& shards, const std::string& data_dir,
                                     const std::string& default_upstream, bool with_out,
                                     const ScenarioHooks& hooks = {});

}  // namespace ftmr::io
