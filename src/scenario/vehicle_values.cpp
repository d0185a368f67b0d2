#include "ftmr/scenario/vehicle_values.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "ftmr/core/format.hpp"
#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/psmp.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "ftmr/scenario/run.hpp"

namespace ftmr {

namespace {

constexpr double kDegPerRad = 57.29577951308232;

std::string fix(double v, int digits) {
  if (!std::isfinite(v)) return "none";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string deg(double rad, int digits = 2) { return fix(rad * kDegPerRad, digits) + " deg"; }

/// Why the limit-aware allocation is the derived choice, with this vehicle's 2 F_max / (m g).
std::string derived_allocation_reason(const QuadFaultModel& q) {
  const double ratio = 2 * q.Fmax / (q.m * q.g);
  return "derived: thrusts kept within [0, F_max], the closest to the NDI's roll, pitch and altitude accelerations "
         "(the plant's per-rotor clipping of the unclipped NDI command drops the pitch torque when the collective "
         "demand exceeds 2 F_max; here "
         "2 F_max / (m g) = " + fix(ratio, 3) +
         (ratio > 1 ? ", so from a start roll above acos(m g / 2 F_max) = " + fix(std::acos(1 / ratio) * kDegPerRad, 1) + " deg"
                    : " < 1, so from every start") +
         "; docs/vehicle-defaults.md)";
}

constexpr const char* kDerivedGainsReason =
    "derived: the authors' SMC (surface e + lambda e_dot, tanh), measured on the test vehicles with the "
    "limit-aware allocation: the paper's sign switch crashed the 3 kg one in scenario II and in 10 of "
    "10 scenario-I draws at 3 m, the tanh law in none and 3 (docs/vehicle-defaults.md)";

std::string derived_bsc_filter_reason(double spin, bool fastest) {
  return "derived: " + fix(kBscFilterSpinRatio, 0) + " x the PE spin rate |psi_dot_PE| = " + fix(spin, 2) + " rad/s" +
         (fastest ? " (fastest candidate)" : "");
}

/// Time (s) to fly a final leg from d0 to r_safe with the planner's speed rule
/// v(d) = min(v_max, d / T_f) (eq. (34) with t_f - t_p = T_f, capped by (35)): constant speed down
/// to d* = v_max T_f, then the exponential approach d' = -d / T_f.
double final_leg_time(double d0, double r_safe, double v_max, double T_f) {
  if (d0 <= r_safe) return 0.0;
  const double d_star = v_max * T_f;
  if (!(T_f > 0)) return (d0 - r_safe) / v_max;
  if (d0 <= d_star) return T_f * std::log(d0 / r_safe);
  const double cruise = (d0 - std::max(d_star, r_safe)) / v_max;
  return cruise + (d_star > r_safe ? T_f * std::log(d_star / r_safe) : 0.0);
}

}  // namespace

VehicleValuesReport resolve_vehicle_values(ScenarioSpec& spec, const Airframe& airframe) {
  VehicleValuesReport rep;
  VehicleValueChoices& v = spec.vehicle;
  const QuadFaultModelResult qm = quad_fault_model(airframe, spec.loop.failed_rotor);
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  const QuadFaultModel& q = qm.model;
  const bool grid = spec.kind == ScenarioKind::kGrid;
  const bool waypoint = spec.kind == ScenarioKind::kWaypoint;
  const std::string replaced =
      v.replaced_airframe.empty() ? "" : " (the scenario's value was chosen for its airframe " + v.replaced_airframe +
                                             ", replaced by " + spec.airframe + ")";

  // Start roll / yaw rate of the reported horizon: the start state (II, III), the mean draw (I).
  const State xp = state_in_paper_frame(q, spec.x0);
  const double phi0 = spec.kind == ScenarioKind::kHoverMonteCarlo ? spec.monte_carlo.phi0_mean : xp(kPhi);
  const double r0 = spec.kind == ScenarioKind::kHoverMonteCarlo ? 0.0 : xp(kR);

  // ---- the vehicle study (Remark 4 optimum, certified horizon, amplitude keeping the margin)
  rep.margin_N = v.margin.newtons(q.Fmax);
  rep.margin_text = to_string(v.margin);
  // The amplitude matters only where a PSMP is flown (waypoint kinds).
  const bool derive = v.phi_pe == ValueSource::kDerived || (waypoint && v.amplitude == ValueSource::kDerived);
  if (!grid && !derive) {
    // Nothing to derive: only the optimum, for the comparison in the reason.
    PhiPeOptimiserOptions oo;
    oo.solvers = PhiPeSolvers::kNlopt;
    rep.defaults.optimum = optimise_phi_pe(q, oo);
  }
  if (!grid && derive) {
    VehicleDefaultsOptions o;
    if (v.phi_pe == ValueSource::kGiven) o.phi_pe = spec.planner.phi_pe;
    if (v.phi_pe == ValueSource::kPaper) o.phi_pe = kPaperPhiPe;
    o.phi0 = std::isfinite(phi0) && std::abs(phi0) < 1.5 ? phi0 : 0.0;
    o.r0 = r0;
    o.margin = v.margin;
    o.amplitude_fraction = spec.planner.amplitude_fraction;
    o.horizon = spec.planner.horizon_search;
    o.optimiser.solvers = PhiPeSolvers::kNlopt;  // one back-end suffices here (optimise-phiPE cross-checks)
    rep.defaults = vehicle_defaults(q, o);
    rep.study_ran = true;
  }
  const VehicleDefaults& d = rep.defaults;
  const std::string who = "airframe '" + airframe.name + "' with rotor " + std::to_string(spec.loop.failed_rotor + 1) + " lost";

  // ---- phi_PE
  rep.phi_pe_source = v.phi_pe;
  if (!grid) {
    if (v.phi_pe == ValueSource::kDerived) {
      if (d.status == VehicleDefaultsStatus::kCannotHover)
        throw std::invalid_argument("ScenarioSpec.planner.phi_pe: no phi_PE can be derived: " + who + ": " + d.message);
      spec.planner.phi_pe = d.phi_pe;
      rep.phi_pe_reason = "derived: the optimum of Remark 4 for " + who + " (PE saturation margin " +
                          fix(d.pe_margin_N, 4) + " N, allowable range [" + deg(d.optimum.range.phi_min) + ", " +
                          deg(d.optimum.range.phi_max) + "])" + replaced;
    } else {
      if (v.phi_pe == ValueSource::kPaper) spec.planner.phi_pe = kPaperPhiPe;
      const PeriodicEquilibrium pe = periodic_equilibrium(q, spec.planner.phi_pe);
      rep.phi_pe_reason = std::string(v.phi_pe == ValueSource::kPaper ? "the paper's value (Nam et al. Section 5)"
                                                                      : "given") +
                          "; PE saturation margin there " + (pe ? fix(pe.margin, 4) + " N" : std::string("none (no PE)"));
      if (d.optimum.status != PhiPeStatus::kInfeasible)
        rep.phi_pe_reason += ", this vehicle's optimum " + deg(d.optimum.phi_opt) + " has " + fix(d.optimum.margin, 4) + " N";
    }
  }
  rep.phi_pe = spec.planner.phi_pe;

  // ---- ASMP horizon
  if (!v.horizon_given) spec.planner.asmp_horizon = std::nullopt;
  rep.horizon_certified = !spec.planner.asmp_horizon;
  if (spec.planner.asmp_horizon) {
    rep.horizon_s = spec.planner.asmp_horizon;
    rep.horizon_reason = "given, fixed for every ASMP";
  } else {
    const AsmpHorizon h = grid ? AsmpHorizon{} :
        minimal_certified_horizon(q, 0.0, RollInitial{phi0, 0.0, 0.0}, rep.phi_pe, r0, spec.planner.horizon_search);
    if (h) rep.horizon_s = h.T;
    rep.horizon_reason = std::string(v.horizon_given ? "given as" : "derived:") +
                         " the minimal certified horizon of eq. (29), searched at every ASMP (re)plan" +
                         (h ? "; from the start roll " + deg(phi0) + " at rest it is " + fix(h.T, 3) + " s"
                            : grid ? std::string() : "; none is certified from the start roll " + deg(phi0) +
                                                         " (fallback " + fix(spec.planner.asmp_horizon_fallback, 2) + " s)") +
                         (v.horizon_given ? "" : replaced);
  }

  // ---- PSMP amplitude
  rep.amplitude_source = v.amplitude;
  if (waypoint) {
    if (v.amplitude == ValueSource::kDerived) {
      if (d.status == VehicleDefaultsStatus::kOk) {
        spec.planner.max_amplitude = d.amplitude_cap;
        rep.amplitude_reason = "derived: a <= " + fix(spec.planner.amplitude_fraction, 2) + " x bound (35) = " +
                               deg(spec.planner.amplitude_fraction * d.psmp.a_bound, 3) + " and <= " +
                               deg(d.amplitude_cap, 3) + ", the largest amplitude keeping " + fix(rep.margin_N, 4) +
                               " N (" + rep.margin_text + ") along the PSMP (the cap)" + replaced;
      } else {
        spec.planner.max_amplitude = std::numeric_limits<double>::infinity();
        rep.amplitude_reason = "derived, but " + d.message + ": falling back to " +
                               fix(spec.planner.amplitude_fraction, 2) + " x bound (35) without the margin";
      }
    } else if (v.amplitude == ValueSource::kPaper) {
      spec.planner.max_amplitude = std::numeric_limits<double>::infinity();
      rep.amplitude_reason = "the paper's rule: a = " + fix(spec.planner.amplitude_fraction, 2) +
                             " x bound (35), no saturation margin kept";
    } else if (spec.planner.psmp_fixed_amplitude > 0) {
      rep.amplitude_reason = "given: the constant a = " + fix(spec.planner.psmp_fixed_amplitude, 4) + " rad (" +
                             deg(spec.planner.psmp_fixed_amplitude, 3) +
                             ") at every PSMP leg, as the authors' code (docs/authors-code.md A1): no (34), bound (35) "
                             "evaluated but not enforced";
    } else {
      rep.amplitude_reason = std::isfinite(spec.planner.max_amplitude)
                                 ? "given cap " + deg(spec.planner.max_amplitude, 3) + " (and " +
                                       fix(spec.planner.amplitude_fraction, 2) + " x bound (35))"
                                 : "given: " + fix(spec.planner.amplitude_fraction, 2) + " x bound (35)";
    }
    if (std::isfinite(spec.planner.max_amplitude) && !(spec.planner.psmp_fixed_amplitude > 0))
      rep.amplitude_cap = spec.planner.max_amplitude;
    if (spec.planner.psmp_frequency_factor != 1.0)
      rep.amplitude_reason += "; omega_p = " + fix(spec.planner.psmp_frequency_factor, 4) + " x psi_dot_PSMP";
  }

  // ---- BSC command filter
  rep.bsc_filter_source = v.bsc_filter;
  if (v.bsc_filter == ValueSource::kDerived) {
    double spin = 0;  // |psi_dot_PE| of the flown PE (I-2: the fastest usable candidate)
    if (grid) {
      for (double p : spec.grid.phi_pe)
        if (const PeriodicEquilibrium pe = periodic_equilibrium(q, p)) spin = std::max(spin, std::abs(pe.psi_dot));
    } else if (const PeriodicEquilibrium pe = periodic_equilibrium(q, rep.phi_pe)) {
      spin = std::abs(pe.psi_dot);
    }
    if (spin > 0) {
      spec.bsc_filter_bandwidth = kBscFilterSpinRatio * spin;
      rep.bsc_filter_reason = derived_bsc_filter_reason(spin, grid) + replaced;
    } else {
      rep.bsc_filter_reason = "derived, but no PE exists: the BscGains default";
    }
  } else {
    rep.bsc_filter_reason = spec.bsc_filter_bandwidth ? "given" : "the BscGains default (authors' code, A8)";
  }
  rep.bsc_filter_rad_s = spec.bsc_filter_bandwidth.value_or(BscGains{}.filter_bandwidth);

  // ---- NDI thrust allocation
  rep.allocation_source = v.allocation;
  if (v.allocation == ValueSource::kDerived) {
    spec.thrust_allocation = ThrustAllocation::kLimitAware;
    rep.allocation_reason = derived_allocation_reason(q) + replaced;
  } else {
    rep.allocation_reason = "given";
  }
  rep.allocation = spec.thrust_allocation;

  // ---- SMC gains preset
  rep.gains_source = v.gains;
  if (v.gains == ValueSource::kDerived) {
    spec.gains = GainPreset::kCode;
    rep.gains_reason = kDerivedGainsReason + replaced;
  } else {
    rep.gains_reason = "given";
  }

  // ---- honest progress (waypoint kinds, before flying)
  if (waypoint && spec.planner.num_waypoints > 0) {
    ProgressEstimate pg;
    pg.duration_s = spec.loop.duration;
    const PeriodicEquilibrium pe = periodic_equilibrium(q, rep.phi_pe);
    double x = spec.x0(kX), y = spec.x0(kY);
    // A fixed amplitude (the authors' code) has no final-leg slow-down: constant speed to the zone.
    const double T_f = spec.planner.psmp_fixed_amplitude > 0
                           ? 0.0
                           : std::max(spec.planner.psmp_leg_time, q.kt > 0 ? q.m / q.kt : 0.0);
    double route_time = 0;
    bool ok = static_cast<bool>(pe);
    for (int i = 0; ok && i < spec.planner.num_waypoints; ++i) {
      const Waypoint& w = spec.planner.waypoints[static_cast<size_t>(i)];
      const bool last = i == spec.planner.num_waypoints - 1;
      const double len = std::hypot(w.x - x, w.y - y);
      pg.route_length_m += len;
      // The amplitude of a leg flown as fast as allowed (no leg time): v_max of this leg.
      const PsmpPlan p = design_psmp(q, pe, 0.0, x, y, xp(kPsi), w.x, w.y, 0.0, 0.0, spec.planner.amplitude_fraction,
                                     spec.planner.max_amplitude, spec.planner.psmp_fixed_amplitude,
                                     spec.planner.psmp_frequency_factor);
      if (!p || !(p.mean_speed > 0)) {
        ok = false;
        break;
      }
      if (i == 0) {
        pg.first_leg_amplitude = p.a;
        pg.mean_speed_m_s = p.mean_speed;
      }
      if (last) {
        route_time += final_leg_time(len, spec.planner.safe_zone_radius, p.mean_speed, T_f);
      } else {
        const double reach = std::max(len - spec.planner.switching_radius, 0.0);
        route_time += std::max(reach / p.mean_speed, spec.planner.psmp_leg_time);
      }
      x = w.x;
      y = w.y;
    }
    pg.start_delay_s = rep.horizon_s.value_or(spec.planner.asmp_horizon_fallback) + spec.planner.hold_time +
                       (pe ? pe.period : 0.0);
    if (ok) {
      pg.expected_arrival_s = pg.start_delay_s + route_time;
      pg.expected_to_arrive = *pg.expected_arrival_s <= pg.duration_s;
      pg.note = std::string(pg.expected_to_arrive ? "expected to arrive" : "NOT expected to arrive within the run") +
                ": PSMP amplitude " + deg(pg.first_leg_amplitude, 3) + ", mean speed (F.7) " +
                fix(pg.mean_speed_m_s, 3) + " m/s over the " + fix(pg.route_length_m, 1) +
                " m route: expected arrival at about " + fix(*pg.expected_arrival_s, 1) + " s (start delay " +
                fix(pg.start_delay_s, 1) + " s, final-leg slow-down m/k_t = " + fix(T_f, 2) + " s) vs duration " +
                fix(pg.duration_s, 1) + " s; first-order estimate, the closed loop is usually slower (docs/papers.md Q11)";
    } else {
      pg.note = "NOT expected to arrive: no PSMP leg can be designed at phi_PE " + deg(rep.phi_pe) +
                " (bound (35) <= 0 or no PE)";
    }
    rep.progress = pg;
  }

  rep.lines.push_back("phi_PE = " + deg(rep.phi_pe) + " [" + to_string(rep.phi_pe_source) + "]: " +
                      (grid ? std::string("not used (the grid's candidates are flown)") : rep.phi_pe_reason));
  rep.lines.push_back("ASMP horizon: " +
                      (rep.horizon_certified ? std::string("minimal certified") : fix(*rep.horizon_s, 3) + " s") + " [" +
                      (v.horizon_given ? "given" : "derived") + "]: " + rep.horizon_reason);
  if (waypoint)
    rep.lines.push_back("PSMP amplitude [" + std::string(to_string(rep.amplitude_source)) + "]: " + rep.amplitude_reason);
  if (std::find(spec.controllers.begin(), spec.controllers.end(), VirtualControl::kBSC) != spec.controllers.end())
    rep.lines.push_back("BSC command filter " + fix(rep.bsc_filter_rad_s, 1) + " rad/s [" +
                        to_string(rep.bsc_filter_source) + "]: " + rep.bsc_filter_reason);
  rep.lines.push_back(std::string("thrust allocation ") + to_string(rep.allocation) + " [" +
                      to_string(rep.allocation_source) + "]: " + rep.allocation_reason);
  rep.lines.push_back(std::string("SMC gains ") + to_string(spec.gains) + " [" + to_string(rep.gains_source) +
                      "]: " + rep.gains_reason);
  if (rep.progress) rep.lines.push_back("progress: " + rep.progress->note);
  if (!qm.drag_note.empty()) rep.lines.push_back("drag of the planner/controller model: " + qm.drag_note);
  return rep;
}

void resolve_envelope_values(EnvelopeOptions& o, const Airframe& airframe, const EnvelopeValueChoices& c) {
  const QuadFaultModelResult qm = quad_fault_model(airframe, o.failed_rotor);
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  const QuadFaultModel& q = qm.model;
  const std::string who = "airframe '" + airframe.name + "' with rotor " + std::to_string(o.failed_rotor + 1) + " lost";
  EnvelopeValueSources& s = o.sources;

  // ---- phi_PE candidates
  s.phi_pe = c.phi_pe;
  if (c.phi_pe == ValueSource::kDerived) {
    PhiPeOptimiserOptions oo;
    oo.solvers = PhiPeSolvers::kNlopt;  // one back-end suffices here (optimise-phiPE cross-checks)
    const PhiPeOptimum opt = optimise_phi_pe(q, oo);
    if (!opt)
      throw std::invalid_argument("phi_pe: no phi_PE can be derived for " + who + ": " + opt.message);
    o.phi_pe = {opt.phi_opt};
    s.phi_pe_reason = "derived: the optimum of Remark 4 for " + who + " (PE saturation margin " + fix(opt.margin, 4) +
                      " N, allowable range [" + deg(opt.range.phi_min) + ", " + deg(opt.range.phi_max) + "])";
  } else if (c.phi_pe == ValueSource::kPaper) {
    o.phi_pe = {kPaperPhiPe};
    s.phi_pe_reason = "the paper's value (Nam et al. Section 5)";
  } else {
    s.phi_pe_reason = "given";
  }

  // ---- NDI thrust allocation
  s.allocation = c.allocation;
  if (c.allocation == ValueSource::kDerived) {
    o.allocation = ThrustAllocation::kLimitAware;
    s.allocation_reason = derived_allocation_reason(q);
  } else if (c.allocation == ValueSource::kPaper) {
    o.allocation = ThrustAllocation::kUnclipped;
    s.allocation_reason = "the paper's (and the authors' code): unclipped, the plant clips each rotor";
  } else {
    s.allocation_reason = "given";
  }

  // ---- SMC gains preset
  s.gains = c.gains;
  if (c.gains == ValueSource::kDerived) {
    o.gains = GainPreset::kCode;
    s.gains_reason = kDerivedGainsReason;
  } else if (c.gains == ValueSource::kPaper) {
    o.gains = GainPreset::kPaper;
    s.gains_reason = "the paper's Table 2 / A.6";
  } else {
    s.gains_reason = "given";
  }

  // ---- BSC command filter: the fastest candidate's spin (as scenario I-2)
  s.bsc_filter = c.bsc_filter;
  if (c.bsc_filter == ValueSource::kDerived) {
    double spin = 0;
    for (double p : o.phi_pe)
      if (const PeriodicEquilibrium pe = periodic_equilibrium(q, p)) spin = std::max(spin, std::abs(pe.psi_dot));
    if (spin > 0) {
      o.bsc_filter_bandwidth = kBscFilterSpinRatio * spin;
      s.bsc_filter_reason = derived_bsc_filter_reason(spin, o.phi_pe.size() > 1);
    } else {
      o.bsc_filter_bandwidth = BscGains{}.filter_bandwidth;
      s.bsc_filter_reason = "derived, but no candidate has a PE: the BscGains default";
    }
  } else if (c.bsc_filter == ValueSource::kPaper) {
    o.bsc_filter_bandwidth = BscGains{}.filter_bandwidth;
    s.bsc_filter_reason = "the authors' code (A8): 100 rad/s";
  } else {
    s.bsc_filter_reason = "given";
  }
}

}  // namespace ftmr
