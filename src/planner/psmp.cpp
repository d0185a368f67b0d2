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

/// psmp_amplitude_bound from tan(phi) and cos(phi) (bit-identical with std::tan / std::cos).
double amplitude_bound_tc(const QuadFaultModel& q, double tan_phi, double c, double r, double psi_dot,
                          bool printed) noexcept {
  const double D = q.Iz - q.Iy;
  const double beta1 = D * r * r * tan_phi;
  const double beta2 = 2 * D * r * r / (c * c);
  const double w2 = q.Ix * psi_dot * psi_dot;
  const double first = (q.l * q.Fmax - beta1) / w2;  // (G.4) line 1
  const double den = printed ? beta2 - w2 : beta2 + w2;
  const double second = den > 0 ? beta1 / den : std::numeric_limits<double>::infinity();
  return std::min(first, second);
}

/// The PSMP means at phi = phi_psmp (design_psmp's iteration): r = r_PE(phi), psi_dot = r / cos(phi),
/// a_max = bound (35); tan(phi) and cos(phi) evaluated once (they were evaluated 2 and 3 times).
void psmp_means(const QuadFaultModel& q, double phi, PsmpPlan& p, double* tan_phi, double* cos_phi) noexcept {
  *tan_phi = std::tan(phi);
  *cos_phi = std::cos(phi);
  p.phi_psmp = phi;
  p.r_psmp = pe_yaw_rate_tc(q, *tan_phi, *cos_phi);
  p.psi_dot_psmp = p.r_psmp / *cos_phi;
  p.a_max = amplitude_bound_tc(q, *tan_phi, *cos_phi, p.r_psmp, p.psi_dot_psmp, false);
}
/// The amplitude of design_psmp for the leg's a_req (eq. (34), capped): at most 8 iterations
/// a <- min(a_req, frac a_max(phi_PE - a)) from a_0 = min(a_req, phi_PE / 2). An iteration that
/// returns the a it started from (bit for bit) has reached the fixed point: every further
/// iteration would repeat it exactly, so stopping there gives the same plan as the 8 iterations
/// (typically after one iteration, when a_req binds). Sets p.a (if feasible), p.phi_psmp,
/// r_psmp, psi_dot_psmp, a_max, a_max_printed; false if the bound leaves no amplitude.
/// *a_used_max: the largest a the iteration used (a_0 and every update).
bool amplitude_fixed_point(const QuadFaultModel& q, double phi_pe, double a_req, double frac, PsmpPlan& p,
                           double* a_used_max) noexcept {
  double a = std::min(a_req, 0.5 * phi_pe);
  double used = a;
  bool fixed = false, finite = std::isfinite(a);
  double tan_p = 0, cos_p = 1;  // tan, cos of p.phi_psmp
  for (int it = 0; it < 8; ++it) {
    psmp_means(q, phi_pe - a, p, &tan_p, &cos_p);
    const double a_next = std::min(a_req, frac * p.a_max);
    fixed = a_next == a;
    a = a_next;
    finite = finite && std::isfinite(a);
    used = std::max(used, a);
    if (!(a > 0) || fixed) break;
  }
  *a_used_max = finite ? used : std::numeric_limits<double>::quiet_NaN();
  if (!(p.a_max > 0) || !(a > 0) || !std::isfinite(a)) {
    const double printed = amplitude_bound_tc(q, tan_p, cos_p, p.r_psmp, p.psi_dot_psmp, true);
    p.a_max_printed = std::isfinite(printed) ? printed : 0.0;
    return false;
  }
  p.a = a;
  if (!fixed) psmp_means(q, phi_pe - a, p, &tan_p, &cos_p);  // at the fixed point: the last iteration's already
  const double pr = amplitude_bound_tc(q, tan_p, cos_p, p.r_psmp, p.psi_dot_psmp, true);
  p.a_max_printed = std::isfinite(pr) ? pr : 0.0;
  return true;
}

}  // namespace

PsmpFreeAmplitude psmp_free_amplitude(const QuadFaultModel& q, const PeriodicEquilibrium& pe, double frac) noexcept {
  PsmpFreeAmplitude f;
  f.phi_pe = pe.phi;
  f.frac = frac;
  if (!pe || !(frac > 0 && frac <= 1)) return f;
  PsmpPlan p;
  double used = 0;
  f.valid = amplitude_fixed_point(q, pe.phi, std::numeric_limits<double>::infinity(), frac, p, &used) &&
            std::isfinite(used);
  f.a_used_max = used;
  f.a = p.a;
  f.phi_psmp = p.phi_psmp;
  f.r_psmp = p.r_psmp;
  f.psi_dot_psmp = p.psi_dot_psmp;
  f.a_max = p.a_max;
  f.a_max_printed = p.a_max_printed;
  return f;
}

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
  return amplitude_bound_tc(q, std::tan(phi), std::cos(phi), r, psi_dot, printed);
}

double psmp_mean_speed(const QuadFaultModel& q, double phi_pe, double a) noexcept {
  const double c = std::cos(phi_pe);
  return q.m * q.g * a / (2 * q.kt * c * c);  // (F.7)
}

PsmpPlan design_psmp(const QuadFaultModel& q, const PeriodicEquilibrium& pe, double t0, double x, double y,
                     double psi, double x_d, double y_d, double t_earliest, double duration,
                     double frac, double a_cap, double a_fixed, double w_factor,
                     const PsmpFreeAmplitude* free_amplitude) noexcept {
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
  double a_req = duration > 0 ? 2 * q.kt * c * c * p.distance / (q.m * q.g * duration)
                              : std::numeric_limits<double>::infinity();
  a_req = std::min(a_req, a_cap);
  bool feasible = false;
  const PsmpFreeAmplitude* fa = free_amplitude;
  if (a_fixed > 0) {
    // The authors' constant amplitude: (34) and (35) are not applied; the bound is only evaluated.
    double tan_p = 0, cos_p = 1;
    p.a = a_fixed;
    psmp_means(q, pe.phi - a_fixed, p, &tan_p, &cos_p);
    const double pr = amplitude_bound_tc(q, tan_p, cos_p, p.r_psmp, p.psi_dot_psmp, true);
    p.a_max_printed = std::isfinite(pr) ? pr : 0.0;
    feasible = true;
  } else if (fa && fa->valid && fa->phi_pe == pe.phi && fa->frac == frac && a_req >= fa->a_used_max) {
    // The leg's a_req limits no step of the iteration: its result is the free one (bit for bit).
    p.a = fa->a;
    p.phi_psmp = fa->phi_psmp;
    p.r_psmp = fa->r_psmp;
    p.psi_dot_psmp = fa->psi_dot_psmp;
    p.a_max = fa->a_max;
    p.a_max_printed = fa->a_max_printed;
    feasible = true;
  } else {
    double used = 0;
    feasible = amplitude_fixed_point(q, pe.phi, a_req, frac, p, &used);
  }
  if (!feasible) {
    p.status = PlanStatus::kInfeasible;
    p.message = "PSMP: amplitude bound (35) <= 0 at this phi_PE";
    return p;
  }
  if (!std::isfinite(p.psi_dot_psmp) || p.psi_dot_psmp == 0) {
    p.status = PlanStatus::kInfeasible;
    p.message = "PSMP: no periodic equilibrium at the PSMP mean roll phi_PE - a";
    return p;
  }
  p.omega = w_factor * p.psi_dot_psmp;  // (34) with w_factor = 1
  p.mean_speed = psmp_mean_speed(q, pe.phi, p.a);
  p.status = PlanStatus::kOk;
  return p;
}

}  // namespace ftmr
