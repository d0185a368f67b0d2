#pragma once
// JSON form of the airframe report (core/report.hpp): effectiveness matrix (rows tau_x tau_y
// tau_z f_x f_y f_z, per command unit), hover-map singular values and condition number, the
// single-rotor-failure table (rotors 1-based in the JSON, as at the CLI).
#include <string>
#include <vector>

#include "ftmr/core/report.hpp"
#include "ftmr/equilibrium/airframe_summary.hpp"

namespace ftmr::io {

/// One object {"airframes_dir": dir, "airframes": [...]}, pretty-printed, newline-terminated.
std::string airframe_reports_json(const std::string& dir, const std::vector<AirframeReport>& reports);

/// The same object from the summaries of equilibrium::summarise_directory: every key above, and in
/// each single_failures entry the hover-after-failure verdict ("controllable" | "still" |
/// "spinning" | "none"), its reason, and the still- and spinning-hover margins (N, null + reason
/// when the hover does not exist).
std::string airframe_summaries_json(const std::string& dir, const std::vector<equilibrium::AirframeSummary>& summaries);

}  // namespace ftmr::io
