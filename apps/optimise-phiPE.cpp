// optimise-phiPE: safest periodic equilibrium for a quadrotor that has lost one rotor.
//
// Problem (Nam et al., Remarks 4 and 5): choose the PE roll angle phi_PE that maximises the rotor
// saturation margin min_i min(F_i, F_max - F_i) at the PE over the exact allowable range
// (optim/phi_pe_optimiser.hpp; Ipopt and/or NLopt, cross-checked), then report the certified
// minimal ASMP horizon (eq. (29)) from phi0 to the optimum and to a user-given phi_PE, and the
// PSMP amplitude: the corrected bound (35) and the largest amplitude that keeps --margin newtons
// along the PSMP reference (optim/psmp_amplitude.hpp), with the travel time over --distance
// (F.7), or the smallest amplitude arriving within --travel-time.
//
//   optimise-phiPE --airframe FILE [--failed-rotor k] [--phi0 deg] [--phi-pe deg]
//                  [--solver nlopt|ipopt|both] [--margin N] [--distance m] [--travel-time s]
//                  [--out DIR] [--plot] [--json]
//
// stdout: the report (text, or ONE JSON object with --json); stderr: progress and errors.
// Exit 0 on success, 2 on bad input (file, flag, vehicle), 1 on an unexpected error.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/optim/psmp_amplitude.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Cli {
  std::string airframe;
  int failed_rotor = 4;  // 1-based; 4 = the paper's R4 in the quadrotor_paper preset
  double phi0_deg = 20.0;
  double phi_pe_deg = 40.0;
  std::string solver = "both";
  double margin = 1.0;
  double distance = 10.0;
  std::optional<double> travel_time;
  std::string out_dir;
  bool plot = false;
  bool json_out = false;
};

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

const char* model_status_name(ftmr::QuadFaultModelStatus s) {
  switch (s) {
    case ftmr::QuadFaultModelStatus::kOk: return "ok";
    case ftmr::QuadFaultModelStatus::kNotSymmetricQuadrotor: return "not a symmetric quadrotor";
    case ftmr::QuadFaultModelStatus::kNoSuchRotor: return "no such rotor";
    case ftmr::QuadFaultModelStatus::kCannotHover: return "cannot hover on three rotors";
  }
  return "unknown";
}

json pe_json(const ftmr::PeriodicEquilibrium& pe) {
  return {{"phi_deg", num(pe.phi * kDeg)},         {"r", num(pe.r)},
          {"psi_dot", num(pe.psi_dot)},            {"radius_m", num(pe.radius)},
          {"radius_drag_m", num(pe.radius_drag)},  {"period_s", num(pe.period)},
          {"u_f", num(pe.u_f)},                    {"u_p", num(pe.u_p)},
          {"thrusts", {num(pe.F[0]), num(pe.F[1]), num(pe.F[2])}},
          {"saturation_margin_N", num(pe.margin)}, {"status", ftmr::to_string(pe.status)}};
}

/// Horizon value or null + reason.
void horizon_json(json& j, const std::string& key, const ftmr::AsmpHorizon& h) {
  if (h) {
    j[key] = num(h.T);
  } else {
    j[key] = nullptr;
    j[key + "_reason"] = std::string(ftmr::to_string(h.status)) + ": " + h.message;
  }
}

json psmp_json(const ftmr::PsmpAmplitudeReport& r) {
  const bool has_bound = r.status != ftmr::PsmpAmplitudeStatus::kInvalidPe &&
                         r.status != ftmr::PsmpAmplitudeStatus::kNoBound;
  const bool has_margin = has_bound && r.status != ftmr::PsmpAmplitudeStatus::kMarginUnattainable;
  json j = {{"status", ftmr::to_string(r.status)},
            {"message", r.message},
            {"phi_pe_deg", num(r.phi_pe * kDeg)},
            {"pe_saturation_margin_N", num(r.margin_pe)},
            {"amplitude_max_deg", has_bound ? num(r.a_bound * kDeg) : json(nullptr)},
            {"amplitude_margin_max_deg", has_margin ? num(r.a_margin * kDeg) : json(nullptr)},
            {"amplitude_opt_deg", has_margin ? num(r.a_opt * kDeg) : json(nullptr)},
            {"saturation_margin_at_opt_N", has_margin ? num(r.margin_at_a_opt) : json(nullptr)},
            {"mean_speed_m_s", has_margin ? num(r.mean_speed) : json(nullptr)},
            {"travel_time_s", has_margin && r.travel_time > 0 ? num(r.travel_time) : json(nullptr)},
            {"omega_p", has_margin ? num(r.omega) : json(nullptr)}};
  if (r.travel_time_requested) j["amplitude_required_deg"] = num(r.a_required * kDeg);
  if (!has_margin) j["reason"] = r.message;
  return j;
}

/// Writes `text` to path atomically (temp file, then rename).
void write_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw BadInput("--out " + path.parent_path().string() + ": cannot write " + tmp.string());
    f << text;
    if (!f) throw BadInput("--out: write failed for " + tmp.string());
  }
  fs::rename(tmp, path);
}

/// Fig. 5-style sweep: CSV always, SVG through gnuplot when --plot and gnuplot exists.
json write_outputs(const Cli& cli, const ftmr::QuadFaultModel& q, const ftmr::PhiPeOptimum& opt) {
  json files = json::object();
  fs::create_directories(cli.out_dir);
  const double hi = std::min(85.0, std::max(70.0, opt.range.phi_max * kDeg + 15.0));
  const auto rows = ftmr::pe_sweep(q, 0.0, hi / kDeg, static_cast<int>(hi * 4) + 1);
  std::ostringstream csv;
  csv.precision(10);
  csv << "phi_pe_deg,F1_N,F2_N,F3_N,saturation_margin_N,radius_m,radius_drag_m,psi_dot_rad_s,"
         "allowable\n";
  for (const auto& r : rows)
    csv << r.phi * kDeg << ',' << r.F[0] << ',' << r.F[1] << ',' << r.F[2] << ',' << r.margin
        << ',' << r.radius << ',' << r.radius_drag << ',' << r.psi_dot << ','
        << (r.feasible ? 1 : 0) << '\n';
  const fs::path csv_path = fs::path(cli.out_dir) / "phi_pe_sweep.csv";
  write_atomic(csv_path, csv.str());
  files["csv"] = csv_path.string();
  std::cerr << "wrote " << csv_path.string() << "\n";
  if (!cli.plot) return files;

  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    files["svg"] = nullptr;
    files["svg_reason"] = "gnuplot not found on PATH; CSV written";
    std::cerr << "gnuplot not found on PATH: no SVG (CSV written)\n";
    return files;
  }
  const fs::path svg = fs::path(cli.out_dir) / "phi_pe_sweep.svg";
  const fs::path gp = fs::path(cli.out_dir) / "phi_pe_sweep.gp";
  std::ostringstream s;
  s.precision(10);
  s << "set terminal svg size 900,560 dynamic enhanced font 'Helvetica,12'\n"
    << "set output '" << svg.string() << ".tmp'\n"
    << "set datafile separator ','\nset key outside bottom center horizontal\n"
    << "set title 'Periodic equilibrium vs {/Symbol f}_{PE} (rotor R4 lost, cf. Fig. 5)'\n"
    << "set xlabel '{/Symbol f}_{PE} [deg]'\nset ylabel 'thrust, margin [N]'\n"
    << "set y2label 'orbit radius [m]'\nset ytics nomirror\nset y2tics\nset grid\n"
    << "set object 1 rect from " << opt.range.phi_min * kDeg << ", graph 0 to "
    << opt.range.phi_max * kDeg << ", graph 1 fc rgb '#e8f4e8' fs solid 0.5 noborder behind\n"
    << "set arrow 1 from " << opt.phi_opt * kDeg << ", graph 0 to " << opt.phi_opt * kDeg
    << ", graph 1 nohead dt 2 lw 2 lc rgb '#c00000'\n"
    << "set label 1 sprintf('optimum %.2f deg, margin %.2f N', " << opt.phi_opt * kDeg << ", "
    << opt.margin << ") at " << opt.phi_opt * kDeg << ", graph 0.95 offset 1,0 tc rgb '#c00000'\n"
    << "set arrow 2 from " << opt.range.phi_max_paper * kDeg << ", graph 0 to "
    << opt.range.phi_max_paper * kDeg << ", graph 1 nohead dt 3 lc rgb '#606060'\n"
    << "set label 2 'paper (29) limit' at " << opt.range.phi_max_paper * kDeg
    << ", graph 0.05 offset 0.5,0 tc rgb '#606060'\n"
    << "set yrange [-2:" << 1.3 * q.Fmax << "]\n"
    << "plot '" << csv_path.string() << "' skip 1 u 1:2 w l lw 2 lc rgb '#1f77b4' t 'F_1 = F_3', "
    << "'' skip 1 u 1:3 w l lw 2 lc rgb '#2ca02c' t 'F_2', "
    << "'' skip 1 u 1:5 w l lw 2 dt 4 lc rgb '#ff7f0e' t 'saturation margin', "
    << q.Fmax << " w l lc rgb 'black' dt 2 t 'F_{max}', "
    << "'' skip 1 u 1:6 axes x1y2 w l lw 1.5 lc rgb '#7f7f7f' t 'orbit radius (19)'\n"
    << "set output\n";
  write_atomic(gp, s.str());
  const std::string cmd = "gnuplot '" + gp.string() + "' 2>&1";
  if (std::system(cmd.c_str()) != 0 || !fs::exists(svg.string() + ".tmp")) {
    files["svg"] = nullptr;
    files["svg_reason"] = "gnuplot failed; CSV written";
    std::cerr << "gnuplot failed: no SVG (CSV written)\n";
    return files;
  }
  fs::rename(svg.string() + ".tmp", svg);
  files["svg"] = svg.string();
  files["gnuplot_script"] = gp.string();
  std::cerr << "wrote " << svg.string() << "\n";
  return files;
}

/// "1.2345 s" or the reason no horizon exists.
std::string horizon_text(const ftmr::AsmpHorizon& h) {
  if (!h) return std::string("none (") + ftmr::to_string(h.status) + ": " + h.message + ")";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f s", h.T);
  return buf;
}

/// "<prefix> <v> deg" with %g.
std::string deg_label(const char* prefix, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s %g deg", prefix, v);
  return buf;
}

void print_psmp_text(const char* label, const ftmr::PsmpAmplitudeReport& r) {
  using S = ftmr::PsmpAmplitudeStatus;
  if (r.status == S::kInvalidPe || r.status == S::kNoBound || r.status == S::kMarginUnattainable) {
    std::printf("  %-22s %s: %s\n", label, ftmr::to_string(r.status), r.message.c_str());
    return;
  }
  std::printf("  %-22s bound (35) %.4f deg, margin-limited %.4f deg, chosen a = %.4f deg%s\n", label,
              r.a_bound * kDeg, r.a_margin * kDeg, r.a_opt * kDeg,
              r.status == S::kTooSlow ? " (required travel time not reachable)" : "");
  std::printf("  %-22s margin along the PSMP %.4f N, mean speed (F.7) %.4f m/s", "", r.margin_at_a_opt,
              r.mean_speed);
  if (r.travel_time > 0) std::printf(", travel time %.4f s", r.travel_time);
  std::printf("\n");
}

void print_text(const Cli& cli, const ftmr::PhiPeOptimum& opt, const ftmr::AsmpHorizon& h_opt,
                const ftmr::AsmpHorizon& h_user, const ftmr::AsmpHorizon& hid_opt,
                const ftmr::AsmpHorizon& hid_user, const ftmr::PeriodicEquilibrium& pe_user,
                const ftmr::PsmpAmplitudeReport& ps_opt, const ftmr::PsmpAmplitudeReport& ps_user,
                double agreement_tolerance) {
  const ftmr::PeriodicEquilibrium& pe = opt.pe;
  std::printf("Optimal periodic equilibrium (Remark 4): %s, rotor %d lost\n", cli.airframe.c_str(),
              cli.failed_rotor);
  std::printf("  %-22s %.4f deg, saturation margin %.4f N (status %s)\n", "phi_PE optimum",
              opt.phi_opt * kDeg, opt.margin, ftmr::to_string(opt.status));
  if (opt.runs.size() == 2)
    std::printf("  %-22s |ipopt - nlopt| = %.2e deg (tolerance %.2e deg)%s\n", "solver agreement",
                opt.disagreement * kDeg, agreement_tolerance * kDeg,
                opt.status == ftmr::PhiPeStatus::kSolversDisagree ? ": SOLVERS DISAGREE" : "");
  if (opt.status != ftmr::PhiPeStatus::kOk) std::printf("  %-22s %s\n", "note", opt.message.c_str());
  for (const auto& r : opt.runs)
    std::printf("    %-20s %.6f deg, %s, %d iterations, %.3f ms\n", r.solver.c_str(), r.phi * kDeg,
                ftmr::to_string(r.status), r.iterations, r.time_ms);
  std::printf("  %-22s [%.4f, %.4f] deg exact (0 <= F_i <= F_max); paper eq. (29): [%.4f, %.4f] deg\n",
              "allowable phi_PE", opt.range.phi_min * kDeg, opt.range.phi_max * kDeg,
              opt.range.phi_min_paper * kDeg, opt.range.phi_max_paper * kDeg);
  std::printf("  %-22s r %.4f rad/s, psi_dot %.4f rad/s, period %.4f s\n", "PE at the optimum", pe.r,
              pe.psi_dot, pe.period);
  std::printf("  %-22s radius %.4f m (eq. 19), %.4f m with drag; F1..F3 = %.4f, %.4f, %.4f N\n", "",
              pe.radius, pe.radius_drag, pe.F[0], pe.F[1], pe.F[2]);
  std::printf("  %-22s margin %.4f N, F1..F3 = %.4f, %.4f, %.4f N\n",
              deg_label("PE at", cli.phi_pe_deg).c_str(),
              pe_user.margin, pe_user.F[0], pe_user.F[1], pe_user.F[2]);
  std::printf("ASMP horizon from phi0 = %g deg at rest: certified by eq. (29) | inverse dynamics "
              "first stays in [0, F_max]\n", cli.phi0_deg);
  std::printf("  %-22s %s | %s\n", "to the optimum", horizon_text(h_opt).c_str(),
              horizon_text(hid_opt).c_str());
  std::printf("  %-22s %s | %s\n", deg_label("to", cli.phi_pe_deg).c_str(),
              horizon_text(h_user).c_str(), horizon_text(hid_user).c_str());
  std::printf("PSMP amplitude (Remark 5): margin %g N, distance %g m", cli.margin, cli.distance);
  if (cli.travel_time) std::printf(", required travel time %g s", *cli.travel_time);
  std::printf("\n");
  print_psmp_text("at the optimum", ps_opt);
  print_psmp_text(deg_label("at", cli.phi_pe_deg).c_str(), ps_user);
}

int run(const Cli& cli) {
  // --- inputs
  ftmr::Airframe airframe;
  try {
    airframe = ftmr::load_airframe(cli.airframe);
  } catch (const ftmr::AirframeError& e) {
    throw BadInput(std::string("--airframe: ") + e.what());
  }
  if (cli.failed_rotor < 1 || cli.failed_rotor > airframe.num_rotors())
    throw BadInput("--failed-rotor: expected 1.." + std::to_string(airframe.num_rotors()) +
                   " (rotors of " + cli.airframe + "), got " + std::to_string(cli.failed_rotor));
  const ftmr::QuadFaultModelResult model = ftmr::quad_fault_model(airframe, cli.failed_rotor - 1);
  if (!model)
    throw BadInput("--airframe " + cli.airframe + " (--failed-rotor " +
                   std::to_string(cli.failed_rotor) + "): " + model_status_name(model.status) +
                   ": " + model.message);
  const ftmr::QuadFaultModel& q = model.model;

  ftmr::PhiPeOptimiserOptions popt;
  try {
    popt.solvers = ftmr::parse_phi_pe_solvers(cli.solver);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("--") + e.what());
  }
  // --- Remark 4
  std::cerr << "optimising phi_PE (" << cli.solver << ")...\n";
  const ftmr::PhiPeOptimum opt = ftmr::optimise_phi_pe(q, popt);
  if (opt.status == ftmr::PhiPeStatus::kInfeasible)
    throw BadInput("--airframe " + cli.airframe + ": vehicle cannot hover on three rotors: " +
                   opt.message);
  const double phi_user = cli.phi_pe_deg / kDeg;
  if (!(phi_user >= opt.range.phi_min && phi_user <= opt.range.phi_max)) {
    std::ostringstream m;
    m << "--phi-pe: expected within the allowable range [" << opt.range.phi_min * kDeg << ", "
      << opt.range.phi_max * kDeg << "] deg for " << cli.airframe << " with rotor "
      << cli.failed_rotor << " lost, got " << cli.phi_pe_deg;
    throw BadInput(m.str());
  }
  const ftmr::PeriodicEquilibrium pe_user = ftmr::periodic_equilibrium(q, phi_user);

  // --- ASMP horizons from phi0 at rest, r(t0) = 0 (Assumption 1)
  std::cerr << "ASMP horizons...\n";
  const ftmr::RollInitial init{cli.phi0_deg / kDeg, 0.0, 0.0};
  const auto h_opt = ftmr::minimal_certified_horizon(q, 0.0, init, opt.phi_opt, 0.0);
  const auto h_user = ftmr::minimal_certified_horizon(q, 0.0, init, phi_user, 0.0);
  const auto hid_opt = ftmr::minimal_inverse_dynamics_horizon(q, 0.0, init, opt.phi_opt, 0.0);
  const auto hid_user = ftmr::minimal_inverse_dynamics_horizon(q, 0.0, init, phi_user, 0.0);

  // --- Remark 5
  std::cerr << "PSMP amplitude...\n";
  ftmr::PsmpAmplitudeOptions aopt;
  aopt.margin = cli.margin;
  aopt.distance = cli.distance;
  aopt.travel_time = cli.travel_time;
  const ftmr::PsmpAmplitudeReport ps_opt = ftmr::psmp_amplitude(q, opt.phi_opt, aopt);
  const ftmr::PsmpAmplitudeReport ps_user = ftmr::psmp_amplitude(q, phi_user, aopt);

  // --- report
  json j;
  j["airframe"] = cli.airframe;
  j["failed_rotor"] = cli.failed_rotor;
  j["status"] = ftmr::to_string(opt.status);
  j["message"] = opt.message;
  j["phi_pe_opt_deg"] = num(opt.phi_opt * kDeg);
  j["saturation_margin_N"] = num(opt.margin);
  j["phi_pe_range_deg"] = {num(opt.range.phi_min * kDeg), num(opt.range.phi_max * kDeg)};
  j["phi_pe_range_paper_deg"] = {num(opt.range.phi_min_paper * kDeg),
                                 num(opt.range.phi_max_paper * kDeg)};
  j["phi_pe_range_limiting_constraint"] = opt.range.limiting_constraint;
  j["pe"] = pe_json(opt.pe);
  json solvers = json::object();
  for (const auto& r : opt.runs) {
    const std::string key = r.solver == "ipopt" ? "ipopt" : "nlopt";
    solvers[key] = {{"algorithm", r.solver},
                    {"phi_pe_opt_deg", num(r.phi * kDeg)},
                    {"saturation_margin_N", num(r.margin)},
                    {"status", ftmr::to_string(r.status)},
                    {"message", r.message},
                    {"iterations", r.iterations},
                    {"time_ms", num(r.time_ms)}};
  }
  j["solvers"] = solvers;
  j["solvers_agree"] = opt.runs.size() == 2 ? json(opt.status != ftmr::PhiPeStatus::kSolversDisagree)
                                            : json(nullptr);
  j["solver_disagreement_deg"] = num(opt.disagreement * kDeg);
  j["solver_agreement_tolerance_deg"] = num(popt.agreement_tolerance * kDeg);
  j["phi0_deg"] = num(cli.phi0_deg);
  horizon_json(j, "asmp_min_horizon_s", h_opt);
  horizon_json(j, "asmp_min_horizon_user_s", h_user);
  horizon_json(j, "asmp_inverse_dynamics_horizon_s", hid_opt);
  horizon_json(j, "asmp_inverse_dynamics_horizon_user_s", hid_user);
  j["user_phi_pe"] = pe_json(pe_user);
  const json pj = psmp_json(ps_opt);
  j["psmp_amplitude_max_deg"] = pj["amplitude_max_deg"];
  j["psmp_amplitude_opt_deg"] = pj["amplitude_opt_deg"];
  if (pj["amplitude_opt_deg"].is_null()) j["psmp_amplitude_opt_reason"] = ps_opt.message;
  j["psmp"] = {{"at_optimum", pj}, {"at_user_phi_pe", psmp_json(ps_user)},
               {"margin_N", cli.margin}, {"distance_m", cli.distance},
               {"travel_time_required_s", cli.travel_time ? json(*cli.travel_time) : json(nullptr)}};
  j["units"] = {{"angles", "deg (keys *_deg)"}, {"r", "rad/s"}, {"psi_dot", "rad/s"},
                {"omega_p", "rad/s"}, {"u_f", "N"}, {"u_p", "N m"}, {"thrusts", "N"},
                {"time_ms", "ms (wall clock)"}, {"*_s", "s"}, {"*_m", "m"}, {"*_N", "N"}};
  j["notes"] = {
      "phi_pe_range_deg is exact (0 <= F_i <= F_max at the PE, docs/papers.md Q2); "
      "phi_pe_range_paper_deg is eq. (29) line 1",
      "asmp_min_horizon_s: certified by eq. (29) (sufficient, conservative); "
      "asmp_inverse_dynamics_horizon_s: first horizon whose zero-error NDI thrusts stay in [0, F_max]",
      "psmp amplitude_max: corrected bound (35) (docs/papers.md Q10); travel time from the "
      "first-order mean speed (F.7), optimistic in closed loop (docs/papers.md Q11)"};
  if (!cli.out_dir.empty()) j["files"] = write_outputs(cli, q, opt);

  if (cli.json_out) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_text(cli, opt, h_opt, h_user, hid_opt, hid_user, pe_user, ps_opt, ps_user,
               popt.agreement_tolerance);
  }
  return 0;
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
  app.add_option("--airframe", cli.airframe, "airframe TOML file (e.g. data/airframes/quadrotor_paper.toml)")
      ->required();
  app.add_option("--failed-rotor", cli.failed_rotor, "lost rotor, 1-based (4 = the paper's R4)")
      ->capture_default_str();
  app.add_option("--phi0", cli.phi0_deg, "roll angle at the failure [deg] (ASMP start, at rest)")
      ->capture_default_str();
  app.add_option("--phi-pe", cli.phi_pe_deg, "user-given phi_PE for comparison [deg]")
      ->capture_default_str();
  app.add_option("--solver", cli.solver, "nlopt | ipopt | both (cross-checked)")
      ->capture_default_str();
  app.add_option("--margin", cli.margin, "required saturation margin along the PSMP [N]")
      ->capture_default_str();
  app.add_option("--distance", cli.distance, "distance to fly in the PSMP [m]")
      ->capture_default_str();
  app.add_option("--travel-time", cli.travel_time,
                 "required PSMP travel time [s] (default: none, fastest admissible amplitude)");
  app.add_option("--out", cli.out_dir, "directory for phi_pe_sweep.csv (and .svg with --plot)");
  app.add_flag("--plot", cli.plot, "also write an SVG (gnuplot) of the sweep; needs --out");
  app.add_flag("--json", cli.json_out, "print one JSON object on stdout");
  CLI11_PARSE(app, argc, argv);

  try {
    auto finite = [](const char* flag, double v) {
      if (!std::isfinite(v))
        throw BadInput(std::string(flag) + ": expected a finite number, got " + std::to_string(v));
    };
    finite("--phi0", cli.phi0_deg);
    finite("--phi-pe", cli.phi_pe_deg);
    if (!(std::abs(cli.phi0_deg) < 90.0))
      throw BadInput("--phi0: expected |phi0| < 90 deg, got " + std::to_string(cli.phi0_deg));
    if (!(std::isfinite(cli.margin) && cli.margin >= 0))
      throw BadInput("--margin: expected a finite number >= 0 N, got " + std::to_string(cli.margin));
    if (!(std::isfinite(cli.distance) && cli.distance > 0))
      throw BadInput("--distance: expected a finite number > 0 m, got " +
                     std::to_string(cli.distance));
    if (cli.travel_time && !(std::isfinite(*cli.travel_time) && *cli.travel_time > 0))
      throw BadInput("--travel-time: expected a finite number > 0 s, got " +
                     std::to_string(*cli.travel_time));
    if (cli.plot && cli.out_dir.empty()) throw BadInput("--plot: needs --out DIR");
    return run(cli);
  } catch (const BadInput& e) {
    std::cerr << "optimise-phiPE: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "optimise-phiPE: internal error: " << e.what() << "\n";
    return 1;
  }
}
