// JSON and text of the hover-after-failure classification (io/hover_after_failure_io.hpp).
#include "ftmr/io/hover_after_failure_io.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "ftmr/core/constants.hpp"
#include "ftmr/io/escape.hpp"

namespace ftmr::io {

using nlohmann::json;
namespace eq = ftmr::equilibrium;

namespace {

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json opt(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(nullptr); }
json deg(double rad) { return num(rad_to_deg(rad)); }

json rotors_1based(const std::vector<int>& idx) {
  json a = json::array();
  for (int i : idx) a.push_back(i + 1);
  return a;
}

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(num(v[i]));
  return a;
}

/// j[key] = value, or null and j[key + "_reason"] = reason when the value does not exist.
void put(json& j, const std::string& key, const json& value, bool exists, const std::string& reason) {
  if (exists && !value.is_null()) {
    j[key] = value;
  } else {
    j[key] = nullptr;
    j[key + "_reason"] = reason.empty() ? "not computed" : reason;
  }
}

json solver_json(const eq::SolverSummary& s) {
  json j;
  j["solver"] = s.solver;
  put(j, "margin_N", opt(s.margin), s.margin.has_value(), "no start converged to a re-checked point");
  put(j, "margin_from_seeds_N", opt(s.margin_from_seeds), s.margin_from_seeds.has_value(),
      "no seeded start converged to a re-checked point");
  j["starts"] = s.starts;
  j["converged"] = s.converged;
  j["iterations"] = s.iterations;
  j["time_ms"] = num(s.time_ms);
  j["message"] = s.message;
  return j;
}

json solvers_json(const eq::SolverSummary& ipopt, const eq::SolverSummary& nlopt, bool agree, double disagreement) {
  json j;
  j["ipopt"] = solver_json(ipopt);
  j["nlopt"] = solver_json(nlopt);
  j["agree"] = agree;
  put(j, "disagreement_N", num(disagreement), ipopt.margin && nlopt.margin, "a solver found no point");
  return j;
}

json controllable_json(const eq::ControllableHover& c) {
  json j;
  j["fault_tolerant"] = c.fault_tolerant;
  j["status"] = analysis::to_string(c.status);
  // No t*: the LP is infeasible, or every healthy rotor is reversible (no LP: the rank decides,
  // analysis/fault_tolerance.hpp).
  put(j, "kernel_margin", opt(c.kernel_margin), c.kernel_margin.has_value(),
      c.status == analysis::KernelStatus::kFaultTolerant
          ? "every healthy rotor is reversible (thrust of both signs): no LP, rank 3 gives every torque"
          : "the positive-kernel LP is infeasible (no kernel vector with a nonzero sum), or every healthy rotor is "
            "reversible and the torque map has rank < 3");
  j["hover"] = c.hover;
  j["reason"] = c.reason;
  return j;
}

json still_json(const eq::StillHover& s) {
  json j;
  j["exists"] = s.exists;
  put(j, "margin_N", opt(s.margin), s.exists, s.reason);
  put(j, "tilt_deg", s.tilt ? deg(*s.tilt) : json(nullptr), s.exists, s.reason);
  put(j, "thrusts_N", s.exists ? vec(s.thrusts) : json(nullptr), s.exists, s.reason);
  j["max_zero_torque_force_N"] = num(s.max_zero_torque_force);
  j["solvers"] = solvers_json(s.ipopt, s.nlopt, s.solvers_agree, s.disagreement);
  j["reason"] = s.reason;
  return j;
}

json theta_json(const eq::ThetaPeZero& t) {
  json j;
  j["applies"] = t.applies;
  put(j, "margin_N", opt(t.margin), t.margin.has_value(), t.reason);
  put(j, "phi_pe_deg", t.phi_pe ? deg(*t.phi_pe) : json(nullptr), t.phi_pe.has_value(), t.reason);
  j["reason"] = t.reason;
  return j;
}

/// spinning_hover.min_yaw_damping_N_m_s, .yaw_damping_sweep and .yaw_damping_study
/// (equilibrium::YawDampingStudy); null with a reason when not computed.
void yaw_damping_json(json& j, const eq::YawDampingStudy& y) {
  put(j, "min_yaw_damping_N_m_s", opt(y.min_yaw_damping), y.computed && y.min_yaw_damping.has_value(),
      y.computed ? y.min_reason : y.reason);
  if (!y.computed) {
    put(j, "yaw_damping_sweep", json(nullptr), false, y.reason);
    return;
  }
  json sweep = json::array();
  for (const eq::YawDampingPoint& p : y.sweep) {
    json q;
    q["yaw_damping_N_m_s"] = num(p.yaw_damping);
    put(q, "margin_N", opt(p.margin), p.margin.has_value(), "no solver converged to a re-checked point");
    put(q, "yaw_rate_rad_s", num(p.yaw_rate), p.margin.has_value(), "no solver converged to a re-checked point");
    q["rate_at_cap"] = p.rate_at_cap;
    q["hover"] = p.exists;
    sweep.push_back(q);
  }
  j["yaw_damping_sweep"] = sweep;
  json st;
  st["reference_N_m_s"] = num(y.reference);
  st["range_max_N_m_s"] = num(y.range_max);
  put(st, "margin_at_min_N", opt(y.margin_at_min), y.margin_at_min.has_value(), y.min_reason);
  put(st, "bracket_below_N_m_s", opt(y.bracket_below), y.bracket_below.has_value(),
      y.min_yaw_damping ? "a spinning hover exists without yaw damping (k_r = 0)" : y.min_reason);
  st["margin_tolerance_N"] = num(y.margin_tolerance);
  st["note"] = y.reason;
  j["yaw_damping_study"] = st;
}

json spinning_json(const eq::SpinningHover& s) {
  json j;
  const bool e = s.exists;
  j["exists"] = e;
  put(j, "margin_N", opt(s.margin), e, s.reason);
  put(j, "body_rate_rad_s", json{num(s.body_rate.x()), num(s.body_rate.y()), num(s.body_rate.z())}, e, s.reason);
  put(j, "yaw_rate_rad_s", num(s.yaw_rate), e, s.reason);
  put(j, "tilt_deg", deg(s.tilt), e, s.reason);
  put(j, "thrusts_N", e ? vec(s.thrusts) : json(nullptr), e, s.reason);
  put(j, "orbit_radius_m", num(s.orbit_radius), e, s.reason);
  put(j, "orbit_speed_m_s", num(s.orbit_speed), e, s.reason);
  j["sense"] = !e ? "none" : (s.sense > 0 ? "ccw" : (s.sense < 0 ? "cw" : "none"));
  // Caps and what decides the margin: of the reported hover, or when none exists of the best
  // point found (the same point as the reason's "best found"); false / null if no point was found.
  std::optional<double> found = s.ipopt.margin;
  if (s.nlopt.margin && (!found || *s.nlopt.margin > *found)) found = s.nlopt.margin;
  j["rate_at_cap"] = found && s.rate_at_cap;
  j["radius_at_cap"] = found && s.radius_at_cap;
  put(j, "decided_by", json(eq::to_string(s.decided_by)), s.decided_by != eq::SpinLimit::kNotFound,
      "no solver converged to a re-checked point");
  yaw_damping_json(j, s.yaw_damping);
  // Rotor drag in the balances (equilibrium/drag_hover.hpp): the CoM offset from the spin axis and
  // the rotor speeds of the reported point.
  j["rotor_drag"] = s.rotor_drag;
  if (s.rotor_drag) {
    put(j, "orbit_offset_m", json{num(s.orbit_offset.x()), num(s.orbit_offset.y()), num(s.orbit_offset.z())}, e,
        s.reason);
    put(j, "rotor_speeds_rad_s", e ? vec(s.rotor_speeds) : json(nullptr), e, s.reason);
  }
  json by;
  put(by, "ccw", opt(s.margin_ccw), s.margin_ccw.has_value(),
      s.reason_ccw.empty() ? "no counter-clockwise relaxed hover point found" : s.reason_ccw);
  put(by, "cw", opt(s.margin_cw), s.margin_cw.has_value(),
      s.reason_cw.empty() ? "no clockwise relaxed hover point found" : s.reason_cw);
  j["margin_by_sense_N"] = by;
  std::optional<double> best = s.ipopt.margin;
  if (s.nlopt.margin && (!best || *s.nlopt.margin > *best)) best = s.nlopt.margin;
  put(j, "best_margin_found_N", opt(best), best.has_value(), "no solver converged");
  j["solvers"] = solvers_json(s.ipopt, s.nlopt, s.solvers_agree, s.disagreement);
  j["theta_pe_zero"] = theta_json(s.theta_pe_zero);
  j["beats_theta_pe_zero"] = s.beats_theta_pe_zero;
  j["reason"] = s.reason;
  return j;
}

/// Geometry-error robustness of a controllable / still verdict (docs/verdict-robustness.md).
json robustness_json(const eq::VerdictRobustness& r) {
  json j;
  j["analysed"] = r.analysed;
  j["position_error_m"] = num(r.position_error);
  j["position_error_box"] = "each body coordinate of each healthy rotor position within +-position_error_m";
  j["axis_error_rad"] = num(r.axis_error);
  j["axis_error_box"] = "each healthy rotor axis tilted by at most axis_error_rad in each of two perpendicular planes";
  const std::string why = r.reason.empty() ? "not computed" : r.reason;
  put(j, "nominal_margin_N", opt(r.nominal_margin), r.nominal_margin.has_value(), why);
  put(j, "worst_case_margin_N", opt(r.worst_case_margin), r.worst_case_margin.has_value(), why);
  put(j, "first_order_margin_N", opt(r.first_order_margin), r.first_order_margin.has_value(), why);
  put(j, "remainder_N", opt(r.remainder), r.remainder.has_value(), why);
  put(j, "found_margin_N", opt(r.found_margin), r.found_margin.has_value(),
      r.analysed ? "at the worst geometry found no still hover exists at all (no thrusts satisfy the relaxation)" : why);
  j["vertices_tried"] = r.vertices_tried;
  if (r.found_offsets.rows() > 0) {
    json f = json::array();
    for (Eigen::Index i = 0; i < r.found_offsets.rows(); ++i)
      f.push_back({{"rotor", r.healthy[static_cast<size_t>(i)] + 1},
                   {"position_offset_m", {num(r.found_offsets(i, 0)), num(r.found_offsets(i, 1)), num(r.found_offsets(i, 2))}},
                   {"axis_tilt_rad", {num(std::atan(r.found_offsets(i, 3))), num(std::atan(r.found_offsets(i, 4)))}}});
    j["found_geometry"] = f;
  } else {
    j["found_geometry"] = nullptr;
    j["found_geometry_reason"] = r.analysed ? "no geometry was searched" : why;
  }
  j["lost_at_found"] = r.lost_at_found;
  j["fragile"] = r.fragile;
  j["method"] = r.method;
  j["reason"] = r.reason;
  return j;
}

json case_json(const eq::FailureCase& c) {
  json j;
  j["failed"] = rotors_1based(c.failed);
  j["verdict"] = eq::to_string(c.verdict);
  j["verdict_reason"] = c.verdict_reason;
  j["controllable"] = controllable_json(c.controllable);
  j["still_hover"] = still_json(c.still);
  j["spinning_hover"] = spinning_json(c.spinning);
  j["robustness"] = robustness_json(c.robustness);
  return j;
}

template <typename... Args>
void pf(std::string& out, const char* fmt, Args... args) {
  const int n = std::snprintf(nullptr, 0, fmt, args...);
  if (n <= 0) return;
  std::string buf(static_cast<size_t>(n) + 1, '\0');
  std::snprintf(buf.data(), buf.size(), fmt, args...);
  out.append(buf.data(), static_cast<size_t>(n));
}

std::string cell(const std::optional<double>& v, const char* fmt = "%.4f") {
  if (!v || !std::isfinite(*v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, *v);
  return buf;
}

/// One line per analysed verdict: "robust" or "FRAGILE" with the certified and found margins.
void robustness_text(std::string& out, const eq::VerdictRobustness& r) {
  if (!r.analysed) return;
  const double mm = r.position_error * 1e3, dg = rad_to_deg(r.axis_error);
  const std::string certified =
      r.worst_case_margin ? "worst-case still margin >= " + cell(r.worst_case_margin, "%.4g") + " N (first order " +
                                cell(r.first_order_margin, "%.4g") + " N, remainder " + cell(r.remainder, "%.3g") + " N)"
                          : std::string("no certified worst case (see the note)");
  pf(out, "  geometry error +-%g mm per coordinate, +-%g deg axis tilt: %s; %s, worst found <= %s%s\n", mm, dg,
     r.fragile ? "FRAGILE" : "robust", certified.c_str(),
     r.found_margin ? (cell(r.found_margin, "%.4g") + " N").c_str() : "(no still hover at all)",
     r.lost_at_found ? " (the verdict is lost there)" : "");
  if (!r.reason.empty()) pf(out, "  robustness note: %s\n", single_line(r.reason).c_str());
}

}  // namespace

std::string hover_after_failure_json(const eq::HoverAfterFailureReport& r, const std::string& airframe_file) {
  json doc;
  doc["airframe"] = {{"file", airframe_file},
                     {"name", r.airframe},
                     {"num_rotors", r.num_rotors},
                     {"weight_N", num(r.weight)}};
  const eq::HoverAfterFailureOptions& o = r.options;
  doc["options"] = {{"max_rate_rad_s", num(o.max_rate)},
                    {"max_orbit_radius_m", num(o.max_orbit_radius)},
                    {"starts", o.starts},
                    {"ipopt_starts", o.ipopt_starts},
                    {"agreement_tolerance_N", num(o.agreement_tolerance)},
                    {"yaw_damping_points", o.yaw_damping_points},
                    {"yaw_damping_range_x_k_ref", num(o.yaw_damping_range)},
                    {"yaw_damping_tolerance", num(o.yaw_damping_tolerance)},
                    {"position_error_m", num(o.robustness.position_error)},
                    {"axis_error_rad", num(o.robustness.axis_error)},
                    {"margins", "N of rotor thrust: min_i min(F_i - F_min,i, F_max,i - F_i), F = k u"}};
  doc["cases"] = json::array();
  for (const auto& c : r.cases) doc["cases"].push_back(case_json(c));
  return doc.dump(2) + "\n";
}

std::string hover_after_failure_text(const eq::HoverAfterFailureReport& r, const std::string& airframe_file) {
  std::string out;
  pf(out, "Hover after rotor failure: %s (%s, %d rotors, m g = %.4f N)\n", single_line(r.airframe).c_str(),
     single_line(airframe_file).c_str(), r.num_rotors, r.weight);
  pf(out, "Margins in N of rotor thrust; spinning hover with |yaw rate| <= %g rad/s, orbit radius <= %g m.\n\n",
     r.options.max_rate, r.options.max_orbit_radius);
  if (!r.cases.empty() && r.cases.front().spinning.rotor_drag)
    out += "Rotor drag of the airframe is in the spinning-hover balances (docs/rotor-drag.md).\n\n";
  pf(out, "%-8s %-12s %-9s %-9s %-7s %-9s %-9s %-7s %-8s %-6s %-10s\n", "failed", "verdict", "kernel t*", "still N",
     "tilt", "spin N", "yaw r/s", "tilt", "R m", "agree", "spin set by");
  for (const auto& c : r.cases) {
    std::string f;
    for (size_t i = 0; i < c.failed.size(); ++i) f += (i ? "," : "") + std::to_string(c.failed[i] + 1);
    const eq::SpinningHover& s = c.spinning;
    const bool se = s.exists;
    const char* limit = s.decided_by == eq::SpinLimit::kVehicle              ? "vehicle"
                        : s.decided_by == eq::SpinLimit::kRateCap            ? "rate cap"
                        : s.decided_by == eq::SpinLimit::kRadiusCap          ? "radius cap"
                        : s.decided_by == eq::SpinLimit::kRateAndRadiusCaps ? "both caps"
                                                                              : "-";
    pf(out, "%-8s %-12s %-9s %-9s %-7s %-9s %-9s %-7s %-8s %-6s %-10s\n", f.c_str(), eq::to_string(c.verdict),
       cell(c.controllable.kernel_margin, "%.3g").c_str(), cell(c.still.margin).c_str(),
       cell(c.still.tilt ? std::optional<double>(rad_to_deg(*c.still.tilt)) : std::nullopt, "%.2f").c_str(),
       cell(s.margin).c_str(), se ? cell(s.yaw_rate, "%.3f").c_str() : "-",
       se ? cell(rad_to_deg(s.tilt), "%.2f").c_str() : "-", se ? cell(s.orbit_radius, "%.4f").c_str() : "-",
       se ? (s.solvers_agree ? "yes" : "NO") : "-", limit);
  }
  out += "\n";
  pf(out, "spin set by: what decides the spinning margin (of the best point found when there is no hover): the "
          "vehicle, or the cap --max-rate = %g rad/s / --max-orbit-radius = %g m (then the figure is the cap's).\n\n",
     r.options.max_rate, r.options.max_orbit_radius);
  for (const auto& c : r.cases) {
    std::string f;
    for (size_t i = 0; i < c.failed.size(); ++i) f += (i ? "," : "") + std::to_string(c.failed[i] + 1);
    pf(out, "failed %s: %s: %s\n", f.c_str(), eq::to_string(c.verdict), single_line(c.verdict_reason).c_str());
    const eq::ThetaPeZero& t = c.spinning.theta_pe_zero;
    if (t.applies && t.margin && c.spinning.margin)
      pf(out, "  theta_PE = 0 (optimise-phiPE): margin %.6f N at phi_PE = %.4f deg; the wider family %s (%.6f N)\n",
         *t.margin, rad_to_deg(t.phi_pe.value_or(0.0)), c.spinning.beats_theta_pe_zero ? "beats it" : "does not beat it",
         *c.spinning.margin);
    if (t.applies && c.spinning.rotor_drag && !t.reason.empty())
      pf(out, "  (the theta_PE = 0 figure is the %s; the spinning search solves the full rotor-drag balances)\n",
         single_line(t.reason).c_str());
    if (!c.spinning.reason.empty() && c.spinning.exists)
      pf(out, "  spinning hover note: %s\n", single_line(c.spinning.reason).c_str());
    const eq::YawDampingStudy& y = c.spinning.yaw_damping;
    if (y.computed) {
      if (y.min_yaw_damping)
        pf(out, "  yaw damping (none in the airframe): least body yaw damping k_r with a spinning hover %.6g N m s/rad "
                "(margin there %.4g N)\n",
           *y.min_yaw_damping, y.margin_at_min.value_or(0.0));
      else
        pf(out, "  yaw damping (none in the airframe): %s\n", single_line(y.min_reason).c_str());
      out += "  margin vs k_r [N m s/rad: N]:";
      for (const eq::YawDampingPoint& p : y.sweep) {
        pf(out, " %.4g: %s", p.yaw_damping, cell(p.margin, "%.4f").c_str());
        if (p.rate_at_cap) out += " (rate cap)";
      }
      out += "\n";
    }
    robustness_text(out, c.robustness);
  }
  return out;
}

}  // namespace ftmr::io
