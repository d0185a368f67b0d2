// ftmr-merge: combines the --out directories of the shards of one sharded sweep (verify-envelope
// --shard K/N) into exactly the output of the unsharded run: the same text or --json on stdout
// (byte-identical) and, with --out DIR, the same files. Missing or duplicate cases, shards of
// different sweeps or a malformed shard file are bad input (exit 2, message lists them).
// Library calls: io/envelope_io.hpp (read_envelope_shard, merge_envelope_shards) and
// ftmr::assemble_envelope (scenario/envelope.hpp). docs/sharding.md.
#include <iostream>
#include <string>
#include <vector>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/envelope_io.hpp"
#include "ftmr/io/output.hpp"

namespace {

constexpr const char* kProg = "ftmr-merge";

struct Cli {
  std::vector<std::string> dirs;
  std::string out;
  bool json = false;
};

int run(const Cli& c) {
  std::vector<ftmr::io::EnvelopeShard> shards;
  for (const std::string& d : c.dirs) {
    const auto files = ftmr::io::envelope_shard_files(d);
    if (files.empty()) throw ftmr::io::BadInput(d + ": expected envelope_shard_K_of_N.jsonl files, got none");
    for (const auto& f : files) shards.push_back(ftmr::io::read_envelope_shard(f));
  }
  const ftmr::io::MergedEnvelope m = ftmr::io::merge_envelope_shards(shards);
  std::cerr << kProg << ": " << m.files << " shard files, " << m.report.cases.size() << " cases\n";
  if (!c.out.empty()) {
    ftmr::io::ensure_directory(c.out, "--out");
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
  CLI::App app{"Merge the shard outputs of a sharded sweep (verify-envelope --shard K/N --out DIR) into the unsharded result"};
  Cli c;
  app.add_option("DIR", c.dirs, "--out directories of the shards (each holds envelope_shard_K_of_N.jsonl files)")
      ->required();
  app.add_flag("--json", c.json, "one JSON object on stdout, as verify-envelope --json (default: its text summary)");
  app.add_option("--out", c.out, "write the unsharded run's files (JSON, CSV, SVG, shard file 0 of 1) here");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
