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

}  // namespace ftmr::io
