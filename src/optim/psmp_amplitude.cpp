// Optimal PSMP amplitude (Remark 5); rotor thrusts along the PSMP reference by NDI inversion.
#include "ftmr/optim/psmp_amplitude.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "ftmr/planner/inverse_dynamics.hpp"
#include "ftmr/planner/psmp.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/core/format.hpp"
#include "ftmr/core/numerics.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {


std::string num(double v) { return format_number(v); }

}  // namespace

bool PsmpThrustOptions::IsValid(std::string* why) const {
  if (periods < 1) {
    if (why) *why = "periods: expected >= 1, got " + std::to_string(periods);
    return false;
  }
  if (steps_per_period < 20) {
    if (why) *why = "steps_per_period: expected >= 20, got " + std::to_string(steps_per_period);
    return false;
  }
  return true;
}

bool PsmpAmplitudeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(margin) && margin >= 0))
    return fail("margin: expected a finite number >= 0 N, got " + num(margin));
  if (!(std::isfinite(distance) && distance > 0))
    return fail("distance: expected a finite number > 0 m, got " + num(distance));
  if (travel_time && !(std::isfinite(*travel_time) && *travel_time > 0))
    return fail("travel_time: expected a finite number > 0 s, got " + num(*travel_time));
  if (scan_points < 10)
    return fail("scan_points: expected >= 10, got " + std::to_string(scan_points));
  if (!(tolerance > 0 && tolerance <= 1e-3))
    return fail("tolerance: expected in (0, 1e-3] rad, got " + num(tolerance));
  std::string w;
  if (!thrusts.IsValid(&w)) return fail("thrusts." + w);
  return true;
}

const char* to_string(PsmpAmplitudeStatus s) {
  switch (s) {
    case PsmpAmplitudeStatus::kOk: return "ok";
    case PsmpAmplitudeStatus::kInvalidPe: return "invalid_pe";
    case PsmpAmplitudeStatus::kNoBound: return "no_bound";
    case PsmpAmplitudeStatus::kMarginUnattainable: return "margin_unattainable";
    case PsmpAmplitudeStatus::kTooSlow: return "too_slow";
  }
  return "invalid_pe";
}

PsmpThrustProfile psmp_reference_thrusts(const QuadFaultModel& q, double phi_pe, double a,
                                         const PsmpThrustOptions& options) {
  ValidateOrThrow(options, "PsmpThrustOptions");
  if (!(std::isfinite(a) && a >= 0))
    throw std::invalid_argument("a: expected a finite amplitude >= 0 rad, got " + num(a));
  PsmpThrustProfile out;
  const PeriodicEquilibrium pe = periodic_equilibrium(q, phi_pe);
  const PeriodicEquilibrium mean = periodic_equilibrium(q, phi_pe - a);
  if (pe.status == PlanStatus::kInvalidInput || mean.status == PlanStatus::kInvalidInput ||
      pe.psi_dot == 0 || mean.psi_dot == 0) {
    out.message = "no periodic equilibrium at phi_PE or at the PSMP mean phi_PE - a";
    return out;
  }
  // The reference (30)/(33) from the planner, t_p = 0, omega_p = psi_dot_PSMP (34).
  PsmpPlan plan;
  plan.status = PlanStatus::kOk;
  plan.phi_pe = phi_pe;
  plan.a = a;
  plan.omega = mean.psi_dot;
  plan.t_p = 0.0;
  out.omega = plan.omega;
  const double period = 2.0 * kPi / std::abs(plan.omega);
  const int n = options.periods * options.steps_per_period;
  const double h = period / options.steps_per_period;
  out.duration = n * h;

  double r = pe.r;  // at the PE until t_p
  out.min_margin = std::numeric_limits<double>::infinity();
  out.F_min = {1e300, 1e300, 1e300};
  out.F_max = {-1e300, -1e300, -1e300};
  out.r_min = out.r_max = r;
  // Inverse dynamics of the reference (planner/inverse_dynamics.hpp) at time t, yaw rate rr.
  auto inv = [&](double t, double rr) { return reference_inverse_dynamics(q, plan.reference(t, 0.0), rr); };
  auto rdot = [&](double t, double rr) { return inv(t, rr).r_dot; };
  for (int k = 0; k <= n; ++k) {
    const double t = k * h;
    const ReferenceInverse id = inv(t, r);
    if (!id) {
      out.message = "singular or invalid reference point along the PSMP";
      out.min_margin = 0;
      return out;
    }
    for (int i = 0; i < 3; ++i) {
      const double F = id.F[static_cast<size_t>(i)];
      out.F_min[i] = std::min(out.F_min[i], F);
      out.F_max[i] = std::max(out.F_max[i], F);
      const double m = std::min(F, q.Fmax - F);
      if (m < out.min_margin) {
        out.min_margin = m;
        out.t_min_margin = t;
      }
    }
    out.r_min = std::min(out.r_min, r);
    out.r_max = std::max(out.r_max, r);
    if (k == n) break;
    // RK4 on r' = f(t, r).
    const double k1 = id.r_dot;
    const double k2 = rdot(t + 0.5 * h, r + 0.5 * h * k1);
    const double k3 = rdot(t + 0.5 * h, r + 0.5 * h * k2);
    const double k4 = rdot(t + h, r + h * k3);
    r += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  if (!std::isfinite(out.min_margin)) {
    out.message = "non-finite thrust along the PSMP reference";
    out.min_margin = 0;
    return out;
  }
  out.ok = true;
  return out;
}

double psmp_bound_at(const QuadFaultModel& q, double phi_pe, double a) {
  const PeriodicEquilibrium mean = periodic_equilibrium(q, phi_pe - a);
  if (mean.status == PlanStatus::kInvalidInput || mean.psi_dot == 0) return -1.0;
  const double b = psmp_amplitude_bound(q, mean.phi, mean.r, mean.psi_dot);
  return std::isfinite(b) ? b : -1.0;
}

PsmpAmplitudeReport psmp_amplitude(const QuadFaultModel& q, double phi_pe,
                                   const PsmpAmplitudeOptions& o) {
  ValidateOrThrow(o, "PsmpAmplitudeOptions");
  PsmpAmplitudeReport rep;
  rep.phi_pe = phi_pe;
  const PeriodicEquilibrium pe = periodic_equilibrium(q, phi_pe);
  if (!pe) {
    rep.status = PsmpAmplitudeStatus::kInvalidPe;
    rep.message = std::string("phi_PE is not an allowable periodic equilibrium: ") + pe.message;
    return rep;
  }
  rep.margin_pe = pe.margin;
  rep.travel_time_requested = o.travel_time.has_value();
  if (rep.travel_time_requested) {
    const double c = std::cos(phi_pe);
    rep.a_required = 2.0 * q.kt * c * c * o.distance / (q.m * q.g * *o.travel_time);  // (34)
  }

  // 1. a_bound: largest a with A35(a) - a >= 0, from a = 0+ (scan, then bisection).
  const double a_hi = phi_pe;  // phi_PSMP = phi_PE - a >= 0 (beta1 < 0 below: A35 < 0)
  auto h35 = [&](double a) { return psmp_bound_at(q, phi_pe, a) - a; };
  const double a_small = std::min(o.tolerance, 1e-3 * a_hi);
  if (!(a_hi > 0) || !(h35(a_small) >= 0)) {
    rep.status = PsmpAmplitudeStatus::kNoBound;
    rep.message = "no amplitude a > 0 satisfies the corrected bound (35) at this phi_PE";
    return rep;
  }
  {
    const auto grid = [&](int k) { return a_small + (a_hi - a_small) * k / o.scan_points; };
    const numerics::FirstChange c =
        numerics::scan_then_bisect(grid, o.scan_points + 1, [&](double a) { return h35(a) >= 0; }, true, o.tolerance);
    rep.a_bound = c.bracket.keep;  // the whole scanned range when h35 never turns negative
  }

  // 2. a_margin: the connected set from a = 0+ on which M_PSMP(a) >= margin.
  auto margin_of = [&](double a) {
    ++rep.thrust_evaluations;
    const PsmpThrustProfile p = psmp_reference_thrusts(q, phi_pe, a, o.thrusts);
    return p.ok ? p.min_margin : -std::numeric_limits<double>::infinity();
  };
  if (!(margin_of(a_small) >= o.margin)) {
    rep.status = PsmpAmplitudeStatus::kMarginUnattainable;
    rep.message = "even the smallest amplitude leaves less than the required margin " +
                  num(o.margin) + " N (PE margin " + num(pe.margin) + " N)";
    return rep;
  }
  {
    const auto grid = [&](int k) { return a_small + (rep.a_bound - a_small) * k / o.scan_points; };
    const numerics::FirstChange c = numerics::scan_then_bisect(
        grid, o.scan_points + 1, [&](double a) { return margin_of(a) >= o.margin; }, true, o.tolerance);
    rep.a_margin = c.bracket.keep;
    rep.margin_at_a_margin = margin_of(rep.a_margin);
  }

  // 3. Choice and travel time (F.7).
  if (rep.travel_time_requested && rep.a_required > rep.a_margin) {
    rep.status = PsmpAmplitudeStatus::kTooSlow;
    rep.message = "the required travel time needs a = " + num(rep.a_required) +
                  " rad > a_margin = " + num(rep.a_margin) + " rad; using a_margin";
    rep.a_opt = rep.a_margin;
  } else {
    rep.status = PsmpAmplitudeStatus::kOk;
    rep.a_opt = rep.travel_time_requested ? rep.a_required : rep.a_margin;
    rep.message = rep.travel_time_requested
                      ? "smallest amplitude arriving in the required time (F.7)"
                      : "largest amplitude satisfying (35) and the margin";
  }
  rep.margin_at_a_opt = margin_of(rep.a_opt);
  rep.mean_speed = psmp_mean_speed(q, phi_pe, rep.a_opt);
  rep.travel_time = rep.mean_speed > 0 ? o.distance / rep.mean_speed : 0.0;
  rep.omega = periodic_equilibrium(q, phi_pe - rep.a_opt).psi_dot;
  return rep;
}

}  // namespace ftmr
