// ftmr-html-report: one self-contained HTML page (no network: inline CSS, plots as data: URIs, the
// raw JSON embedded) from a results folder written by the other CLIs (README command 1: out/).
// Library call: ftmr::io::read_results_folder + render_html_report (io/html_report.hpp).
//
//   ftmr-html-report [--in DIR] [--out FILE]      (default: out/ -> out/report.html)
// Exit codes: 0 ok, 2 bad input (not a folder, a JSON file that does not parse), 1 run-time failure.
#include <iostream>
#include <string>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/html_report.hpp"
#include "ftmr/io/output.hpp"

int main(int argc, char** argv) {
  constexpr const char* kProg = "ftmr-html-report";
  CLI::App app{"Write one self-contained HTML report of a results folder (headline verdicts first, then details)"};
  std::string in_dir = "out", out_path;
  app.add_option("--in", in_dir, "results folder (report.json, hover.json, tilt.json, phipe.json, scenario_*.json, "
                                 "envelope*.json, tilt/ phipe/ envelope/ SVGs)")
      ->capture_default_str();
  app.add_option("--out", out_path, "HTML file to write atomically (default: <in>/report.html)");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] {
    const ftmr::io::HtmlReportInputs inputs = ftmr::io::read_results_folder(in_dir);
    const std::string html = ftmr::io::render_html_report(inputs);
    const std::string target = out_path.empty() ? in_dir + "/report.html" : out_path;
    ftmr::io::write_file_atomic(target, html);
    std::cerr << kProg << ": wrote " << target << " (" << html.size() << " bytes; " << inputs.scenarios.size()
              << " scenario and " << inputs.envelopes.size() << " envelope files, " << inputs.plots.size()
              << " plots)\n";
    return ftmr::io::kExitOk;
  });
}
