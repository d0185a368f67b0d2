#include "ftmr/planner/psmp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include "ftmr/core/constants.hpp"

namespace ftmr {
namespace {
double wrap_2pi(double x) noexcept {
  x = std::fmod(x, 2 * kPi);
  return x < 0 ? x + 2 * kPi : x;
}
}  // namespace

AttitudeReference PsmpPlan::reference(double t, double z_d) const noexcept {
  AttitudeReference r;
  r.z = z_d;
  if (t < t_p) {
    r.phi = phi_pe;
    return r;
  }
  const double w = omega, s = t - t_p, c = std::cos(w * s), sn = std::sin(w * s);
  r.phi = phi_pe + a * (c - 1);
  r.phi_dot = -a * w * sn;
  r.phi_ddot = -a * w * w * c;  // (G.2)
  return r;
}

double psmp_amplitude_bound(const QuadFaultModel& q, double phi, double r, double psi_dot,
                            bool printed) noexcept {
  const double D = q.Iz - q.Iy, c = std::cos(phi);
  const double beta1 = D * r * r * std::tan(phi);
  const double beta2 = 2 * D * r * r / (c * c);
  const double w2 = q.Ix * psi_dot * psi_dot;
  const double first = (q.l * q.Fmax - beta1) / w2;  // (G.4) line 1
  const double den = printed ? beta2 - w2 : beta2 + w2;
  const double second = den > 0 ? beta1 / den : std::numeric_limits<double>::infinity();
  return std::min(first, second);
}

double psmp_mean_speed(const QuadFaultModel& q, double phi_pe, double a) noexcept {
  const double c = std::cos(phi_pe);
  return q.m * q.g * a / (2 * q.kt * c * c);  // (F.7)
}

PsmpPlan design_psmp(const QuadFaultModel& q, const PeriodicEquilibrium& pe, double t0, double x, double y,
                     double psi, double x_d, double y_d, double t_earliest, double duration,
                     double frac, double a_cap, double a_fixed, double w_factor) noexcept {
  PsmpPlan p;
  p.phi_pe = pe.phi;
  if (!pe) {
    p.status = PlanStatus::kInfeasible;
    p.message = "PSMP: the periodic equilibrium is infeasible";
    return p;
  }
  if (!(q.kt > 0) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(psi) || !std::isfinite(x_d) ||
      !std::isfinite(y_d) || !(frac > 0 && frac <= 1) || !std::isfinite(t0) || !std::isfinite(duration) || !(a_cap > 0) ||
      !(a_fixed >= 0 && a_fixed < 0.5 * kPi) || !(w_factor >= 0.5 && w_factor <= 2)) {
    p.status = PlanStatus::kInvalidInput;
    p.message = "PSMP: expected k_t > 0, finite positions/times, 0 < amplitude_fraction <= 1, max_amplitude > 0, "
                "0 <= fixed_amplitude < pi/2, 0.5 <= frequency_factor <= 2";
    return p;
  }
  const double dx = x_d - x, dy = y_d - y;
  p.distance = std::hypot(dx, dy);
  p.heading = std::atan2(dy, dx);  // docs/papers.md Q8: atan2, not atan
  // t_p: psi(t_p) = heading + pi/2 (mod 2 pi) with psi advancing at psi_dot_PE (docs/papers.md Q8).
  const double w_pe = pe.psi_dot, Tpe = 2 * kPi / std::abs(w_pe);
  const double dpsi = w_pe > 0 ? wrap_2pi(p.heading + 0.5 * kPi - psi) : wrap_2pi(psi - p.heading - 0.5 * kPi);
  double tp = t0 + dpsi / std::abs(w_pe);
  if (tp < t_earliest) tp += std::ceil((t_earliest - tp) / Tpe) * Tpe;
  p.t_p = tp;
  // Amplitude: (34), bounded by (35); psi_dot_PSMP depends on a -> fixed point. A fixed amplitude
  // (the authors' constant a) skips both; (35) is then only evaluated, below.
  const double c = std::cos(pe.phi);
  const bool fixed = a_fixed > 0;
  double a_req = duration > 0 ? 2 * q.kt * c * c * p.distance / (q.m * q.g * duration)
                              : std::numeric_limits<double>::infinity();
  a_req = std::min(a_req, a_cap);
  double a = fixed ? a_fixed : std::min(a_req, 0.5 * pe.phi);
  for (int it = 0; !fixed && it < 8; ++it) {
    p.phi_psmp = pe.phi - a;
    p.r_psmp = pe_yaw_rate(q, p.phi_psmp);
    p.psi_dot_psmp = p.r_psmp / std::cos(p.phi_psmp);
    p.a_max = psmp_amplitude_bound(q, p.phi_psmp, p.r_psmp, p.psi_dot_psmp, false);
    a = std::min(a_req, frac * p.a_max);
    if (!(a > 0)) break;
  }
  const double printed = psmp_amplitude_bound(q, p.phi_psmp, p.r_psmp, p.psi_dot_psmp, true);
  p.a_max_printed = std::isfinite(printed) ? printed : 0.0;
  if (!fixed && (!(p.a_max > 0) || !(a > 0) || !std::isfinite(a))) {
    p.status = PlanStatus::kInfeasible;
    p.message = "PSMP: amplitude bound (35) <= 0 at this phi_PE";
    return p;
  }
  p.a = a;
  p.phi_psmp = pe.phi - a;
  p.r_psmp = pe_yaw_rate(q, p.phi_psmp);
  p.psi_dot_psmp = p.r_psmp / std::cos(p.phi_psmp);
  p.a_max = psmp_amplitude_bound(q, p.phi_psmp, p.r_psmp, p.psi_dot_psmp, false);
  const double pr = psmp_amplitude_bound(q, p.phi_psmp, p.r_psmp, p.psi_dot_psmp, true);
  p.a_max_printed = std::isfinite(pr) ? pr : 0.0;
  if (!std::isfinite(p.psi_dot_psmp) || p.psi_dot_psmp == 0) {
    p.status = PlanStatus::kInfeasible;
    p.message = "PSMP: no periodic equilibrium at the PSMP mean roll phi_PE - a";
    return p;
  }
  p.omega = w_factor * p.psi_dot_psmp;  // (34) with w_factor = 1
  p.mean_speed = psmp_mean_speed(q, pe.phi, a);
  p.status = PlanStatus::kOk;
  return p;
}

}  // namespace ftmr
