// ftmr-merge: combines the --out directories of the shards of one sharded sweep (verify-envelope
// --shard K/N, simulate-scenario --scenario I / I-2 / III --compare-governor --shard K/N, design-tilt-angle --airframes ...
// --shard K/N) into exactly the output of the
// unsharded run: the same text or --json on stdout (byte-identical) and, with --out DIR, the same
// files. Missing or duplicate cases, shards of different sweeps, a changed input file or a
// malformed shard file are bad input (exit 2, message lists them).
// Library calls: io/shard_io.hpp (read_shard_file, check_one_sweep), then by format
// io/envelope_io.hpp (merge_envelope_shards), io/scenario_shard_io.hpp (merge_scenario_shards:
// re-runs the recorded invocation with every case replayed from the shards) or
// io/tilt_design_io.hpp (merge_tilt_shards: the airframes' rendered results). docs/sharding.md.
#include <iostream>
#include <string>
#include <vector>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/envelope_io.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/scenario_shard_io.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/io/tilt_design_io.hpp"

namespace {

constexpr const char* kProg = "ftmr-merge";

struct Cli {
  std::vector<std::string> dirs;
  std::string out;
  bool json = false;
};

int run(const Cli& c) {
  std::vector<ftmr::io::ShardFile> files;
  for (const std::string& d : c.dirs) {
    const auto paths = ftmr::io::shard_files(d);
    if (paths.empty()) throw ftmr::io::BadInput(d + ": expected <kind>_shard_K_of_N.jsonl files, got none");
    for (const auto& f : paths) files.push_back(ftmr::io::read_shard_file(f));
  }
  for (const ftmr::io::ShardFile& f : files)
    if (f.format != files.front().format)
      throw ftmr::io::BadInput(f.file.string() + ": expected a \"" + files.front().format + "\" file as " +
                               files.front().file.string() + " (one sweep per merge), got \"" + f.format + "\"");
  if (!c.out.empty()) ftmr::io::ensure_directory(c.out, "--out");
  std::cerr << kProg << ": " << files.size() << " shard files (" << files.front().format << ")\n";
  if (files.front().format == "ftmr-scenario-shard") {
    ftmr::ScenarioHooks hooks;
    hooks.progress = [](const std::string& line) { std::cerr << line << "\n"; };
    const ftmr::io::MergedScenario m = ftmr::io::merge_scenario_shards(files, FTMR_DATA_DIR, c.out, hooks);
    if (!c.out.empty()) {
      const std::filesystem::path f = std::filesystem::path(c.out) / ftmr::io::shard_file_name("scenario", 0, 1);
      ftmr::io::write_file_atomic(f, ftmr::io::scenario_shard_jsonl(m.report, m.prepared, m.args, 0, 1));
      std::cerr << "wrote " << f.string() << "\n";
      std::vector<std::string> warnings;
      for (const auto& p : ftmr::io::write_scenario_files(c.out, m.report, nullptr, 1, &warnings))
        std::cerr << "wrote " << p.string() << "\n";
      for (const std::string& w : warnings) std::cerr << w << "\n";
    }
    ftmr::io::write_stdout(c.json ? ftmr::io::scenario_json(m.report) : ftmr::io::scenario_text(m.report));
    return ftmr::io::kExitOk;
  }
  if (files.front().format == "ftmr-tilt-shard") {
    const ftmr::io::MergedTilt m = ftmr::io::merge_tilt_shards(files);
    if (!c.out.empty()) {
      const std::filesystem::path dir(c.out);
      const auto f = dir / ftmr::io::shard_file_name("tilt", 0, 1);
      ftmr::io::write_file_atomic(f, ftmr::io::tilt_shard_jsonl(m.request_json, m.total_cases, 0, 1, m.pieces));
      ftmr::io::write_file_atomic(dir / "tilt_sweeps.json", ftmr::io::tilt_list_json(m.pieces));
      std::cerr << "wrote " << f.string() << "\nwrote " << (dir / "tilt_sweeps.json").string() << "\n";
    }
    ftmr::io::write_stdout(c.json ? ftmr::io::tilt_list_json(m.pieces) : ftmr::io::tilt_list_text(m.pieces));
    return ftmr::io::kExitOk;
  }
  std::vector<ftmr::io::EnvelopeShard> shards;
  for (const ftmr::io::ShardFile& f : files) shards.push_back(ftmr::io::envelope_shard_from(f));
  const ftmr::io::MergedEnvelope m = ftmr::io::merge_envelope_shards(shards);
  std::cerr << kProg << ": " << m.report.cases.size() << " cases\n";
  if (!c.out.empty()) {
    std::vector<std::string> notes;
    for (const auto& p : ftmr::io::write_envelope_files(c.out, m.report, m.source, &notes))
      std::cerr << "wrote " << p.string() << "\n";
    for (const std::string& n : notes) std::cerr << kProg << ": " << n << "\n";
  }
  ftmr::io::write_stdout(c.json ? ftmr::io::envelope_json(m.report, m.source)
                                : ftmr::io::envelope_text(m.report, m.source));
  return ftmr::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Merge the shard outputs of a sharded sweep (verify-envelope / simulate-scenario --shard K/N --out DIR) "
               "into the unsharded result"};
  Cli c;
  app.add_option("DIR", c.dirs, "--out directories of the shards (each holds <kind>_shard_K_of_N.jsonl files)")
      ->required();
  app.add_flag("--json", c.json, "one JSON object on stdout, as the sweep's --json (default: its text summary)");
  app.add_option("--out", c.out, "write the unsharded run's files (JSON, CSV, SVG, shard file 0 of 1) here");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
