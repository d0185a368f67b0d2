// Output of the recovery envelopes and the shard files (include/ftmr/io/envelope_io.hpp).
#include "ftmr/io/envelope_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <utility>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "ftmr/core/constants.hpp"
#include "ftmr/core/format.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/escape.hpp"
#include "ftmr/io/gnuplot.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/scenario/vehicle_values.hpp"

namespace ftmr::io {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = kRadPerDeg;
constexpr const char* kFormat = "ftmr-envelope-shard";
constexpr int kVersion = 5;  // 2: parameter uncertainty; 3: allocation, BSC filter, value sources; 4: early end;
                              // 5: header and case digests (io/shard_io.hpp)

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// A grid coordinate in degrees, rounded to 1e-9 deg (lo + i step in radians does not convert
/// back to the typed decimal exactly).
double grid_deg(double rad) { return std::round(rad / kDeg * 1e9) / 1e9; }

[[noreturn]] void bad_flag(const std::string& flag, const std::string& cond, const std::string& got) {
  throw BadInput(flag + ": expected " + cond + ", got " + got);
}

std::vector<VirtualControl> laws_of(const std::string& s) {
  if (s == "PD") return {VirtualControl::kPD};
  if (s == "SMC") return {VirtualControl::kSMC};
  if (s == "BSC") return {VirtualControl::kBSC};
  if (s == "all") return {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC};
  bad_flag("--controller", "PD, SMC, BSC or all", "'" + s + "'");
}

std::optional<VirtualControl> law_named(const std::string& s) {
  for (VirtualControl v : {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC})
    if (s == to_string(v)) return v;
  return std::nullopt;
}

std::optional<ClosedLoopStatus> loop_status_named(const std::string& s) {
  for (ClosedLoopStatus v : {ClosedLoopStatus::kCompleted, ClosedLoopStatus::kCrashed,
                             ClosedLoopStatus::kControllerFailed, ClosedLoopStatus::kSimulatorRejected})
    if (s == to_string(v)) return v;
  return std::nullopt;
}

const char* method_name(HorizonMethod m) { return m == HorizonMethod::kPruned ? "pruned" : "dense_grid"; }

void range_of(const std::vector<double>& v, const char* flag, double* lo, double* hi) {
  if (v.size() != 2) bad_flag(flag, "two values LO HI (deg)", std::to_string(v.size()) + " values");
  for (double x : v)
    if (!(std::isfinite(x) && std::abs(x) < 90)) bad_flag(flag, "LO HI with |.| < 90 (deg)", format_number(x));
  if (!(v[1] >= v[0])) bad_flag(flag, "LO <= HI (deg)", format_number(v[0]) + " " + format_number(v[1]));
  *lo = v[0] * kDeg;
  *hi = v[1] * kDeg;
}

}  // namespace

EnvelopeOptions envelope_options_from_args(const EnvelopeArgs& a, const Airframe& airframe) {
  EnvelopeOptions o;
  o.failed_rotor = rotor_from_cli(a.failed_rotor, static_cast<int>(airframe.rotors.size()), "--failed-rotor");
  range_of(a.phi0_range_deg, "--phi0-range", &o.phi0_lo, &o.phi0_hi);
  range_of(a.theta0_range_deg, "--theta0-range", &o.theta0_lo, &o.theta0_hi);
  if (!a.step_deg) bad_flag("--step", "a grid step (deg)", "none");
  if (!(std::isfinite(*a.step_deg) && *a.step_deg > 0)) bad_flag("--step", "> 0 (deg)", format_number(*a.step_deg));
  o.step = *a.step_deg * kDeg;
  o.controllers = laws_of(a.controller);
  // Vehicle values: the setup's choice, then each flag (docs/vehicle-defaults.md).
  EnvelopeValueChoices choice;
  if (a.setup == "paper")
    choice = {ValueSource::kPaper, ValueSource::kPaper, ValueSource::kPaper, ValueSource::kPaper};
  else if (a.setup != "ftmr")
    bad_flag("--setup", "ftmr (every vehicle value derived) or paper (40 deg, unclipped, paper gains, 100 rad/s)",
             "'" + a.setup + "'");
  if (a.phi_pe.size() == 1 && (a.phi_pe[0] == "paper" || a.phi_pe[0] == "optimal")) {
    choice.phi_pe = a.phi_pe[0] == "paper" ? ValueSource::kPaper : ValueSource::kDerived;
  } else if (!a.phi_pe.empty()) {
    choice.phi_pe = ValueSource::kGiven;
    o.phi_pe.clear();
    for (const std::string& t : a.phi_pe) {
      const std::optional<double> n = number_from_text(t);
      if (!n) bad_flag("--phi-pe", "degrees (one or more), paper (40 deg) or optimal (this vehicle's optimum)", "'" + t + "'");
      const double p = *n;
      if (!(std::abs(p) < 90)) bad_flag("--phi-pe", "values with |.| < 90 (deg)", format_number(p));
      if (std::find(o.phi_pe.begin(), o.phi_pe.end(), p * kDeg) != o.phi_pe.end())
        bad_flag("--phi-pe", "distinct values (deg)", format_number(p) + " twice");
      o.phi_pe.push_back(p * kDeg);
    }
  }
  if (!a.gains.empty()) {
    choice.gains = ValueSource::kGiven;
    if (a.gains == "paper") o.gains = GainPreset::kPaper;
    else if (a.gains == "code") o.gains = GainPreset::kCode;
    else bad_flag("--gains", "paper or code", "'" + a.gains + "'");
  }
  if (!a.thrust_allocation.empty()) {
    const std::string& t = a.thrust_allocation;
    if (t == "derived") {
      choice.allocation = ValueSource::kDerived;
    } else if (t == "unclipped" || t == "limit_aware") {
      choice.allocation = ValueSource::kGiven;
      o.allocation = t == "unclipped" ? ThrustAllocation::kUnclipped : ThrustAllocation::kLimitAware;
    } else {
      bad_flag("--thrust-allocation", "unclipped, limit_aware or derived", "'" + t + "'");
    }
  }
  if (!a.bsc_filter.empty()) {
    const std::string& b = a.bsc_filter;
    if (b == "spin_scaled") {
      choice.bsc_filter = ValueSource::kDerived;
    } else if (b == "code") {
      choice.bsc_filter = ValueSource::kPaper;
    } else {
      const std::optional<double> v = number_from_text(b);
      if (!v || !(*v > 0))
        bad_flag("--bsc-filter", "spin_scaled, code (100 rad/s) or a bandwidth > 0 rad/s", "'" + b + "'");
      choice.bsc_filter = ValueSource::kGiven;
      o.bsc_filter_bandwidth = *v;
    }
  }
  parse_shard_arg(a.shard, "--shard", &o.shard_index, &o.shard_count);
  if (a.dt) {
    if (!(std::isfinite(*a.dt) && *a.dt > 0)) bad_flag("--dt", "> 0 (s)", format_number(*a.dt));
    o.dt = *a.dt;
  }
  if (a.duration) {
    if (!(std::isfinite(*a.duration) && *a.duration > 0)) bad_flag("--duration", "> 0 (s)", format_number(*a.duration));
    o.duration = *a.duration;
  }
  if (a.pe_tolerance_deg) {
    if (!(std::isfinite(*a.pe_tolerance_deg) && *a.pe_tolerance_deg > 0))
      bad_flag("--pe-tolerance", "> 0 (deg)", format_number(*a.pe_tolerance_deg));
    o.pe_tolerance = *a.pe_tolerance_deg * kDeg;
  }
  if (!a.rates_deg_s.empty()) {
    if (a.rates_deg_s.size() != 3)
      bad_flag("--rates", "three values P Q R (deg/s)", std::to_string(a.rates_deg_s.size()) + " values");
    for (double x : a.rates_deg_s)
      if (!std::isfinite(x)) bad_flag("--rates", "finite values (deg/s)", format_number(x));
    o.p0 = a.rates_deg_s[0] * kDeg;
    o.q0 = a.rates_deg_s[1] * kDeg;
    o.r0 = a.rates_deg_s[2] * kDeg;
  }
  if (a.vz0) {
    if (!std::isfinite(*a.vz0)) bad_flag("--vz0", "a finite value (m/s)", format_number(*a.vz0));
    o.vz0 = *a.vz0;
  }
  if (a.z0) {
    if (!(std::isfinite(*a.z0) && *a.z0 > 0)) bad_flag("--z0", "a finite value > 0 (m above the ground)", format_number(*a.z0));
    o.z0 = *a.z0;
  }
  o.attitude_replanning = a.replan;
  o.early_end.enabled = !a.full_duration;
  if (a.hold_periods) {
    if (!(std::isfinite(*a.hold_periods) && *a.hold_periods >= 0 && *a.hold_periods <= 1e6))
      bad_flag("--hold-periods", "a number of PE periods in [0, 1e6]", format_number(*a.hold_periods));
    if (a.full_duration) bad_flag("--hold-periods", "no --full-duration (it sets the early end)", "both");
    o.early_end.periods = *a.hold_periods;
  }
  const std::pair<const char*, const std::optional<double>*> fr[] = {{"--uncertainty-mass", &a.uncertainty_mass},
                                                                    {"--uncertainty-inertia", &a.uncertainty_inertia},
                                                                    {"--uncertainty-thrust", &a.uncertainty_thrust}};
  double* dst[] = {&o.uncertainty.mass, &o.uncertainty.inertia, &o.uncertainty.thrust};
  bool any = false;
  for (int i = 0; i < 3; ++i)
    if (*fr[i].second) {
      const double f = **fr[i].second;
      if (!(std::isfinite(f) && f >= 0 && f <= 0.5)) bad_flag(fr[i].first, "a fraction in [0, 0.5]", format_number(f));
      *dst[i] = f;
      any = true;
    }
  if (a.draws) {
    if (*a.draws < 1 || *a.draws > 1000) bad_flag("--draws", "1..1000", std::to_string(*a.draws));
    o.uncertainty.draws = *a.draws;
  } else if (any) {
    bad_flag("--draws", "a number of draws per cell (1..1000) with --uncertainty-*", "none");
  }
  if (a.seed) {
    if (!a.draws) bad_flag("--seed", "--draws (the seed is of the uncertainty draws)", "--seed alone");
    o.uncertainty.seed = *a.seed;
  }
  std::string why;
  if (!o.IsValid(&why)) throw BadInput("EnvelopeOptions." + why);
  try {
    resolve_envelope_values(o, airframe, choice);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("--airframe / --failed-rotor / --phi-pe: ") + e.what());
  }
  if (!o.IsValid(&why)) throw BadInput("EnvelopeOptions." + why);
  return o;
}

EnvelopeKeyNames envelope_key_names() {
  EnvelopeKeyNames k;
  k.step = "--step";
  k.range = "--phi0-range x --theta0-range";
  k.dt = "--dt";
  k.duration = "--duration";
  k.in_degrees = true;
  return k;
}

// ------------------------------------------------------------------------- report output

namespace {

json cell_record(const EnvelopeReport& r, const EnvelopeCase& cs, size_t c) {
  const EnvelopeVerdict v = envelope_verdict(cs, c);
  const size_t b = static_cast<size_t>(v.best);
  const EnvelopeRun& run = cs.runs[c][b];
  const EnvelopeCertificate& cert = cs.certificates[b];
  json reasons = json::object();
  json j;
  j["case"] = cs.index;
  j["phi0_deg"] = grid_deg(r.phi0[static_cast<size_t>(cs.index / r.n_theta)]);
  j["theta0_deg"] = grid_deg(r.theta0[static_cast<size_t>(cs.index % r.n_theta)]);
  j["controller"] = to_string(r.options.controllers[c]);
  j["class"] = to_string(v.klass);
  j["certified"] = v.certified;
  j["simulated_recovered"] = v.simulated_recovered;
  j["certified_but_failed"] = v.certified_but_failed;
  j["best_phi_pe_deg"] = grid_deg(r.phi_pe[b]);
  j["best_certified"] = cert.certified;
  if (cert.certified) {
    j["horizon_s"] = num(cert.horizon_s);
  } else {
    j["horizon_s"] = nullptr;
    reasons["horizon_s"] = "not certified: " + cert.reason;
  }
  j["max_attitude_error_deg"] = num(run.max_attitude_error_rad / kDeg);
  j["saturation_time_s"] = num(run.sat_time_s);
  j["saturation_excess_N"] = num(run.sat_excess_max_N);
  j["status"] = to_string(run.status);
  if (run.crash_time_s) {
    j["crash_time_s"] = num(*run.crash_time_s);
  } else {
    j["crash_time_s"] = nullptr;
    reasons["crash_time_s"] = "no crash";
  }
  j["final_pe_error_deg"] = num(run.final_pe_error_rad / kDeg);
  j["t_end_s"] = num(run.t_end_s);
  j["ended_early"] = run.ended_early;
  if (r.options.uncertainty.draws > 0) {
    j["draws"] = r.options.uncertainty.draws;
    j["draws_certified"] = cert.draws_certified;
    j["draws_recovered"] = run.draws_recovered;
    j["worst_draw"] = run.worst_draw;
  }
  for (const char* k : {"max_attitude_error_deg", "saturation_time_s", "saturation_excess_N", "final_pe_error_deg"})
    if (j[k].is_null()) reasons[k] = "not finite (the simulation diverged)";
  if (r.phi_pe.size() > 1) {
    json cands = json::array();
    for (size_t p = 0; p < r.phi_pe.size(); ++p) {
      const EnvelopeRun& e = cs.runs[c][p];
      const EnvelopeCertificate& ce = cs.certificates[p];
      json k;
      k["phi_pe_deg"] = grid_deg(r.phi_pe[p]);
      k["certified"] = ce.certified;
      k["horizon_s"] = ce.certified ? num(ce.horizon_s) : json(nullptr);
      k["certificate_reason"] = ce.reason;
      k["simulated_recovered"] = e.recovered;
      k["max_attitude_error_deg"] = num(e.max_attitude_error_rad / kDeg);
      k["saturation_time_s"] = num(e.sat_time_s);
      k["saturation_excess_N"] = num(e.sat_excess_max_N);
      k["crash_time_s"] = e.crash_time_s ? num(*e.crash_time_s) : json(nullptr);
      k["final_pe_error_deg"] = num(e.final_pe_error_rad / kDeg);
      json why = json::object();
      if (!ce.certified) why["horizon_s"] = "not certified: " + ce.reason;
      if (!e.crash_time_s) why["crash_time_s"] = "no crash";
      for (const char* f : {"max_attitude_error_deg", "saturation_time_s", "saturation_excess_N", "final_pe_error_deg"})
        if (k[f].is_null()) why[f] = "not finite (the simulation diverged)";
      if (!why.empty()) k["null_reasons"] = why;
      cands.push_back(k);
    }
    j["candidates"] = cands;
  }
  if (!reasons.empty()) j["null_reasons"] = reasons;
  return j;
}

json deg_list(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(grid_deg(x));
  return a;
}

json settings_json(const EnvelopeReport& r) {
  const EnvelopeOptions& o = r.options;
  json s;
  s["phi0_range_deg"] = {grid_deg(o.phi0_lo), grid_deg(o.phi0_hi)};
  s["theta0_range_deg"] = {grid_deg(o.theta0_lo), grid_deg(o.theta0_hi)};
  s["step_deg"] = grid_deg(o.step);
  json laws = json::array();
  for (VirtualControl v : o.controllers) laws.push_back(to_string(v));
  s["controllers"] = laws;
  s["gains"] = to_string(o.gains);
  s["phi_pe_deg"] = deg_list(r.phi_pe);
  s["phi_pe_rejected_deg"] = deg_list(r.phi_pe_rejected);
  s["thrust_allocation"] = to_string(o.allocation);
  s["bsc_filter_rad_s"] = num(o.bsc_filter_bandwidth);
  const EnvelopeValueSources& vs = o.sources;
  s["vehicle_values"] = {{"phi_pe_source", to_string(vs.phi_pe)},         {"phi_pe_reason", vs.phi_pe_reason},
                         {"thrust_allocation_source", to_string(vs.allocation)},
                         {"thrust_allocation_reason", vs.allocation_reason},
                         {"gains_source", to_string(vs.gains)},           {"gains_reason", vs.gains_reason},
                         {"bsc_filter_source", to_string(vs.bsc_filter)}, {"bsc_filter_reason", vs.bsc_filter_reason}};
  s["z0_m"] = num(o.z0);
  s["body_rates_deg_s"] = {num(o.p0 / kDeg), num(o.q0 / kDeg), num(o.r0 / kDeg)};
  s["vz0_m_s"] = num(o.vz0);
  s["dt_s"] = num(o.dt);
  s["duration_s"] = num(o.duration);
  s["excess_threshold_N"] = num(o.excess_threshold);
  s["pe_tolerance_deg"] = num(o.pe_tolerance / kDeg);
  s["attitude_replanning"] = o.attitude_replanning;
  s["asmp_horizon"] = "minimal_certified";
  s["asmp_horizon_fallback_s"] = num(o.asmp_horizon_fallback);
  s["horizon_search"] = {{"T_min_s", num(o.horizon_search.T_min)},
                         {"T_max_s", num(o.horizon_search.T_max)},
                         {"grid", o.horizon_search.grid},
                         {"tol_s", num(o.horizon_search.tol)},
                         {"method", method_name(o.horizon_search.method)}};
  s["certificate"] = "eq. (29) (Proposition 2, generalised as planner/asmp.hpp) on the first ASMP; no PSMP leg, so no (35)";
  const EnvelopeUncertainty& u = o.uncertainty;
  s["uncertainty"] = {{"draws", u.draws},
                      {"mass_fraction", num(u.mass)},
                      {"inertia_fraction", num(u.inertia)},
                      {"thrust_limit_fraction", num(u.thrust)},
                      {"seed", u.seed},
                      {"model", u.draws > 0 ? "true vehicle of draw d: m (1 + d_m), I (1 + d_I), F_max (1 + d_F), "
                                              "d ~ U[-fraction, fraction] seeded by (seed, cell, draw); planner, "
                                              "certificate and FTC keep the nominal model; certified / recovered "
                                              "only if so for every draw; figures of the worst draw"
                                            : "none (the nominal vehicle)"}};
  s["recovered"] = "no crash and |phi - phi_PE| + |theta| <= pe_tolerance at the end of the run";
  const EnvelopeEarlyEnd& ee = o.early_end;
  if (ee.enabled)
    s["early_end"] = {{"enabled", true},
                      {"attitude_tolerance_deg", num(ee.attitude_fraction * o.pe_tolerance / kDeg)},
                      {"rate_fraction_of_pe_spin", num(ee.rate_fraction)},
                      {"vz_tolerance_m_s", num(ee.vz_tolerance)},
                      {"hold_pe_periods", num(ee.periods)},
                      {"rule", "a run ends (recovered) once, after the ASMP, every sample of hold_pe_periods PE "
                               "periods has |phi - phi_PE| + |theta| <= attitude_tolerance, |p| + |q - q_PE| + "
                               "|r - r_PE| <= rate_fraction |psi_dot_PE| and |v_z| <= vz_tolerance; a crash ends "
                               "it as before"},
                      {"figures", "max_attitude_error, saturation_time, saturation_excess, final_pe_error: up to "
                                  "the early end, over [0, t_end_s] (exactly those of a run of duration t_end_s)"}};
  else
    s["early_end"] = {{"enabled", false}, {"figures", "over the full duration (or up to the crash)"}};
  return s;
}

}  // namespace

std::string envelope_json(const EnvelopeReport& r, const EnvelopeSource& src) {
  json j;
  j["tool"] = "verify-envelope";
  j["airframe"] = {{"file", src.airframe_file}, {"name", src.airframe_name}};
  j["failed_rotor"] = rotor_to_cli(r.options.failed_rotor);
  j["settings"] = settings_json(r);
  j["grid"] = {{"n_phi0", r.n_phi}, {"n_theta0", r.n_theta}, {"cells", r.total_cases}};
  if (r.options.shard_count > 1)
    j["shard"] = {{"index", r.options.shard_index}, {"count", r.options.shard_count}, {"cases", r.cases.size()}};
  j["status"] = to_string(r.status);
  j["message"] = r.message;
  json summary = json::object();
  for (const EnvelopeSummary& s : r.summaries) {
    json k;
    k["cells"] = s.cells;
    k["certified"] = s.certified;
    k["simulated_recovered"] = s.simulated_recovered;
    k["certified_and_recovered"] = s.certified_and_recovered;
    k["certified_but_failed"] = s.certified_but_failed;
    k["class_counts"] = {{"certified", s.certified_class},
                         {"simulated_only", s.simulated_only},
                         {"failed", s.failed},
                         {"certified_but_failed", s.certified_but_failed}};
    if (s.certified_share) {
      k["certified_share"] = num(*s.certified_share);
    } else {
      k["certified_share"] = nullptr;
      k["null_reasons"] = {{"certified_share", "no cell recovered in simulation"}};
    }
    if (s.mean_max_attitude_error_rad) {
      k["mean_max_attitude_error_deg"] = num(*s.mean_max_attitude_error_rad / kDeg);
    } else {
      k["mean_max_attitude_error_deg"] = nullptr;
      k["null_reasons"]["mean_max_attitude_error_deg"] = "no cell";
    }
    json bad = json::array();
    for (long i : s.certified_but_failed_cases)
      {
      json item;
      item["case"] = i;
      item["phi0_deg"] = grid_deg(r.phi0[static_cast<size_t>(i / r.n_theta)]);
      item["theta0_deg"] = grid_deg(r.theta0[static_cast<size_t>(i % r.n_theta)]);
      bad.push_back(item);
    }
    k["certified_but_failed_cells"] = bad;
    summary[to_string(s.law)] = k;
  }
  j["summary"] = summary;
  json cells = json::array();
  for (const EnvelopeCase& cs : r.cases)
    for (size_t c = 0; c < r.options.controllers.size(); ++c) cells.push_back(cell_record(r, cs, c));
  j["cells"] = cells;
  return j.dump(1) + "\n";
}

std::vector<std::string> envelope_value_lines(const EnvelopeOptions& o) {
  const EnvelopeValueSources& v = o.sources;
  auto fixed = [](double x, int digits) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, x);
    return std::string(b);
  };
  std::string pe;
  for (double p : o.phi_pe) pe += (pe.empty() ? "" : " ") + fixed(p / kDeg, 3);
  return {"phi_PE " + pe + " deg [" + to_string(v.phi_pe) + "]: " + v.phi_pe_reason,
          std::string("thrust allocation ") + to_string(o.allocation) + " [" + to_string(v.allocation) +
              "]: " + v.allocation_reason,
          std::string("SMC gains ") + to_string(o.gains) + " [" + to_string(v.gains) + "]: " + v.gains_reason,
          "BSC command filter " + fixed(o.bsc_filter_bandwidth, 1) + " rad/s [" + to_string(v.bsc_filter) +
              "]: " + v.bsc_filter_reason};
}

std::string envelope_text(const EnvelopeReport& r, const EnvelopeSource& src) {
  std::ostringstream t;
  char buf[256];
  t << "recovery envelope of " << single_line(src.airframe_name) << " (" << single_line(src.airframe_file)
    << "), rotor " << rotor_to_cli(r.options.failed_rotor) << " lost\n";
  std::snprintf(buf, sizeof buf, "phi0 [%g, %g] deg x theta0 [%g, %g] deg, step %g deg: %d x %d = %ld cells",
                grid_deg(r.options.phi0_lo), grid_deg(r.options.phi0_hi), grid_deg(r.options.theta0_lo),
                grid_deg(r.options.theta0_hi), grid_deg(r.options.step), r.n_phi, r.n_theta, r.total_cases);
  t << buf;
  if (r.options.shard_count > 1)
    t << "; shard " << r.options.shard_index << "/" << r.options.shard_count << ": " << r.cases.size() << " cases";
  t << "\nphi_PE candidates (deg):";
  for (double p : r.phi_pe) t << " " << grid_deg(p);
  t << "\n";
  for (const std::string& line : envelope_value_lines(r.options)) t << single_line(line) << "\n";
  if (const EnvelopeUncertainty& u = r.options.uncertainty; u.draws > 0) {
    std::snprintf(buf, sizeof buf,
                  "parameter uncertainty: %d true vehicles per cell (seed %llu): mass +-%g %%, inertia +-%g %%, "
                  "F_max +-%g %%; nominal model on board; a cell counts only if it holds for every draw\n",
                  u.draws, static_cast<unsigned long long>(u.seed), 100 * u.mass, 100 * u.inertia, 100 * u.thrust);
    t << buf;
  }
  t << "\n";
  std::snprintf(buf, sizeof buf, "%-5s %7s %9s %10s %12s %9s %7s %12s %14s %9s\n", "law", "cells", "certified",
                "recovered", "cert.&recov.", "sim.only", "failed", "cert.failed", "certified_share", "mean_att");
  // certified / recovered: some phi_PE candidate certified / recovered; sim.only, failed,
  // cert.failed: the classes of docs/envelope.md.
  t << buf;
  for (const EnvelopeSummary& s : r.summaries) {
    char share[32] = "-";
    if (s.certified_share) std::snprintf(share, sizeof share, "%.4f", *s.certified_share);
    char att[32] = "-";
    if (s.mean_max_attitude_error_rad) std::snprintf(att, sizeof att, "%.2f", *s.mean_max_attitude_error_rad / kDeg);
    std::snprintf(buf, sizeof buf, "%-5s %7ld %9ld %10ld %12ld %9ld %7ld %12ld %14s %8s\n", to_string(s.law),
                  s.cells, s.certified, s.simulated_recovered, s.certified_and_recovered, s.simulated_only, s.failed,
                  s.certified_but_failed, share, att);
    t << buf;
  }
  t << "\ncertified_share = certified cells / simulated-safe cells (recovered); mean_att in deg\n";
  {
    long runs = 0, early = 0;
    for (const EnvelopeCase& cs : r.cases)
      for (const auto& per : cs.runs)
        for (const EnvelopeRun& e : per) {
          ++runs;
          early += e.ended_early;
        }
    const EnvelopeEarlyEnd& ee = r.options.early_end;
    char line[512];
    if (ee.enabled)
      std::snprintf(line, sizeof line,
                    "early end: %ld of %ld (cell, controller, phi_PE) runs ended once they held the PE (%g deg, %g x PE spin rate, "
                    "%g m/s) for %g PE periods; their figures are up to the early end (t_end_s)\n",
                    early, runs, ee.attitude_fraction * r.options.pe_tolerance / kDeg, ee.rate_fraction,
                    ee.vz_tolerance, ee.periods);
    else
      std::snprintf(line, sizeof line, "early end: off (--full-duration): every run flies %g s unless it crashes\n",
                    r.options.duration);
    t << line;
  }
  t << "status: " << to_string(r.status) << " (" << r.message << ")\n";
  return t.str();
}

std::string envelope_csv(const EnvelopeReport& r) {
  std::ostringstream s;
  s.precision(10);
  s << "case,phi0_deg,theta0_deg,controller,class,certified,simulated_recovered,certified_but_failed,"
       "best_phi_pe_deg,horizon_s,max_attitude_error_deg,saturation_time_s,saturation_excess_N,crash_time_s,"
       "final_pe_error_deg,t_end_s,ended_early\n";
  auto f = [&](double v) {
    if (std::isfinite(v)) s << v;
  };
  for (const EnvelopeCase& cs : r.cases)
    for (size_t c = 0; c < r.options.controllers.size(); ++c) {
      const EnvelopeVerdict v = envelope_verdict(cs, c);
      const size_t b = static_cast<size_t>(v.best);
      const EnvelopeRun& run = cs.runs[c][b];
      s << cs.index << ',' << grid_deg(r.phi0[static_cast<size_t>(cs.index / r.n_theta)]) << ','
        << grid_deg(r.theta0[static_cast<size_t>(cs.index % r.n_theta)]) << ',' << to_string(r.options.controllers[c])
        << ',' << to_string(v.klass) << ',' << v.certified << ',' << v.simulated_recovered << ','
        << v.certified_but_failed << ',';
      f(grid_deg(r.phi_pe[b]));
      s << ',';
      if (cs.certificates[b].certified) f(cs.certificates[b].horizon_s);
      s << ',';
      f(run.max_attitude_error_rad / kDeg);
      s << ',';
      f(run.sat_time_s);
      s << ',';
      f(run.sat_excess_max_N);
      s << ',';
      if (run.crash_time_s) f(*run.crash_time_s);
      s << ',';
      f(run.final_pe_error_rad / kDeg);
      s << ',';
      f(run.t_end_s);
      s << ',' << run.ended_early << '\n';
    }
  return s.str();
}

// ------------------------------------------------------------------------- shard files

namespace {

json options_json(const EnvelopeOptions& o) {
  json j;
  j["phi0_lo_rad"] = o.phi0_lo;
  j["phi0_hi_rad"] = o.phi0_hi;
  j["theta0_lo_rad"] = o.theta0_lo;
  j["theta0_hi_rad"] = o.theta0_hi;
  j["step_rad"] = o.step;
  j["failed_rotor_index"] = o.failed_rotor;
  json laws = json::array();
  for (VirtualControl v : o.controllers) laws.push_back(to_string(v));
  j["controllers"] = laws;
  j["gains"] = to_string(o.gains);
  j["phi_pe_rad"] = o.phi_pe;
  j["thrust_allocation"] = to_string(o.allocation);
  j["bsc_filter_rad_s"] = o.bsc_filter_bandwidth;
  const EnvelopeValueSources& vs = o.sources;
  j["sources"] = {{"phi_pe", to_string(vs.phi_pe)},         {"phi_pe_reason", vs.phi_pe_reason},
                  {"allocation", to_string(vs.allocation)}, {"allocation_reason", vs.allocation_reason},
                  {"gains", to_string(vs.gains)},           {"gains_reason", vs.gains_reason},
                  {"bsc_filter", to_string(vs.bsc_filter)}, {"bsc_filter_reason", vs.bsc_filter_reason}};
  j["z0_m"] = o.z0;
  j["body_rates_rad_s"] = {o.p0, o.q0, o.r0};
  j["vz0_m_s"] = o.vz0;
  j["dt_s"] = o.dt;
  j["duration_s"] = o.duration;
  j["excess_threshold_N"] = o.excess_threshold;
  j["pe_tolerance_rad"] = o.pe_tolerance;
  j["horizon_search"] = {{"T_min_s", o.horizon_search.T_min},
                         {"T_max_s", o.horizon_search.T_max},
                         {"grid", o.horizon_search.grid},
                         {"tol_s", o.horizon_search.tol},
                         {"method", method_name(o.horizon_search.method)}};
  j["asmp_horizon_fallback_s"] = o.asmp_horizon_fallback;
  j["attitude_replanning"] = o.attitude_replanning;
  j["early_end"] = {{"enabled", o.early_end.enabled},
                    {"attitude_fraction", o.early_end.attitude_fraction},
                    {"rate_fraction", o.early_end.rate_fraction},
                    {"vz_tolerance_m_s", o.early_end.vz_tolerance},
                    {"periods", o.early_end.periods}};
  j["uncertainty"] = {{"mass", o.uncertainty.mass},
                      {"inertia", o.uncertainty.inertia},
                      {"thrust", o.uncertainty.thrust},
                      {"draws", o.uncertainty.draws},
                      {"seed", o.uncertainty.seed}};
  return j;
}

/// A double as JSON, exactly (nlohmann prints the shortest text that reads back to the same
/// double); null when not finite (read back as NaN, or +inf for final_pe_error_rad).
json lossless(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json case_json(const EnvelopeCase& cs) {
  json j;
  j["case"] = cs.index;
  json certs = json::array();
  for (const EnvelopeCertificate& c : cs.certificates)
  {
    json k;
    k["certified"] = c.certified;
    k["horizon_s"] = lossless(c.horizon_s);
    k["certificates"] = c.certificates;
    k["reason"] = c.reason;
    k["draws_certified"] = c.draws_certified;
    certs.push_back(k);
  }
  j["certificates"] = certs;
  json runs = json::array();
  for (const auto& per : cs.runs) {
    json a = json::array();
    for (const EnvelopeRun& e : per) {
      json k;
      k["recovered"] = e.recovered;
      k["status"] = to_string(e.status);
      k["crashed"] = e.crash_time_s.has_value();
      k["crash_time_s"] = e.crash_time_s ? lossless(*e.crash_time_s) : json(nullptr);
      k["max_attitude_error_rad"] = lossless(e.max_attitude_error_rad);
      k["sat_time_s"] = lossless(e.sat_time_s);
      k["sat_excess_max_N"] = lossless(e.sat_excess_max_N);
      k["final_pe_error_rad"] = lossless(e.final_pe_error_rad);
      k["worst_draw"] = e.worst_draw;
      k["draws_recovered"] = e.draws_recovered;
      k["t_end_s"] = lossless(e.t_end_s);
      k["ended_early"] = e.ended_early;
      a.push_back(k);
    }
    runs.push_back(a);
  }
  j["runs"] = runs;
  return j;
}

/// Reader with "<file>:<line>: <key>: expected ..." errors.
struct Reader {
  std::string where;  ///< "<file>:<line>"
  [[noreturn]] void fail(const std::string& key, const std::string& cond) const {
    throw BadInput(where + ": " + key + ": expected " + cond);
  }
  const json& at(const json& j, const std::string& key) const {
    if (!j.is_object() || !j.contains(key)) fail(key, "present");
    return j.at(key);
  }
  double number(const json& j, const std::string& key, double null_value = std::numeric_limits<double>::quiet_NaN()) const {
    const json& v = at(j, key);
    if (v.is_null()) return null_value;
    if (!v.is_number()) fail(key, "a number");
    return v.get<double>();
  }
  double finite(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_number()) fail(key, "a finite number");
    return v.get<double>();
  }
  long long integer(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_number_integer()) fail(key, "an integer");
    return v.get<long long>();
  }
  bool boolean(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_boolean()) fail(key, "true or false");
    return v.get<bool>();
  }
  std::string string(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_string()) fail(key, "a string");
    return v.get<std::string>();
  }
  const json& array(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_array()) fail(key, "an array");
    return v;
  }
  /// A number >= 0 (null: `null_value`, for figures that were not computed).
  double nonneg(const json& j, const std::string& key, double null_value = std::numeric_limits<double>::quiet_NaN()) const {
    const double v = number(j, key, null_value);
    if (!at(j, key).is_null() && !(v >= 0)) fail(key, "a number >= 0, got " + at(j, key).dump());
    return v;
  }
  /// An integer in [lo, hi].
  long long integer_in(const json& j, const std::string& key, long long lo, long long hi) const {
    const long long v = integer(j, key);
    if (v < lo || v > hi)
      fail(key, "an integer in " + std::to_string(lo) + " .. " + std::to_string(hi) + ", got " + std::to_string(v));
    return v;
  }
};

std::vector<double> finite_list(const Reader& rd, const json& j, const std::string& key) {
  std::vector<double> v;
  for (const json& x : rd.array(j, key)) {
    if (!x.is_number()) rd.fail(key, "an array of numbers");
    v.push_back(x.get<double>());
  }
  return v;
}

EnvelopeOptions options_from_json(const Reader& rd, const json& j) {
  EnvelopeOptions o;
  o.phi0_lo = rd.finite(j, "phi0_lo_rad");
  o.phi0_hi = rd.finite(j, "phi0_hi_rad");
  o.theta0_lo = rd.finite(j, "theta0_lo_rad");
  o.theta0_hi = rd.finite(j, "theta0_hi_rad");
  o.step = rd.finite(j, "step_rad");
  o.failed_rotor = static_cast<int>(rd.integer(j, "failed_rotor_index"));
  o.controllers.clear();
  for (const json& x : rd.array(j, "controllers")) {
    const auto law = x.is_string() ? law_named(x.get<std::string>()) : std::nullopt;
    if (!law) rd.fail("options.controllers", "PD, SMC or BSC");
    o.controllers.push_back(*law);
  }
  const std::string g = rd.string(j, "gains");
  if (g == "paper") o.gains = GainPreset::kPaper;
  else if (g == "code") o.gains = GainPreset::kCode;
  else rd.fail("options.gains", "paper or code");
  o.phi_pe = finite_list(rd, j, "phi_pe_rad");
  const std::string al = rd.string(j, "thrust_allocation");
  if (al == "unclipped") o.allocation = ThrustAllocation::kUnclipped;
  else if (al == "limit_aware") o.allocation = ThrustAllocation::kLimitAware;
  else rd.fail("options.thrust_allocation", "unclipped or limit_aware");
  o.bsc_filter_bandwidth = rd.finite(j, "bsc_filter_rad_s");
  const json& src = rd.at(j, "sources");
  auto source = [&](const char* key) {
    const std::string v = rd.string(src, key);
    for (ValueSource x : {ValueSource::kGiven, ValueSource::kPaper, ValueSource::kDerived})
      if (v == to_string(x)) return x;
    rd.fail(std::string("options.sources.") + key, "given, paper or derived");
  };
  o.sources.phi_pe = source("phi_pe");
  o.sources.allocation = source("allocation");
  o.sources.gains = source("gains");
  o.sources.bsc_filter = source("bsc_filter");
  o.sources.phi_pe_reason = rd.string(src, "phi_pe_reason");
  o.sources.allocation_reason = rd.string(src, "allocation_reason");
  o.sources.gains_reason = rd.string(src, "gains_reason");
  o.sources.bsc_filter_reason = rd.string(src, "bsc_filter_reason");
  const std::vector<double> w = finite_list(rd, j, "body_rates_rad_s");
  if (w.size() != 3) rd.fail("options.body_rates_rad_s", "three numbers");
  o.p0 = w[0];
  o.q0 = w[1];
  o.r0 = w[2];
  o.z0 = rd.finite(j, "z0_m");
  o.vz0 = rd.finite(j, "vz0_m_s");
  o.dt = rd.finite(j, "dt_s");
  o.duration = rd.finite(j, "duration_s");
  o.excess_threshold = rd.finite(j, "excess_threshold_N");
  o.pe_tolerance = rd.finite(j, "pe_tolerance_rad");
  const json& h = rd.at(j, "horizon_search");
  o.horizon_search.T_min = rd.finite(h, "T_min_s");
  o.horizon_search.T_max = rd.finite(h, "T_max_s");
  o.horizon_search.grid = static_cast<int>(rd.integer(h, "grid"));
  o.horizon_search.tol = rd.finite(h, "tol_s");
  const std::string m = rd.string(h, "method");
  if (m == "pruned") o.horizon_search.method = HorizonMethod::kPruned;
  else if (m == "dense_grid") o.horizon_search.method = HorizonMethod::kDenseGrid;
  else rd.fail("options.horizon_search.method", "pruned or dense_grid");
  o.asmp_horizon_fallback = rd.finite(j, "asmp_horizon_fallback_s");
  o.attitude_replanning = rd.boolean(j, "attitude_replanning");
  const json& ee = rd.at(j, "early_end");
  o.early_end.enabled = rd.boolean(ee, "enabled");
  o.early_end.attitude_fraction = rd.finite(ee, "attitude_fraction");
  o.early_end.rate_fraction = rd.finite(ee, "rate_fraction");
  o.early_end.vz_tolerance = rd.finite(ee, "vz_tolerance_m_s");
  o.early_end.periods = rd.finite(ee, "periods");
  const json& u = rd.at(j, "uncertainty");
  o.uncertainty.mass = rd.finite(u, "mass");
  o.uncertainty.inertia = rd.finite(u, "inertia");
  o.uncertainty.thrust = rd.finite(u, "thrust");
  o.uncertainty.draws = static_cast<int>(rd.integer(u, "draws"));
  const json& sd = rd.at(u, "seed");
  if (!sd.is_number_unsigned()) rd.fail("options.uncertainty.seed", "an unsigned integer");
  o.uncertainty.seed = sd.get<std::uint64_t>();
  return o;
}

// The values of a case line, each checked against what the sweep can produce (a shard's digest
// catches edits; this catches a writer bug or a hand-made file that was re-digested).
EnvelopeCase case_from_json(const Reader& rd, const json& j, size_t np, size_t nc, int draws, double duration) {
  EnvelopeCase cs;
  cs.index = static_cast<long>(rd.integer(j, "case"));
  const json& certs = rd.array(j, "certificates");
  if (certs.size() != np) rd.fail("certificates", std::to_string(np) + " entries (one per phi_PE candidate)");
  for (const json& c : certs) {
    EnvelopeCertificate e;
    e.certified = rd.boolean(c, "certified");
    e.horizon_s = rd.nonneg(c, "horizon_s");
    e.certificates = static_cast<int>(rd.integer_in(c, "certificates", 0, 1000000));
    e.reason = rd.string(c, "reason");
    e.draws_certified = static_cast<int>(rd.integer_in(c, "draws_certified", 0, draws));
    cs.certificates.push_back(e);
  }
  const json& runs = rd.array(j, "runs");
  if (runs.size() != nc) rd.fail("runs", std::to_string(nc) + " entries (one per controller)");
  for (const json& per : runs) {
    if (!per.is_array() || per.size() != np) rd.fail("runs", "arrays of " + std::to_string(np) + " runs");
    std::vector<EnvelopeRun> v;
    for (const json& r : per) {
      EnvelopeRun e;
      e.recovered = rd.boolean(r, "recovered");
      const auto st = loop_status_named(rd.string(r, "status"));
      if (!st) rd.fail("runs.status", "a closed-loop status (completed, crashed, ...)");
      e.status = *st;
      e.t_end_s = rd.nonneg(r, "t_end_s");
      if (e.t_end_s > duration * (1 + 1e-9) + 1e-9)
        rd.fail("t_end_s", "at most the duration " + format_number(duration) + " s, got " + format_number(e.t_end_s));
      if (rd.boolean(r, "crashed")) {
        e.crash_time_s = rd.nonneg(r, "crash_time_s");
        if (e.crash_time_s > e.t_end_s) rd.fail("crash_time_s", "at most t_end_s");
      }
      e.max_attitude_error_rad = rd.nonneg(r, "max_attitude_error_rad");
      e.sat_time_s = rd.nonneg(r, "sat_time_s");
      if (e.sat_time_s > e.t_end_s * (1 + 1e-9) + 1e-9) rd.fail("sat_time_s", "at most t_end_s");
      e.sat_excess_max_N = rd.nonneg(r, "sat_excess_max_N");
      e.final_pe_error_rad = rd.nonneg(r, "final_pe_error_rad", std::numeric_limits<double>::infinity());
      e.worst_draw = static_cast<int>(rd.integer_in(r, "worst_draw", -1, draws));
      e.draws_recovered = static_cast<int>(rd.integer_in(r, "draws_recovered", 0, draws));
      e.ended_early = rd.boolean(r, "ended_early");
      v.push_back(e);
    }
    cs.runs.push_back(std::move(v));
  }
  return cs;
}

}  // namespace

std::string envelope_shard_file(int shard_index, int shard_count) {
  return shard_file_name("envelope", shard_index, shard_count);
}

std::string envelope_shard_jsonl(const EnvelopeReport& r, const EnvelopeSource& src) {
  json h;
  h["format"] = kFormat;
  h["version"] = kVersion;
  h["airframe"] = {{"file", src.airframe_file}, {"name", src.airframe_name}};
  h["options"] = options_json(r.options);
  h["layout"] = {{"phi_pe_usable_rad", r.phi_pe}, {"phi_pe_rejected_rad", r.phi_pe_rejected},
                 {"total_cases", r.total_cases}};
  h["shard"] = {{"index", r.options.shard_index}, {"count", r.options.shard_count}};
  h["cases"] = r.cases.size();
  std::vector<std::string> lines;
  lines.reserve(r.cases.size());
  for (const EnvelopeCase& cs : r.cases) lines.push_back(case_json(cs).dump());
  return shard_jsonl(std::move(h), lines);
}

EnvelopeShard envelope_shard_from(const ShardFile& f) {
  if (f.format != kFormat)
    throw BadInput(f.file.string() + ":1: format: expected \"" + kFormat + "\" (not an envelope shard file), got \"" +
                   f.format + "\"");
  EnvelopeShard s;
  s.raw = f;
  Reader rd;
  rd.where = f.file.string() + ":1";
  const json h = json::parse(f.header);  // read_shard_file parsed it once
  if (rd.integer(h, "version") != kVersion) rd.fail("version", std::to_string(kVersion));
  const json& af = rd.at(h, "airframe");
  s.source.airframe_file = rd.string(af, "file");
  s.source.airframe_name = rd.string(af, "name");
  EnvelopeOptions o = options_from_json(rd, rd.at(h, "options"));
  o.shard_index = f.shard_index;
  o.shard_count = f.shard_count;
  const json& lay = rd.at(h, "layout");
  std::vector<double> usable = finite_list(rd, lay, "phi_pe_usable_rad");
  std::vector<double> rejected = finite_list(rd, lay, "phi_pe_rejected_rad");
  if (!(estimate_envelope_work(o).cases <= static_cast<double>(kMaxSweepCases)))
    rd.fail("options", "a grid of at most " + std::to_string(kMaxSweepCases) + " cells (step and ranges)");
  try {
    s.layout = envelope_grid(o, std::move(usable), std::move(rejected));
  } catch (const std::invalid_argument& e) {
    throw BadInput(rd.where + ": options: " + e.what());
  }
  if (rd.integer(lay, "total_cases") != s.layout.total_cases)
    rd.fail("layout.total_cases", std::to_string(s.layout.total_cases) + " (the grid of the options)");
  const size_t np = s.layout.phi_pe.size(), nc = s.layout.options.controllers.size();
  for (size_t i = 0; i < f.case_lines.size(); ++i) {
    rd.where = f.file.string() + ":" + std::to_string(f.line_numbers[i]);
    s.cases.push_back(case_from_json(rd, json::parse(f.case_lines[i]), np, nc, std::max(1, o.uncertainty.draws),
                                     o.duration));
    if (s.cases.back().index >= s.layout.total_cases)
      rd.fail("case", "an index below " + std::to_string(s.layout.total_cases) + ", got " +
                          std::to_string(s.cases.back().index));
  }
  return s;
}

EnvelopeShard read_envelope_shard(const fs::path& file) { return envelope_shard_from(read_shard_file(file)); }

std::vector<fs::path> envelope_shard_files(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw BadInput(dir.string() + ": expected a directory of envelope shard files");
  static const std::regex re("envelope_shard_[0-9]+_of_[0-9]+\\.jsonl");
  std::vector<fs::path> v;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && std::regex_match(e.path().filename().string(), re)) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

MergedEnvelope merge_envelope_shards(const std::vector<EnvelopeShard>& shards) {
  if (shards.empty()) throw BadInput("DIR: expected at least one envelope shard file (envelope_shard_K_of_N.jsonl), got none");
  const EnvelopeShard& first = shards.front();
  std::vector<ShardFile> raw;
  std::vector<EnvelopeCase> all;
  for (const EnvelopeShard& s : shards) {
    raw.push_back(s.raw);
    all.insert(all.end(), s.cases.begin(), s.cases.end());
  }
  check_one_sweep(raw, first.layout.total_cases);  // one sweep, every case exactly once
  EnvelopeReport layout = first.layout;
  layout.options.shard_index = 0;
  layout.options.shard_count = 1;
  MergedEnvelope out;
  out.source = first.source;
  out.files = static_cast<int>(shards.size());
  out.report = assemble_envelope(std::move(layout), std::move(all));
  return out;
}

// ------------------------------------------------------------------------- files

namespace {

int class_code(EnvelopeClass k) {
  switch (k) {
    case EnvelopeClass::kCertified: return 0;
    case EnvelopeClass::kSimulatedOnly: return 1;
    case EnvelopeClass::kFailed: return 2;
    case EnvelopeClass::kCertifiedButFailed: return 3;
  }
  return 2;
}

}  // namespace

std::vector<fs::path> write_envelope_files(const fs::path& dir, const EnvelopeReport& r, const EnvelopeSource& src,
                                           std::vector<std::string>* notes) {
  std::vector<fs::path> out;
  const fs::path shard = dir / envelope_shard_file(r.options.shard_index, r.options.shard_count);
  write_file_atomic(shard, envelope_shard_jsonl(r, src));
  out.push_back(shard);
  if (r.options.shard_count > 1) return out;
  write_file_atomic(dir / "envelope.json", envelope_json(r, src));
  out.push_back(dir / "envelope.json");
  write_file_atomic(dir / "envelope.csv", envelope_csv(r));
  out.push_back(dir / "envelope.csv");
  for (size_t c = 0; c < r.options.controllers.size(); ++c) {
    const std::string law = to_string(r.options.controllers[c]);
    std::ostringstream csv;
    csv.precision(10);
    for (const EnvelopeCase& cs : r.cases)
      csv << grid_deg(r.phi0[static_cast<size_t>(cs.index / r.n_theta)]) << ','
          << grid_deg(r.theta0[static_cast<size_t>(cs.index % r.n_theta)]) << ','
          << class_code(envelope_verdict(cs, c).klass) << '\n';
    const EnvelopeSummary& s = r.summaries[c];
    char share[64] = "no cell recovered";
    if (s.certified_share) std::snprintf(share, sizeof share, "certified share %.1f %%", 100 * *s.certified_share);
    std::ostringstream g;
    g << gnuplot_datablock("cells", csv.str()) << "set datafile separator ','\n"
      << "set title " << gnuplot_quote(law + " - " + src.airframe_name + ", rotor " +
                                       std::to_string(rotor_to_cli(r.options.failed_rotor)) + " lost: " + share +
                                       ", certified but failed " + std::to_string(s.certified_but_failed))
      << " noenhanced\n"
      // phi_0 on x, theta_0 on y and the colours of the HTML report's map (io/html_report.cpp), so
      // both pictures of one envelope read the same.
      << "set xlabel 'phi_0 [deg]' noenhanced\nset ylabel 'theta_0 [deg]' noenhanced\n"
      << "set palette maxcolors 4\n"
      << "set palette defined (0 '#1b7837', 1 '#f1c232', 2 '#b2182b', 3 '#c51b7d')\n"
      << "set cbrange [-0.5:3.5]\n"
      << "set cbtics ('certified' 0, 'simulated only' 1, 'failed' 2, 'certified but failed' 3)\n"
      << "set size ratio -1\nset tics out\nunset key\nset rmargin 24\n"
      // One filled square per cell (half a grid step each side): crisp at any size, where an
      // image is smoothed by the viewer into colours of no class.
      << "h = " << grid_deg(r.options.step) / 2 << "\n"
      << "plot $cells using 1:2:(h):(h):3 with boxxyerror fillstyle solid 1.0 noborder fillcolor palette\n";
    const fs::path svg = dir / ("envelope_" + law + ".svg");
    const PlotReport p = write_svg_plot(svg, g.str(), 760, 600);
    if (p) out.push_back(svg);
    else if (notes) notes->push_back(svg.string() + " not written: " + to_string(p.status) + ": " + p.message);
  }
  return out;
}

}  // namespace ftmr::io
