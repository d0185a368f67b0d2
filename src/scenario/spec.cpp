#include "ftmr/scenario/spec.hpp"

#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/constants.hpp"
#include "ftmr/core/format.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

bool bad(std::string* why, const std::string& key, const std::string& cond, double got) {
  return InvalidBecause(why, key + ": expected " + cond + ", got " + format_number(got));
}

bool finite_angle(double a) { return std::isfinite(a) && std::abs(a) < kHalfPi; }

/// eps_2 = this when re-planning is off: never triggered (|phi - phi_d| + |theta| < pi).
constexpr double kNoReplan = 1e6;

}  // namespace

const char* to_string(ScenarioKind k) noexcept {
  switch (k) {
    case ScenarioKind::kHoverMonteCarlo: return "hover_monte_carlo";
    case ScenarioKind::kGrid: return "initial_condition_grid";
    case ScenarioKind::kWaypoint: return "waypoint";
  }
  return "?";
}

const char* to_string(PaperFigures p) noexcept {
  switch (p) {
    case PaperFigures::kNone: return "none";
    case PaperFigures::kTable3ScenarioI: return "table3_scenario_I";
    case PaperFigures::kAuthorsGrid: return "authors_grid_81x81";
    case PaperFigures::kTable3ScenarioII: return "table3_scenario_II";
    case PaperFigures::kTable4: return "table4";
  }
  return "?";
}

const char* to_string(ValueSource s) noexcept {
  switch (s) {
    case ValueSource::kGiven: return "given";
    case ValueSource::kPaper: return "paper";
    case ValueSource::kDerived: return "derived";
  }
  return "?";
}

const char* to_string(SetupPreset p) noexcept {
  switch (p) {
    case SetupPreset::kPaper: return "paper";
    case SetupPreset::kAuthors: return "authors";
    case SetupPreset::kFtmr: return "ftmr";
  }
  return "?";
}

void apply_setup(SetupPreset preset, ScenarioSpec& spec) {
  spec.setup = preset;
  switch (preset) {
    case SetupPreset::kPaper:
      spec.gains = GainPreset::kPaper;
      spec.thrust_allocation = ThrustAllocation::kUnclipped;  // the plant clips each rotor
      spec.vehicle.allocation = ValueSource::kGiven;
      spec.planner.asmp_horizon = std::nullopt;  // eq. (29) at every plan
      spec.vehicle.horizon_given = true;          // this choice, not a derived one
      spec.attitude_replanning = true;
      spec.planner.psmp_fixed_amplitude = 0.0;   // (34)-(35)
      spec.planner.psmp_frequency_factor = 1.0;  // omega_p = psi_dot_PSMP (34)
      break;
    case SetupPreset::kAuthors:  // docs/authors-code.md A1, A7, A8
      spec.gains = GainPreset::kCode;
      spec.thrust_allocation = ThrustAllocation::kUnclipped;
      spec.vehicle.allocation = ValueSource::kGiven;
      spec.planner.asmp_horizon = 1.0;
      spec.vehicle.horizon_given = true;
      spec.attitude_replanning = false;
      spec.planner.phi_pe = 40 * kScenarioDeg;
      spec.vehicle.phi_pe = ValueSource::kPaper;
      spec.vehicle.amplitude = ValueSource::kGiven;    // the code's constant amplitude (A1), not (34)-(35)
      spec.planner.max_amplitude = std::numeric_limits<double>::infinity();
      spec.planner.psmp_fixed_amplitude = kAuthorsPsmpAmplitude;
      spec.planner.psmp_frequency_factor = kAuthorsPsmpFrequencyFactor;
      spec.vehicle.bsc_filter = ValueSource::kGiven;  // BscGains' 100 rad/s, the authors' code (A8)
      spec.bsc_filter_bandwidth.reset();
      spec.planner.hold_time = 15.0;
      spec.loop.excess_threshold = 0.0;  // A3: saturated while the excess is > 0 (round-off included)
      spec.grid.early_end.enabled = false;  // the code flies every run for 15 s (and counts round-off)
      break;
    case SetupPreset::kFtmr:  // docs/vehicle-defaults.md: every vehicle value computed
      spec.gains = GainPreset::kPaper;
      spec.planner.asmp_horizon = std::nullopt;  // minimal certified horizon of eq. (29)
      spec.vehicle.horizon_given = false;
      spec.attitude_replanning = true;
      spec.vehicle.phi_pe = ValueSource::kDerived;     // Remark 4 optimum of this airframe
      spec.vehicle.amplitude = ValueSource::kDerived;  // bound (35) with the margin kept
      spec.vehicle.bsc_filter = ValueSource::kDerived;  // 10 x the PE spin rate
      spec.vehicle.allocation = ValueSource::kDerived;  // limit-aware thrust allocation
      spec.planner.psmp_fixed_amplitude = 0.0;          // (34)-(35) with the margin
      spec.planner.psmp_frequency_factor = 1.0;         // omega_p = psi_dot_PSMP (34)
      break;
  }
}

PlannerOptions planner_options(const ScenarioSpec& spec, double phi_pe) {
  PlannerOptions p = spec.planner;
  p.phi_pe = phi_pe;
  if (!spec.attitude_replanning) p.eps_attitude = kNoReplan;
  return p;
}

NdiFtcOptions controller_options(const ScenarioSpec& spec, VirtualControl law) {
  NdiFtcOptions o = controller_options(law, spec.gains);
  if (spec.bsc_filter_bandwidth) o.bsc.filter_bandwidth = *spec.bsc_filter_bandwidth;
  if (spec.bsc_c1) o.bsc.c1_attitude = *spec.bsc_c1;
  if (spec.bsc_k) o.bsc.k_attitude = *spec.bsc_k;
  o.allocation = spec.thrust_allocation;
  return o;
}

bool ScenarioSpec::IsValid(std::string* why) const {
  if (name.empty()) return bad(why, "name", "a non-empty name", 0);
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return InvalidBecause(why, "name: expected letters, digits, '_', '-', '.', got \"" + name + "\"");
  if (controllers.empty()) return bad(why, "controllers", "at least one law", 0);
  if (!x0.allFinite()) return bad(why, "x0", "a finite state", 0);
  if (!(x0(kZ) > 0)) return bad(why, "x0.z", "> 0 (m)", x0(kZ));
  if (!IsMemberValid(loop, "loop", why)) return false;
  if (!(loop.duration >= loop.dt)) return bad(why, "loop.duration", ">= loop.dt (s)", loop.duration);
  if (!IsMemberValid(planner, "planner", why)) return false;
  if (!IsMemberValid(vehicle.margin, "vehicle.margin", why)) return false;
  if (bsc_filter_bandwidth && !(std::isfinite(*bsc_filter_bandwidth) && *bsc_filter_bandwidth > 0))
    return bad(why, "bsc_filter_bandwidth", "finite and > 0 (rad/s)", *bsc_filter_bandwidth);
  if (bsc_c1 && !(std::isfinite(*bsc_c1) && *bsc_c1 > 0)) return bad(why, "bsc_c1", "finite and > 0 (1/s)", *bsc_c1);
  if (bsc_k && !(std::isfinite(*bsc_k) && *bsc_k > 0)) return bad(why, "bsc_k", "finite and > 0 (1/s)", *bsc_k);
  const bool hover = kind != ScenarioKind::kWaypoint;
  if (hover && planner.num_waypoints != 0)
    return bad(why, "planner.num_waypoints", std::string("0 for kind ") + to_string(kind) + " (a hover)", planner.num_waypoints);
  switch (kind) {
    case ScenarioKind::kHoverMonteCarlo: {
      const MonteCarloSpec& m = monte_carlo;
      if (m.runs < 1) return bad(why, "monte_carlo.runs", ">= 1", m.runs);
      if (!std::isfinite(m.phi0_mean)) return bad(why, "monte_carlo.phi0_mean", "finite (rad)", m.phi0_mean);
      if (!(std::isfinite(m.phi0_sd) && m.phi0_sd >= 0)) return bad(why, "monte_carlo.phi0_sd", "finite and >= 0 (rad)", m.phi0_sd);
      if (!finite_angle(m.theta0)) return bad(why, "monte_carlo.theta0", "finite, |theta0| < pi/2 (rad)", m.theta0);
      break;
    }
    case ScenarioKind::kGrid: {
      const GridSpec& g = grid;
      if (!finite_angle(g.lo)) return bad(why, "grid.lo", "finite, |lo| < pi/2 (rad)", g.lo);
      if (!(finite_angle(g.hi) && g.hi >= g.lo)) return bad(why, "grid.hi", "finite, >= lo, |hi| < pi/2 (rad)", g.hi);
      if (!(std::isfinite(g.step) && g.step > 0)) return bad(why, "grid.step", "finite and > 0 (rad)", g.step);
      if (g.phi_pe.empty()) return bad(why, "grid.phi_pe", "at least one candidate", 0);
      for (double p : g.phi_pe)
        if (!finite_angle(p)) return bad(why, "grid.phi_pe", "finite, |phi_pe| < pi/2 (rad)", p);
      break;
    }
    case ScenarioKind::kWaypoint: {
      const WaypointSpec& w = waypoint;
      if (planner.num_waypoints < 1 && !w.plan_route) return bad(why, "planner.num_waypoints", ">= 1 (the route)", 0);
      if (!(std::isfinite(w.field.inflation) && w.field.inflation >= 0))
        return bad(why, "waypoint.field.inflation", "finite and >= 0 (m)", w.field.inflation);
      if (w.field.obstacles.size() > kMaxObstacles)
        return bad(why, "waypoint.field.obstacles", "at most " + std::to_string(kMaxObstacles) + " obstacles",
                   static_cast<double>(w.field.obstacles.size()));
      for (size_t i = 0; i < w.field.obstacles.size(); ++i) {
        const Obstacle& o = w.field.obstacles[i];
        if (!(std::isfinite(o.x_min) && std::isfinite(o.y_min) && std::isfinite(o.width) && std::isfinite(o.height)))
          return bad(why, "waypoint.field.obstacles[" + std::to_string(i) + "]", "finite numbers (m)", o.x_min);
        if (!(o.width > 0 && o.height > 0))
          return bad(why, "waypoint.field.obstacles[" + std::to_string(i) + "]", "width and height > 0 (m)", std::fmin(o.width, o.height));
      }
      if (!(std::isfinite(w.position_gain) && w.position_gain > 0))
        return bad(why, "waypoint.position_gain", "finite and > 0 (rad/m)", w.position_gain);
      if (!(w.stop_after_arrival >= 0)) return bad(why, "waypoint.stop_after_arrival", ">= 0 (s)", w.stop_after_arrival);
      if (w.plan_route && !w.rrt_star) return bad(why, "waypoint.rrt_star", "an RRT* problem to plan the route with", 0);
      if (w.rrt_star && !IsMemberValid(*w.rrt_star, "waypoint.rrt_star", why)) return false;
      if (w.pre_failure && !IsMemberValid(*w.pre_failure, "waypoint.pre_failure", why)) return false;
      break;
    }
  }
  if (compare_governor && !governor_comparison)
    return bad(why, "governor_comparison", "a comparison set-up (a waypoint scenario with [governor_comparison])", 0);
  if (governor_comparison) {
    const GovernorComparisonSpec& g = *governor_comparison;
    if (kind != ScenarioKind::kWaypoint) return bad(why, "governor_comparison", "kind waypoint", 0);
    if (g.runs < 1) return bad(why, "governor_comparison.runs", ">= 1", g.runs);
    if (!(std::isfinite(g.noise.sd) && g.noise.sd >= 0)) return bad(why, "governor_comparison.noise.sd", "finite and >= 0 (m)", g.noise.sd);
    if (!(std::isfinite(g.noise.period) && g.noise.period > 0))
      return bad(why, "governor_comparison.noise.period", "finite and > 0 (s)", g.noise.period);
    if (!IsMemberValid(g.governor.options, "governor_comparison.governor.options", why)) return false;
    if (!IsMemberValid(g.governor.predictive, "governor_comparison.governor.predictive", why)) return false;
    if (g.horizon_sweep_s.size() > 64)
      return bad(why, "governor_comparison.horizon_sweep_s", "at most 64 horizons, count", static_cast<double>(g.horizon_sweep_s.size()));
    for (double h : g.horizon_sweep_s) {
      if (!(std::isfinite(h) && h > 0)) return bad(why, "governor_comparison.horizon_sweep_s", "finite values > 0 (s)", h);
      if (g.governor.variant == GovernorVariant::kPredictive) {
        const double n = h / g.governor.predictive.period;
        if (!(std::abs(n - std::round(n)) <= 1e-6 * std::max(1.0, n) && std::round(n) >= 1 && std::round(n) <= 400))
          return bad(why, "governor_comparison.horizon_sweep_s",
                     "whole multiples (1 to 400) of governor.predictive.period (s)", h);
      }
    }
    if (!(std::isfinite(g.governor.filter_wn) && g.governor.filter_wn > 0))
      return bad(why, "governor_comparison.governor.filter_wn", "finite and > 0 (rad/s)", g.governor.filter_wn);
    if (!(g.stop.after_arrival >= 0)) return bad(why, "governor_comparison.stop.after_arrival", ">= 0 (s)", g.stop.after_arrival);
  }
  return true;
}

}  // namespace ftmr
