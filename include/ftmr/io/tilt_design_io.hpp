#pragma once
// Output of the tilt-design study (analysis/tilt_design.hpp): JSON, CSV curves, the text table and
// the SVG figures (cf. Giribet et al. Figs. 4-6). Angles in degrees here (the CLI boundary);
// rotors 1-based.
#include <filesystem>
#include <string>
#include <vector>

#include "ftmr/analysis/tilt_design.hpp"
#include "ftmr/core/airframe.hpp"
#include "ftmr/io/gnuplot.hpp"
#include "ftmr/io/shard_io.hpp"

namespace ftmr::io {

/// What the user asked for, echoed as typed (degrees, file name) so the JSON repeats the request
/// exactly rather than a radian round trip of it.
struct TiltDesignRequest {
  std::string airframe_file;
  double theta_min_deg = 60.0;
  double theta_max_deg = 120.0;
  double step_deg = 0.5;
};

std::string tilt_design_json(const analysis::TiltDesignReport& r, const Airframe& airframe, const TiltDesignRequest& req);
std::string tilt_design_csv(const analysis::TiltDesignReport& r, const Airframe& airframe);
std::string tilt_design_table(const analysis::TiltDesignReport& r, const Airframe& airframe);

struct NamedPlot {
  std::string file;  ///< e.g. "f_theta.svg"
  PlotReport report;
};
/// The four figures from the CSV curves, each written atomically into `dir`.
std::vector<NamedPlot> write_tilt_design_plots(const std::filesystem::path& dir, const analysis::TiltDesignReport& r,
                                               const Airframe& airframe);

// ------------------------------------------------------------------------- a list of airframes
// design-tilt-angle --airframes F... (docs/sharding.md): case i is airframe i of
// the list, studied alone with the same options; its result is kept as its rendered single-airframe
// outputs (tilt_design_json, tilt_design_table), so a shard line carries exactly what the
// unsharded run prints for it. Shard file "tilt_shard_K_of_N.jsonl" (io/shard_io.hpp layer):
//   {"format":"ftmr-tilt-shard","version":1,"request":{...options, airframes [{path, digest}]},
//    "total_cases":n,"shard":{...},"cases":m}
//   {"case":i,"airframe":path,"json":"<tilt_design_json>","text":"<tilt_design_table>"}

/// One airframe's rendered result.
struct TiltListPiece {
  long index = 0;
  std::string airframe_file;
  std::string json;  ///< tilt_design_json of it
  std::string text;  ///< tilt_design_table of it
};

/// The list run's --json: {"tool":"design-tilt-angle","airframes":[<each piece's JSON object>]}.
std::string tilt_list_json(const std::vector<TiltListPiece>& pieces);
/// The list run's text: per piece "== airframe <i>: <file> ==" then its table.
std::string tilt_list_text(const std::vector<TiltListPiece>& pieces);

/// The shard file; `request_json` is the compact JSON of the options (with the airframes and
/// their digests), equal for every shard of one sweep.
std::string tilt_shard_jsonl(const std::string& request_json, long total_cases, int shard_index, int shard_count,
                             const std::vector<TiltListPiece>& pieces);
/// The request object of the shard header: the options as typed and the airframes with their digests.
std::string tilt_request_json(const TiltDesignRequest& req, const std::vector<std::string>& airframes, double qmax,
                              const std::string& failed, bool torque_plus_thrust);

/// The pieces of shard files of format "ftmr-tilt-shard" (check_one_sweep: one sweep, every case
/// once), by increasing case; BadInput naming the file, line and key otherwise.
struct MergedTilt {
  std::string request_json;
  long total_cases = 0;
  std::vector<TiltListPiece> pieces;
};
MergedTilt merge_tilt_shards(const std::vector<ShardFile>& shards);

}  // namespace ftmr::io
