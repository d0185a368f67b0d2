#include "ftmr/optim/vehicle_defaults.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "ftmr/core/format.hpp"
#include "ftmr/core/validation.hpp"
#include "ftmr/planner/psmp.hpp"

namespace ftmr {

namespace {

/// 4 significant digits for messages.
std::string g4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

bool bad(std::string* why, const char* key, const char* cond, double got) {
  if (why) *why = std::string(key) + ": expected " + cond + ", got " + format_number(got);
  return false;
}

}  // namespace

bool ThrustMargin::IsValid(std::string* why) const {
  if (unit == Unit::kNewton) {
    if (!(std::isfinite(value) && value >= 0)) return bad(why, "value", "a finite number >= 0 N", value);
  } else if (!(std::isfinite(value) && value >= 0 && value < 1)) {
    return bad(why, "value", "a fraction of F_max in [0, 1)", value);
  }
  return true;
}

ThrustMargin parse_thrust_margin(const std::string& text) {
  const std::string expected = "expected newtons (0.5, 0.5N) or a percentage of F_max (10%), got '" + text + "'";
  std::string t;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) t.push_back(c);
  ThrustMargin m;
  m.unit = ThrustMargin::Unit::kNewton;
  if (!t.empty() && t.back() == '%') {
    m.unit = ThrustMargin::Unit::kFractionOfFmax;
    t.pop_back();
  } else if (!t.empty() && (t.back() == 'N' || t.back() == 'n')) {
    t.pop_back();
  }
  if (t.empty()) throw std::invalid_argument(expected);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != '\0' || !std::isfinite(v)) throw std::invalid_argument(expected);
  if (m.unit == ThrustMargin::Unit::kFractionOfFmax) {
    if (!(v >= 0 && v < 100)) throw std::invalid_argument("expected a percentage of F_max in [0, 100), got '" + text + "'");
    m.value = v / 100.0;
  } else {
    if (!(v >= 0)) throw std::invalid_argument("expected newtons >= 0, got '" + text + "'");
    m.value = v;
  }
  return m;
}

std::string to_string(const ThrustMargin& m) {
  return m.unit == ThrustMargin::Unit::kNewton ? format_number(m.value) + " N"
                                               : format_number(m.value * 100.0) + " % of F_max";
}

bool VehicleDefaultsOptions::IsValid(std::string* why) const {
  if (phi_pe && !(std::isfinite(*phi_pe) && std::abs(*phi_pe) < 0.5 * 3.141592653589793))
    return bad(why, "phi_pe", "finite |phi_pe| < pi/2 rad", *phi_pe);
  if (!(std::isfinite(phi0) && std::abs(phi0) < 0.5 * 3.141592653589793))
    return bad(why, "phi0", "finite |phi0| < pi/2 rad", phi0);
  if (!std::isfinite(r0)) return bad(why, "r0", "finite (rad/s)", r0);
  if (!IsMemberValid(margin, "margin", why)) return false;
  if (!(amplitude_fraction > 0 && amplitude_fraction <= 1))
    return bad(why, "amplitude_fraction", "in (0, 1]", amplitude_fraction);
  if (!(std::isfinite(distance) && distance > 0)) return bad(why, "distance", "finite > 0 m", distance);
  if (!IsMemberValid(optimiser, "optimiser", why)) return false;
  return true;
}

const char* to_string(VehicleDefaultsStatus s) noexcept {
  switch (s) {
    case VehicleDefaultsStatus::kOk: return "ok";
    case VehicleDefaultsStatus::kCannotHover: return "cannot_hover";
    case VehicleDefaultsStatus::kPhiPeOutsideRange: return "phi_pe_outside_range";
    case VehicleDefaultsStatus::kNoAmplitude: return "no_amplitude";
  }
  return "?";
}

VehicleDefaults vehicle_defaults(const QuadFaultModel& q, const VehicleDefaultsOptions& o) {
  ValidateOrThrow(o, "VehicleDefaultsOptions");
  VehicleDefaults d;
  d.margin_N = o.margin.newtons(q.Fmax);
  d.optimum = optimise_phi_pe(q, o.optimiser);
  if (d.optimum.status == PhiPeStatus::kInfeasible) {
    d.status = VehicleDefaultsStatus::kCannotHover;
    d.message = "no allowable phi_PE: the vehicle cannot hold a periodic equilibrium on three rotors (" +
                d.optimum.message + ")";
    return d;
  }
  if (o.phi_pe) {
    d.phi_pe = *o.phi_pe;
    const PeRange& rg = d.optimum.range;
    if (!(d.phi_pe >= rg.phi_min && d.phi_pe <= rg.phi_max)) {
      d.status = VehicleDefaultsStatus::kPhiPeOutsideRange;
      d.message = "phi_PE " + g4(d.phi_pe * 57.29577951308232) + " deg is outside the allowable range [" +
                  g4(rg.phi_min * 57.29577951308232) + ", " + g4(rg.phi_max * 57.29577951308232) +
                  "] deg of this vehicle";
      return d;
    }
  } else {
    if (d.optimum.status != PhiPeStatus::kOk) {
      // A solver failed or they disagree: the optimiser's best converged answer is still the best
      // known, but say so.
      d.message = std::string("phi_PE optimiser status ") + to_string(d.optimum.status) + ": " + d.optimum.message;
    }
    d.phi_pe = d.optimum.phi_opt;
    d.phi_pe_optimal = true;
  }
  const PeriodicEquilibrium pe = periodic_equilibrium(q, d.phi_pe);
  d.pe_margin_N = pe.margin;
  d.horizon = minimal_certified_horizon(q, 0.0, RollInitial{o.phi0, 0.0, 0.0}, d.phi_pe, o.r0, o.horizon);
  PsmpAmplitudeOptions po = o.psmp;
  po.margin = d.margin_N;
  po.distance = o.distance;
  po.travel_time.reset();
  d.psmp = psmp_amplitude(q, d.phi_pe, po);
  if (!d.psmp || !(d.psmp.a_margin > 0)) {
    d.status = VehicleDefaultsStatus::kNoAmplitude;
    d.message = "no PSMP amplitude keeps " + g4(d.margin_N) + " N of saturation margin at phi_PE " +
                g4(d.phi_pe * 57.29577951308232) + " deg: " + to_string(d.psmp.status) + " (PE margin " +
                g4(d.psmp.margin_pe) + " N)";
    return d;
  }
  d.amplitude_cap = d.psmp.a_margin;
  d.amplitude = std::min(o.amplitude_fraction * d.psmp.a_bound, d.psmp.a_margin);
  d.mean_speed = psmp_mean_speed(q, d.phi_pe, d.amplitude);
  d.status = VehicleDefaultsStatus::kOk;
  return d;
}

}  // namespace ftmr
