// ftmr-report: for every airframe preset (*.toml in a directory) one JSON object with the
// 6 x n effectiveness matrix (rows tau_x tau_y tau_z f_x f_y f_z, per command unit), the singular
// values and condition number of the 4 x n hover map [tau; f_z], and a single-rotor-failure table
// (ranks, smallest singular value, whether zero-torque hover at m g is attainable within the
// command limits, and the hover-after-failure verdict controllable / still / spinning / none with
// its margins). Library call: ftmr::equilibrium::summarise_directory (core/report.hpp +
// equilibrium/hover_after_failure.hpp); JSON: ftmr::io.
//
//   ftmr-report [--airframes DIR] [--out FILE] [--position-error-mm MM] [--axis-error-deg DEG]
//               [--survival-margin-percent P]
// Each single failure is also put in a survival class (survived / boundary / fragile / lost,
// docs/verdict-robustness.md §7) with the margin threshold P % of the largest rotor thrust limit.
// Exit codes: 0 ok, 2 bad input (directory, airframe file), 1 run-time failure (writing).
#include <cmath>
#include <iostream>
#include <string>

#include "ftmr/core/constants.hpp"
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
  double position_error_mm = 5.0, axis_error_deg = 1.0, survival_percent = 1.0;  // CLI units; SI below
  app.add_option("--position-error-mm", position_error_mm,
                 "geometry-error box of the fragility analysis: each rotor position coordinate +- this [mm]")
      ->capture_default_str();
  app.add_option("--axis-error-deg", axis_error_deg, "geometry-error box: each rotor axis tilt +- this [deg]")
      ->capture_default_str();
  app.add_option("--survival-margin-percent", survival_percent,
                 "a single failure counts as survived only with a margin above this % of the largest rotor thrust "
                 "limit (and not fragile); at or below it: boundary")
      ->capture_default_str();
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] {
    if (!out_path.empty()) ftmr::io::check_output_file(out_path, "--out");  // before minutes of work
    using ftmr::io::BadInput;
    if (!(std::isfinite(position_error_mm) && position_error_mm >= 0 && position_error_mm <= 100))
      throw BadInput("--position-error-mm: expected a number in [0, 100] mm, got " + std::to_string(position_error_mm));
    if (!(std::isfinite(axis_error_deg) && axis_error_deg >= 0 && axis_error_deg <= 10))
      throw BadInput("--axis-error-deg: expected a number in [0, 10] deg, got " + std::to_string(axis_error_deg));
    if (!(std::isfinite(survival_percent) && survival_percent >= 0 && survival_percent <= 50))
      throw BadInput("--survival-margin-percent: expected a number in [0, 50] %, got " + std::to_string(survival_percent));
    ftmr::equilibrium::HoverAfterFailureOptions ho;
    ho.robustness.position_error = position_error_mm * 1e-3;
    ho.robustness.axis_error = ftmr::deg_to_rad(axis_error_deg);
    ho.robustness.survival_margin_fraction = survival_percent / 100.0;
    const auto reports = ftmr::equilibrium::summarise_directory(dir, {}, ho);  // std::invalid_argument -> exit 2
    for (const auto& r : reports)
      for (const std::string& w : r.warnings) std::cerr << "warning: " << r.file << ": " << w << "\n";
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
