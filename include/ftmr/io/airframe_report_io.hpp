#pragma once
// JSON form of the airframe report (core/report.hpp): effectiveness matrix (rows tau_x tau_y
// tau_z f_x f_y f_z, per command unit), hover-map singular values and condition number, the
// single-rotor-failure table (rotors 1-based in the JSON, as at the CLI).
#include <string>
#include <vector>

#include "ftmr/core/report.hpp"

namespace ftmr::io {

/// One object {"airframes_dir": dir, "airframes": [...]}, pretty-printed, newline-terminated.
std::string airframe_reports_json(const std::string& dir, const std::vector<AirframeReport>& reports);

}  // namespace ftmr::io
