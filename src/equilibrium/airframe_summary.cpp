#include "ftmr/equilibrium/airframe_summary.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr::equilibrium {

std::vector<AirframeSummary> summarise_directory(const std::string& directory, const ReportOptions& ro,
                                                 const HoverAfterFailureOptions& ho) {
  namespace fs = std::filesystem;
  ValidateOrThrow(ho, "HoverAfterFailureOptions");
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
    throw std::invalid_argument("airframes directory \"" + directory + "\": not a readable directory");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(directory, ec))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  if (ec) throw std::invalid_argument("airframes directory \"" + directory + "\": " + ec.message());
  if (files.empty()) throw std::invalid_argument("airframes directory \"" + directory + "\": no *.toml file");
  std::sort(files.begin(), files.end());
  std::vector<AirframeSummary> out;
  for (const fs::path& f : files) {
    const Airframe a = load_airframe(f.string());
    AirframeSummary s;
    s.file = f.string();
    s.report = analyse_airframe(a, ro);
    s.hover = hover_after_failure(a, failure_sets(a.num_rotors(), 1), ho);
    s.survival_threshold_N = survival_threshold(a, ho.robustness);
    s.warnings = check_plausibility(a).warnings;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace ftmr::equilibrium
