#pragma once
// The library call behind ftmr-report: for every airframe file of a directory, the core airframe
// report (core/report.hpp: effectiveness, conditioning, zero-torque hover check per single
// failure) and the hover-after-failure classification of every single failure
// (hover_after_failure.hpp: verdict controllable / still / spinning / none with margins).
#include <string>
#include <vector>

#include "ftmr/core/report.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"

namespace ftmr::equilibrium {

struct AirframeSummary {
  std::string file;                ///< path of the airframe file
  AirframeReport report;           ///< core report
  HoverAfterFailureReport hover;   ///< one case per single failure, rotor order
  /// N, the survival headline's margin threshold (survival_threshold: the options' fraction of the
  /// largest rotor thrust limit; docs/verdict-robustness.md §7).
  double survival_threshold_N = 0;
  /// check_plausibility's warnings for this file (the same the other CLIs print at load).
  std::vector<std::string> warnings;
};

/// Loads every `*.toml` in `directory` (sorted by file name), analyses it and classifies every
/// single failure. Throws std::invalid_argument naming the directory if it is not a readable
/// directory or holds no .toml file, AirframeError (naming the file) for a bad airframe file.
std::vector<AirframeSummary> summarise_directory(const std::string& directory, const ReportOptions& report = {},
                                                 const HoverAfterFailureOptions& hover = {});

}  // namespace ftmr::equilibrium
