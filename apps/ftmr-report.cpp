// ftmr-report: for every airframe preset (*.toml in a directory) one JSON object with the
// 6 x n effectiveness matrix (rows tau_x tau_y tau_z f_x f_y f_z, per command unit), the singular
// values and condition number of the 4 x n hover map [tau; f_z], and a single-rotor-failure table
// (ranks, smallest singular value, whether zero-torque hover at m g is attainable within the
// command limits, and the hover-after-failure verdict controllable / still / spinning / none with
// its margins). Library call: ftmr::equilibrium::summarise_directory (core/report.hpp +
// equilibrium/hover_after_failure.hpp); JSON: ftmr::io.
//
//   ftmr-report [--airframes DIR] [--out FILE]
// Exit codes: 0 ok, 2 bad input (directory, airframe file), 1 run-time failure (writing).
#include <iostream>
#include <string>

#include "ftmr/equilibrium/airframe_summary.hpp"
#include "ftmr/io/airframe_report_io.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/output.hpp"

int main(int argc, char** argv) {
  constexpr const char* kProg = "ftmr-report";
  CLI::App app{"Summarise airframe presets: effectiveness, conditioning, single-rotor-failure hover "
               "(zero-torque check and the hover-after-failure verdict)"};
  std::string dir = std::string(FTMR_DATA_DIR) + "/airframes";
  std::string out_path;
  app.add_option("--airframes", dir, "directory of airframe *.toml files")->capture_default_str();
  app.add_option("--out", out_path, "write the JSON here (atomically) instead of stdout");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] {
    if (!out_path.empty()) ftmr::io::check_output_file(out_path, "--out");  // before minutes of work
    const auto reports = ftmr::equilibrium::summarise_directory(dir);  // std::invalid_argument -> exit 2
    const std::string text = ftmr::io::airframe_summaries_json(dir, reports);
    if (out_path.empty()) {
      ftmr::io::write_stdout(text);
    } else {
      ftmr::io::write_file_atomic(out_path, text);
      std::cerr << kProg << ": wrote " << reports.size() << " airframes to " << out_path << "\n";
    }
    return ftmr::io::kExitOk;
  });
}
