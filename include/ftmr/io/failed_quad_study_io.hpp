#pragma once
// Output of the failed-quadrotor study (optim/failed_quad_study.hpp): JSON, the text report, the
// phi_PE sweep CSV and its SVG (cf. Nam et al. Fig. 5). Degrees and 1-based rotors here.
#include <filesystem>
#include <optional>
#include <string>

#include "ftmr/io/gnuplot.hpp"
#include "ftmr/optim/failed_quad_study.hpp"

namespace ftmr::io {

/// The request as typed at the CLI (echoed verbatim in the JSON).
struct FailedQuadStudyRequest {
  std::string airframe_file;
  int failed_rotor = 4;  ///< 1-based
  double phi0_deg = 20.0;
  double phi_pe_deg = 40.0;  ///< the phi_PE compared with (set from the study when phi_pe_source is "optimal")
  std::string phi_pe_source = "given";  ///< given | paper | optimal (--phi-pe DEG | paper | optimal)
  std::string solver = "both";
  double margin = 1.0;   ///< N (set from the study when margin_text is given)
  std::string margin_text;  ///< --margin as typed ("10%", "0.5N"); empty = `margin` N
  double distance = 10.0;  ///< m
  std::optional<double> travel_time;  ///< s
};

/// Files written by write_failed_quad_sweep (paths as given; svg empty if not written).
struct SweepFiles {
  std::string csv;
  std::string svg;
  std::string svg_reason;  ///< why no SVG, when plotting was asked for
};

std::string failed_quad_study_json(const FailedQuadStudyReport& r, const FailedQuadStudyRequest& req,
                                   const std::optional<SweepFiles>& files);
std::string failed_quad_study_text(const FailedQuadStudyReport& r, const FailedQuadStudyRequest& req);

/// phi_pe_sweep.csv (and phi_pe_sweep.svg when `plot`) in `dir`, each written atomically.
SweepFiles write_failed_quad_sweep(const std::filesystem::path& dir, const FailedQuadStudyReport& r, bool plot);

}  // namespace ftmr::io
