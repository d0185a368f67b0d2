#pragma once
// One self-contained HTML report of a results folder (README command 1 writes out/report.html).
// No network: CSS inline, every plot an inline data: URI (SVG as an <img>, so nothing in a plot
// can run), and every JSON input embedded verbatim in a <script type="application/json"> block
// (with "</" written "<\/" so no input can close the block). Headline verdicts first (per preset:
// which single failures it survives and how; the tilt design; the optimal phi_PE and its margin;
// scenario figures beside the paper's; recovery envelopes), then the details.
//
// Inputs are the files the CLIs write (docs/commands.md, command 1); each is optional and a
// missing one is listed as "not in this folder" instead of being guessed.
#include <optional>
#include <string>
#include <vector>

namespace ftmr::io {

/// One input file: its path (for messages and the report) and its bytes.
struct ReportFile {
  std::string path;
  std::string text;
};

/// What the report is made of. Every member is optional.
struct HtmlReportInputs {
  std::string title = "ftmr report";
  std::optional<ReportFile> airframes;    ///< ftmr-report JSON (report.json)
  std::optional<ReportFile> hover;        ///< hover-after-failure JSON (hover.json)
  std::optional<ReportFile> tilt;         ///< design-tilt-angle --json (tilt.json)
  std::optional<ReportFile> phi_pe;       ///< optimise-phiPE --json (phipe.json)
  std::vector<ReportFile> scenarios;      ///< simulate-scenario --json (scenario_*.json)
  std::vector<ReportFile> envelopes;      ///< verify-envelope --json (envelope*.json)
  std::vector<ReportFile> plots;          ///< SVG files, shown in the details
};

/// The HTML text. Throws BadInput (io/errors.hpp) naming the file if a JSON input does not parse.
std::string render_html_report(const HtmlReportInputs& in);

/// Reads the known files of a results folder `dir` (report.json, hover.json, tilt.json,
/// phipe.json, scenario_*.json, envelope*.json, and the SVGs of tilt/,
/// phipe/, envelope/), each at most 64 MiB; missing files are left out. Throws BadInput if `dir`
/// is not a directory or holds none of the result files (an empty report is never written).
HtmlReportInputs read_results_folder(const std::string& dir);

}  // namespace ftmr::io
