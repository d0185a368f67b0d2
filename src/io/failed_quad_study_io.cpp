// Formatting of the failed-quadrotor study; moved here from apps/optimise-phiPE.cpp with the
// same keys and text (the "gnuplot_script" file is gone: the script goes to gnuplot on stdin).
#include "ftmr/io/failed_quad_study_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ftmr/core/constants.hpp"
#include "ftmr/io/escape.hpp"
#include "ftmr/io/output.hpp"

namespace ftmr::io {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 1.0 / kRadPerDeg;

/// printf into a string.
template <typename... Args>
void pf(std::string& out, const char* fmt, Args... args) {
  const int n = std::snprintf(nullptr, 0, fmt, args...);
  if (n <= 0) return;
  std::string buf(static_cast<size_t>(n) + 1, '\0');
  std::snprintf(buf.data(), buf.size(), fmt, args...);
  out.append(buf.data(), static_cast<size_t>(n));
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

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

void print_psmp_text(std::string& out, const char* label, const ftmr::PsmpAmplitudeReport& r) {
  using S = ftmr::PsmpAmplitudeStatus;
  if (r.status == S::kInvalidPe || r.status == S::kNoBound || r.status == S::kMarginUnattainable) {
    pf(out, "  %-22s %s: %s\n", label, ftmr::to_string(r.status), r.message.c_str());
    return;
  }
  pf(out, "  %-22s bound (35) %.4f deg, margin-limited %.4f deg, chosen a = %.4f deg%s\n", label,
              r.a_bound * kDeg, r.a_margin * kDeg, r.a_opt * kDeg,
              r.status == S::kTooSlow ? " (required travel time not reachable)" : "");
  pf(out, "  %-22s margin along the PSMP %.4f N, mean speed (F.7) %.4f m/s", "", r.margin_at_a_opt,
              r.mean_speed);
  if (r.travel_time > 0) pf(out, ", travel time %.4f s", r.travel_time);
  out += "\n";
}

void print_text(std::string& out, const FailedQuadStudyRequest& cli, const FailedQuadStudyReport& rep) {
  const ftmr::PhiPeOptimum& opt = rep.optimum;
  const ftmr::AsmpHorizon& h_opt = rep.horizon_certified_opt;
  const ftmr::AsmpHorizon& h_user = rep.horizon_certified_user;
  const ftmr::AsmpHorizon& hid_opt = rep.horizon_inverse_dynamics_opt;
  const ftmr::AsmpHorizon& hid_user = rep.horizon_inverse_dynamics_user;
  const ftmr::PeriodicEquilibrium& pe_user = rep.pe_user;
  const ftmr::PsmpAmplitudeReport& ps_opt = rep.psmp_opt;
  const ftmr::PsmpAmplitudeReport& ps_user = rep.psmp_user;
  const double agreement_tolerance = rep.agreement_tolerance;
  const ftmr::PeriodicEquilibrium& pe = opt.pe;
  pf(out, "Optimal periodic equilibrium (Remark 4): %s, rotor %d lost\n", single_line(cli.airframe_file).c_str(),
              cli.failed_rotor);
  pf(out, "  %-22s %.4f deg, saturation margin %.4f N (status %s)\n", "phi_PE optimum",
              opt.phi_opt * kDeg, opt.margin, ftmr::to_string(opt.status));
  if (opt.runs.size() == 2)
    pf(out, "  %-22s |ipopt - nlopt| = %.2e deg (tolerance %.2e deg)%s\n", "solver agreement",
                opt.disagreement * kDeg, agreement_tolerance * kDeg,
                opt.status == ftmr::PhiPeStatus::kSolversDisagree ? ": SOLVERS DISAGREE" : "");
  if (opt.status != ftmr::PhiPeStatus::kOk) pf(out, "  %-22s %s\n", "note", opt.message.c_str());
  for (const auto& r : opt.runs)
    pf(out, "    %-20s %.6f deg, %s, %d iterations, %.3f ms\n", r.solver.c_str(), r.phi * kDeg,
                ftmr::to_string(r.status), r.iterations, r.time_ms);
  const bool paper_empty = rep.model.m * rep.model.g > 2 * rep.model.Fmax;  // acos(m g / 2 F_max) undefined
  if (paper_empty)
    pf(out, "  %-22s [%.4f, %.4f] deg exact (0 <= F_i <= F_max); paper eq. (29): none (2 F_max < m g, "
            "docs/papers.md Q2)\n",
       "allowable phi_PE", opt.range.phi_min * kDeg, opt.range.phi_max * kDeg);
  else
    pf(out, "  %-22s [%.4f, %.4f] deg exact (0 <= F_i <= F_max); paper eq. (29): [%.4f, %.4f] deg\n",
                "allowable phi_PE", opt.range.phi_min * kDeg, opt.range.phi_max * kDeg,
                opt.range.phi_min_paper * kDeg, opt.range.phi_max_paper * kDeg);
  pf(out, "  %-22s r %.4f rad/s, psi_dot %.4f rad/s, period %.4f s\n", "PE at the optimum", pe.r,
              pe.psi_dot, pe.period);
  pf(out, "  %-22s radius %.4f m (eq. 19), %.4f m with drag; F1..F3 = %.4f, %.4f, %.4f N\n", "",
              pe.radius, pe.radius_drag, pe.F[0], pe.F[1], pe.F[2]);
  pf(out, "  %-22s margin %.4f N, F1..F3 = %.4f, %.4f, %.4f N\n",
              deg_label("PE at", cli.phi_pe_deg).c_str(),
              pe_user.margin, pe_user.F[0], pe_user.F[1], pe_user.F[2]);
  pf(out, "ASMP horizon from phi0 = %g deg at rest: certified by eq. (29) | inverse dynamics "
              "first stays in [0, F_max]\n", cli.phi0_deg);
  pf(out, "  %-22s %s | %s\n", "to the optimum", horizon_text(h_opt).c_str(),
              horizon_text(hid_opt).c_str());
  pf(out, "  %-22s %s | %s\n", deg_label("to", cli.phi_pe_deg).c_str(),
              horizon_text(h_user).c_str(), horizon_text(hid_user).c_str());
  pf(out, "PSMP amplitude (Remark 5): margin %g N%s, distance %g m", rep.margin_N,
     cli.margin_text.empty() ? "" : (" (" + cli.margin_text + ")").c_str(), cli.distance);
  if (cli.travel_time) pf(out, ", required travel time %g s", *cli.travel_time);
  out += "\n";
  print_psmp_text(out, "at the optimum", ps_opt);
  print_psmp_text(out, deg_label("at", cli.phi_pe_deg).c_str(), ps_user);
}

}  // namespace

std::string failed_quad_study_json(const FailedQuadStudyReport& rep, const FailedQuadStudyRequest& cli,
                                   const std::optional<SweepFiles>& files) {
  const ftmr::PhiPeOptimum& opt = rep.optimum;
  const ftmr::AsmpHorizon& h_opt = rep.horizon_certified_opt;
  const ftmr::AsmpHorizon& h_user = rep.horizon_certified_user;
  const ftmr::AsmpHorizon& hid_opt = rep.horizon_inverse_dynamics_opt;
  const ftmr::AsmpHorizon& hid_user = rep.horizon_inverse_dynamics_user;
  const ftmr::PeriodicEquilibrium& pe_user = rep.pe_user;
  const ftmr::PsmpAmplitudeReport& ps_opt = rep.psmp_opt;
  const ftmr::PsmpAmplitudeReport& ps_user = rep.psmp_user;
  json j;
  j["airframe"] = cli.airframe_file;
  j["failed_rotor"] = cli.failed_rotor;
  j["status"] = ftmr::to_string(opt.status);
  j["message"] = opt.message;
  j["phi_pe_opt_deg"] = num(opt.phi_opt * kDeg);
  j["saturation_margin_N"] = num(opt.margin);
  j["phi_pe_range_deg"] = {num(opt.range.phi_min * kDeg), num(opt.range.phi_max * kDeg)};
  if (rep.model.m * rep.model.g > 2 * rep.model.Fmax) {  // eq. (29) line 1 admits no phi_PE
    j["phi_pe_range_paper_deg"] = nullptr;
    j["phi_pe_range_paper_deg_reason"] = "2 F_max < m g: acos(m g / (2 F_max)) is undefined (docs/papers.md Q2)";
  } else {
    j["phi_pe_range_paper_deg"] = {num(opt.range.phi_min_paper * kDeg), num(opt.range.phi_max_paper * kDeg)};
  }
  j["phi_pe_range_limiting_constraint_min"] = opt.range.limiting_constraint_min;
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
  j["solver_agreement_tolerance_deg"] = num(rep.agreement_tolerance * kDeg);
  j["phi0_deg"] = num(cli.phi0_deg);
  horizon_json(j, "asmp_min_horizon_s", h_opt);
  horizon_json(j, "asmp_min_horizon_user_s", h_user);
  horizon_json(j, "asmp_inverse_dynamics_horizon_s", hid_opt);
  horizon_json(j, "asmp_inverse_dynamics_horizon_user_s", hid_user);
  j["user_phi_pe"] = pe_json(pe_user);
  j["phi_pe_user_deg"] = num(rep.phi_pe_user * kDeg);
  j["phi_pe_user_source"] = cli.phi_pe_source;
  const json pj = psmp_json(ps_opt);
  j["psmp_amplitude_max_deg"] = pj["amplitude_max_deg"];
  j["psmp_amplitude_opt_deg"] = pj["amplitude_opt_deg"];
  if (pj["amplitude_opt_deg"].is_null()) j["psmp_amplitude_opt_reason"] = ps_opt.message;
  j["psmp"] = {{"at_optimum", pj}, {"at_user_phi_pe", psmp_json(ps_user)},
               {"margin_N", num(rep.margin_N)}, {"margin", cli.margin_text.empty() ? json(nullptr) : json(cli.margin_text)},
               {"distance_m", cli.distance},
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
  if (files) {
    json f;
    f["csv"] = files->csv;
    if (!files->svg.empty()) f["svg"] = files->svg;
    else if (!files->svg_reason.empty()) {
      f["svg"] = nullptr;
      f["svg_reason"] = files->svg_reason;
    }
    j["files"] = f;
  }
  return j.dump(2) + "\n";
}

std::string failed_quad_study_text(const FailedQuadStudyReport& rep, const FailedQuadStudyRequest& req) {
  std::string out;
  print_text(out, req, rep);
  return out;
}

SweepFiles write_failed_quad_sweep(const fs::path& dir, const FailedQuadStudyReport& rep, bool plot) {
  SweepFiles files;
  const ftmr::QuadFaultModel& q = rep.model;
  const ftmr::PhiPeOptimum& opt = rep.optimum;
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
  const fs::path csv_path = dir / "phi_pe_sweep.csv";
  write_file_atomic(csv_path, csv.str());
  files.csv = csv_path.string();
  if (!plot) return files;

  const fs::path svg = dir / "phi_pe_sweep.svg";
  std::ostringstream s;
  s.precision(10);
  s << gnuplot_datablock("sweep", csv.str())
    << "set datafile separator ','\nset key outside bottom center horizontal\n"
    << "set title 'Periodic equilibrium vs φ_{PE} (rotor R4 lost, cf. Fig. 5)'\n"
    << "set xlabel 'φ_{PE} [deg]'\nset ylabel 'thrust, margin [N]'\n"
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
    << "plot $sweep skip 1 u 1:2 w l lw 2 lc rgb '#1f77b4' t 'F_1 = F_3', "
    << "$sweep skip 1 u 1:3 w l lw 2 lc rgb '#2ca02c' t 'F_2', "
    << "$sweep skip 1 u 1:5 w l lw 2 dt 4 lc rgb '#ff7f0e' t 'saturation margin', "
    << q.Fmax << " w l lc rgb 'black' dt 2 t 'F_{max}', "
    << "$sweep skip 1 u 1:6 axes x1y2 w l lw 1.5 lc rgb '#7f7f7f' t 'orbit radius (19)'\n";
  const PlotReport p = write_svg_plot(svg, s.str(), 900, 560);
  if (p) files.svg = svg.string();
  else files.svg_reason = std::string(to_string(p.status)) + ": " + p.message + "; CSV written";
  return files;
}

}  // namespace ftmr::io
