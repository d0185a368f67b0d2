// optimise-phiPE: safest periodic equilibrium for a quadrotor that has lost one rotor.
//
// Problem (Nam et al., Remarks 4 and 5): choose the PE roll angle phi_PE that maximises the rotor
// saturation margin min_i min(F_i, F_max - F_i) at the PE over the exact allowable range
// (Ipopt and/or NLopt, cross-checked), then report the certified minimal ASMP horizon
// (eq. (29)) from phi0 to the optimum and to a user-given phi_PE, and the PSMP amplitude: the
// corrected bound (35) and the largest amplitude that keeps --margin newtons along the PSMP,
// with the travel time over --distance (F.7), or the smallest amplitude arriving within
// --travel-time. Library call: ftmr::study_failed_quadrotor (optim/failed_quad_study.hpp).
//
//   optimise-phiPE --airframe FILE [--failed-rotor k] [--phi0 deg] [--phi-pe deg]
//                  [--solver nlopt|ipopt|both] [--margin N|P%] [--distance m] [--travel-time s]
//                  [--out DIR] [--plot] [--json]
//
// stdout: the report (text, or ONE JSON object with --json); stderr: progress and errors.
// Exit codes: 0 ok, 2 bad input (file, flag, vehicle), 1 run-time failure.
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include "ftmr/core/constants.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/failed_quad_study_io.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/optim/failed_quad_study.hpp"
#include "ftmr/optim/vehicle_defaults.hpp"

namespace {

constexpr const char* kProg = "optimise-phiPE";

struct Cli {
  ftmr::io::FailedQuadStudyRequest req;
  std::string phi_pe = "optimal";  ///< --phi-pe DEG | paper | optimal
  std::string margin = "10%";      ///< --margin N | NN | P%
  std::string out_dir;
  bool plot = false;
  bool json_out = false;
};

int run(const Cli& cli) {
  using ftmr::io::BadInput;
  ftmr::io::FailedQuadStudyRequest r = cli.req;
  std::optional<ftmr::ThrustMargin> margin;
  try {
    margin = ftmr::parse_thrust_margin(cli.margin);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("--margin: ") + e.what());
  }
  r.margin_text = cli.margin;
  if (cli.phi_pe == "optimal" || cli.phi_pe == "paper") {
    r.phi_pe_source = cli.phi_pe;
    r.phi_pe_deg = cli.phi_pe == "paper" ? ftmr::rad_to_deg(ftmr::kPaperPhiPe) : 0.0;
  } else {
    size_t used = 0;
    try {
      r.phi_pe_deg = std::stod(cli.phi_pe, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != cli.phi_pe.size())
      throw BadInput("--phi-pe: expected degrees, paper (40 deg) or optimal, got '" + cli.phi_pe + "'");
    r.phi_pe_source = "given";
  }
  auto need = [](bool ok, const std::string& flag, const std::string& cond, double got) {
    if (!ok) throw BadInput(flag + ": expected " + cond + ", got " + std::to_string(got));
  };
  need(std::isfinite(r.phi0_deg) && std::abs(r.phi0_deg) < 90.0, "--phi0", "a finite |phi0| < 90 deg", r.phi0_deg);
  need(std::isfinite(r.phi_pe_deg) && std::abs(r.phi_pe_deg) < 90.0, "--phi-pe", "a finite |phi_PE| < 90 deg",
       r.phi_pe_deg);
  need(std::isfinite(r.distance) && r.distance > 0, "--distance", "a finite number > 0 m", r.distance);
  if (r.travel_time)
    need(std::isfinite(*r.travel_time) && *r.travel_time > 0, "--travel-time", "a finite number > 0 s", *r.travel_time);
  if (cli.plot && cli.out_dir.empty()) throw BadInput("--plot: needs --out DIR");

  const ftmr::Airframe airframe = ftmr::io::load_airframe_arg(r.airframe_file, "--airframe");
  ftmr::FailedQuadStudyOptions o;
  o.failed_rotor = ftmr::io::rotor_from_cli(r.failed_rotor, airframe.num_rotors(), "--failed-rotor");
  o.phi0 = ftmr::deg_to_rad(r.phi0_deg);
  o.phi_pe_user = ftmr::deg_to_rad(r.phi_pe_deg);
  o.phi_pe_user_optimal = r.phi_pe_source == "optimal";
  o.margin = margin;
  try {
    o.optimiser.solvers = ftmr::parse_phi_pe_solvers(r.solver);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("--") + e.what());
  }
  o.psmp.distance = r.distance;
  o.psmp.travel_time = r.travel_time;

  const auto report = ftmr::study_failed_quadrotor(airframe, o, [](const char* line) { std::cerr << line << "\n"; });
  const std::string who = "--airframe " + r.airframe_file + " (--failed-rotor " + std::to_string(r.failed_rotor) + ")";
  switch (report.status) {
    case ftmr::FailedQuadStudyStatus::kOk: break;
    case ftmr::FailedQuadStudyStatus::kNoFaultModel:
    case ftmr::FailedQuadStudyStatus::kCannotHover: throw BadInput(who + ": " + report.message);
    case ftmr::FailedQuadStudyStatus::kPhiPeOutsideRange:
      throw BadInput("--phi-pe: expected within the allowable range [" +
                     std::to_string(ftmr::rad_to_deg(report.optimum.range.phi_min)) + ", " +
                     std::to_string(ftmr::rad_to_deg(report.optimum.range.phi_max)) + "] deg for " + r.airframe_file +
                     " with rotor " + std::to_string(r.failed_rotor) + " lost, got " + std::to_string(r.phi_pe_deg));
  }
  r.phi_pe_deg = ftmr::rad_to_deg(report.phi_pe_user);
  r.margin = report.margin_N;
  std::cerr << "phi_PE compared with: " << r.phi_pe_deg << " deg ("
            << (r.phi_pe_source == "optimal" ? "optimal: this vehicle's optimum, no --phi-pe given"
                : r.phi_pe_source == "paper" ? "paper: Nam et al. 40 deg"
                                             : "given by --phi-pe")
            << "); PSMP margin " << report.margin_N << " N (--margin " << cli.margin
            << (margin->unit == ftmr::ThrustMargin::Unit::kFractionOfFmax ? " of F_max = " : " = ")
            << report.model.Fmax << " N per rotor" << ")\n";
  std::optional<ftmr::io::SweepFiles> files;
  if (!cli.out_dir.empty()) {
    ftmr::io::ensure_directory(cli.out_dir, "--out");  // only once the study succeeded
    files = ftmr::io::write_failed_quad_sweep(cli.out_dir, report, cli.plot);
    std::cerr << "wrote " << files->csv << "\n";
    if (!files->svg.empty()) std::cerr << "wrote " << files->svg << "\n";
    if (!files->svg_reason.empty()) std::cerr << "no SVG: " << files->svg_reason << "\n";
  }
  ftmr::io::write_stdout(cli.json_out ? ftmr::io::failed_quad_study_json(report, r, files)
                                      : ftmr::io::failed_quad_study_text(report, r));
  return ftmr::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Optimal periodic-equilibrium roll angle (Remark 4), ASMP horizon and PSMP amplitude "
      "(Remark 5) for a quadrotor that lost one rotor (Nam et al.).\n"
      "Objectives: phi_PE maximises the saturation margin min_i min(F_i, F_max - F_i) at the PE "
      "over the exact allowable range (Ipopt and NLopt, must agree to 1e-4 rad). PSMP amplitude: "
      "without --travel-time the LARGEST a satisfying the corrected bound (35) and keeping --margin "
      "N of saturation margin along the PSMP (fastest); with --travel-time the SMALLEST a whose "
      "(F.7) mean speed covers --distance in that time (most margin)."};
  Cli cli;
  auto& r = cli.req;
  app.add_option("--airframe", r.airframe_file, "airframe TOML file (e.g. data/airframes/quadrotor_paper.toml)")
      ->required();
  app.add_option("--failed-rotor", r.failed_rotor, "lost rotor, 1-based (4 = the paper's R4)")->capture_default_str();
  app.add_option("--phi0", r.phi0_deg, "roll angle at the failure [deg] (ASMP start, at rest)")->capture_default_str();
  app.add_option("--phi-pe", cli.phi_pe,
                 "phi_PE to compare with: degrees | paper (40 deg, Nam et al. Table 3) | optimal (this vehicle's "
                 "optimum)")->capture_default_str();
  app.add_option("--solver", r.solver, "nlopt | ipopt | both (cross-checked)")->capture_default_str();
  app.add_option("--margin", cli.margin,
                 "required saturation margin along the PSMP: newtons (0.5, 0.5N) or a percentage of the rotor "
                 "limit F_max (10%; the default means the same on a 30 g and a 3 kg vehicle)")->capture_default_str();
  app.add_option("--distance", r.distance, "distance to fly in the PSMP [m]")->capture_default_str();
  app.add_option("--travel-time", r.travel_time,
                 "required PSMP travel time [s] (default: none, fastest admissible amplitude)");
  app.add_option("--out", cli.out_dir, "directory for phi_pe_sweep.csv (and .svg with --plot)");
  app.add_flag("--plot", cli.plot, "also write an SVG (gnuplot) of the sweep; needs --out");
  app.add_flag("--json", cli.json_out, "print one JSON object on stdout");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] { return run(cli); });
}
