#pragma once
// The recovery-envelope CLI edge (apps/verify-envelope.cpp, apps/ftmr-merge.cpp): flags ->
// EnvelopeOptions (scenario/envelope.hpp), and the report as JSON, text, CSV, SVG heat maps and
// the JSON Lines shard file that ftmr-merge combines. Degrees at this boundary; never NaN in the
// JSON (null + a reason in "null_reasons"); no wall-clock figure in any of these outputs, so
// two runs of one sweep are byte-identical (docs/envelope.md).
//
// Shard file (one per run, named envelope_shard_file(K, N)): JSON Lines, line 1 the header
//   {"format":"ftmr-envelope-shard","version":3,"airframe":{...},"options":{...},"layout":{...},
//    "shard":{"index":K,"count":N},"cases":<cases in this file>}
// with the options in SI / radians as doubles that round-trip exactly, then one line per case
//   {"case":i,"certificates":[...per phi_PE...],"runs":[[...per phi_PE...] per controller]}.
// ftmr-merge reads the shards back into EnvelopeCase values bit for bit and prints what the
// unsharded run prints, from the same functions.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/io/errors.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/scenario/envelope.hpp"

namespace ftmr::io {

/// Flags of verify-envelope as typed (degrees; rotor 1-based; shard "K/N").
struct EnvelopeArgs {
  std::string airframe;                    ///< --airframe
  long long failed_rotor = 0;              ///< --failed-rotor (1-based)
  std::vector<double> phi0_range_deg;      ///< --phi0-range LO HI
  std::vector<double> theta0_range_deg;    ///< --theta0-range LO HI
  std::optional<double> step_deg;          ///< --step
  std::string controller = "all";          ///< --controller PD | SMC | BSC | all
  std::string setup = "ftmr";              ///< --setup ftmr (every vehicle value derived) | paper
  std::vector<std::string> phi_pe;         ///< --phi-pe DEG... | paper | optimal (empty: the setup's)
  std::string shard = "0/1";               ///< --shard K/N (0 <= K < N)
  std::string gains;                       ///< --gains paper | code (empty: the setup's)
  std::string thrust_allocation;           ///< --thrust-allocation unclipped | limit_aware | derived
  std::string bsc_filter;                  ///< --bsc-filter spin_scaled | code | RAD_S
  std::optional<double> dt;                ///< --dt (s)
  std::optional<double> duration;          ///< --duration (s)
  std::optional<double> pe_tolerance_deg;  ///< --pe-tolerance
  std::vector<double> rates_deg_s;         ///< --rates P Q R (deg/s, frame P)
  std::optional<double> vz0;               ///< --vz0 (m/s)
  std::optional<double> z0;                ///< --z0 (m)
  bool replan = false;                     ///< --replan
  bool full_duration = false;              ///< --full-duration (no early end)
  std::optional<double> hold_periods;      ///< --hold-periods (PE periods of the early end)
  std::optional<double> uncertainty_mass;     ///< --uncertainty-mass (fraction)
  std::optional<double> uncertainty_inertia;  ///< --uncertainty-inertia (fraction)
  std::optional<double> uncertainty_thrust;   ///< --uncertainty-thrust (fraction of F_max)
  std::optional<int> draws;                   ///< --draws (per cell)
  std::optional<std::uint64_t> seed;          ///< --seed (of the draws)
};

/// The options of `a` for `airframe`, its vehicle values resolved (resolve_envelope_values,
/// scenario/vehicle_values.hpp: --setup ftmr derives phi_PE, allocation, SMC gains and BSC filter
/// for this airframe and rotor, --setup paper takes the paper's; a flag overrides its value);
/// BadInput naming the flag and the violated condition.
EnvelopeOptions envelope_options_from_args(const EnvelopeArgs& a, const Airframe& airframe);

/// The work-limit names of the CLI flags (--step, --phi0-range / --theta0-range, --dt, --duration).
EnvelopeKeyNames envelope_key_names();

/// Where the sweep's vehicle came from (printed in every output and kept in the shard header).
struct EnvelopeSource {
  std::string airframe_file;  ///< as given to --airframe
  std::string airframe_name;  ///< Airframe::name
};

/// The JSON object of --json (pretty-printed, trailing newline): settings, summary per
/// controller, and `cells`: one record per (case, controller) in case order.
std::string envelope_json(const EnvelopeReport& r, const EnvelopeSource& src);
/// One line per vehicle value (phi_PE, allocation, SMC gains, BSC filter): the value, its source
/// and why (stderr of verify-envelope, and the text summary).
std::vector<std::string> envelope_value_lines(const EnvelopeOptions& o);
/// The text summary (stdout without --json).
std::string envelope_text(const EnvelopeReport& r, const EnvelopeSource& src);
/// One CSV row per (case, controller).
std::string envelope_csv(const EnvelopeReport& r);

/// "envelope_shard_<K>_of_<N>.jsonl".
std::string envelope_shard_file(int shard_index, int shard_count);
/// The shard file of `r` (header line + one line per case).
std::string envelope_shard_jsonl(const EnvelopeReport& r, const EnvelopeSource& src);

/// A shard file read back.
struct EnvelopeShard {
  ShardFile raw;               ///< the file as read (io/shard_io.hpp)
  EnvelopeSource source;
  EnvelopeReport layout;       ///< envelope_grid of the header (options with this file's shard)
  std::vector<EnvelopeCase> cases;
};
/// Reads a shard file; BadInput "<file>:<line>: <key>: expected ..." for anything malformed.
EnvelopeShard read_envelope_shard(const std::filesystem::path& file);
/// The envelope shard of a shard file read by read_shard_file (format "ftmr-envelope-shard").
EnvelopeShard envelope_shard_from(const ShardFile& file);

/// The shard files (envelope_shard_*_of_*.jsonl) in `dir`, sorted by name; BadInput if `dir` is
/// not a directory.
std::vector<std::filesystem::path> envelope_shard_files(const std::filesystem::path& dir);

/// Merges shards of one sweep into the unsharded report: BadInput when the headers differ (not
/// one sweep), the shard counts differ, or cases are missing / duplicated (message lists them).
struct MergedEnvelope {
  EnvelopeSource source;
  EnvelopeReport report;  ///< options.shard_index 0, shard_count 1
  int files = 0;
};
MergedEnvelope merge_envelope_shards(const std::vector<EnvelopeShard>& shards);

/// Writes the files of `r` into `dir` (each atomically): always the shard file; for an unsharded
/// report (shard_count 1) also envelope.json (= envelope_json), envelope.csv and the heat maps
/// envelope_<law>.svg (skipped with a line in `notes` when gnuplot is missing or fails).
/// Returns the paths written.
std::vector<std::filesystem::path> write_envelope_files(const std::filesystem::path& dir, const EnvelopeReport& r,
                                                        const EnvelopeSource& src, std::vector<std::string>* notes);

}  // namespace ftmr::io
