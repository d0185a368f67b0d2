#include "ftmr/planner/asmp.hpp"

#include "ftmr/planner/inverse_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include "ftmr/core/constants.hpp"
#include "ftmr/core/numerics.hpp"

namespace ftmr {
namespace {


// Polynomial helpers in tau = t - t0.
inline double poly_phi(const std::array<double, 6>& a, double s) noexcept {
  return a[0] + s * (a[1] + s * (a[2] + s * (a[3] + s * (a[4] + s * a[5]))));
}
inline double poly_dphi(const std::array<double, 6>& a, double s) noexcept {
  return a[1] + s * (2 * a[2] + s * (3 * a[3] + s * (4 * a[4] + s * 5 * a[5])));
}
inline double poly_ddphi(const std::array<double, 6>& a, double s) noexcept {
  return 2 * a[2] + s * (6 * a[3] + s * (12 * a[4] + s * 20 * a[5]));
}
inline double poly_dddphi(const std::array<double, 6>& a, double s) noexcept {
  return 6 * a[3] + s * (24 * a[4] + s * 60 * a[5]);
}

/// Real roots of c2 s^2 + c1 s + c0 = 0 (cancellation-free). Returns the count.
int quadratic_roots(double c2, double c1, double c0, double* r) noexcept {
  const double scale = std::max({std::abs(c2), std::abs(c1), std::abs(c0)});
  if (!(scale > 0)) return 0;
  if (std::abs(c2) <= 1e-14 * scale) {
    if (std::abs(c1) <= 1e-14 * scale) return 0;
    r[0] = -c0 / c1;
    return 1;
  }
  const double d = c1 * c1 - 4 * c2 * c0;
  if (d < 0) return 0;
  const double qq = -0.5 * (c1 + std::copysign(std::sqrt(d), c1));
  if (qq == 0) {
    r[0] = 0;
    return 1;
  }
  r[0] = qq / c2;
  r[1] = c0 / qq;
  return 2;
}

/// Real roots of c3 s^3 + c2 s^2 + c1 s + c0 = 0 in closed form (Cardano / trigonometric),
/// each polished by two Newton steps. Returns the count (<= 3).
int cubic_roots(double c3, double c2, double c1, double c0, double* r) noexcept {
  const double scale = std::max({std::abs(c3), std::abs(c2), std::abs(c1), std::abs(c0)});
  if (!(scale > 0)) return 0;
  if (std::abs(c3) <= 1e-12 * scale) return quadratic_roots(c2, c1, c0, r);
  const double A = c2 / c3, B = c1 / c3, C = c0 / c3;
  // s = y - A/3: y^3 + p y + q = 0.
  const double p = B - A * A / 3, q = 2 * A * A * A / 27 - A * B / 3 + C;
  const double disc = q * q / 4 + p * p * p / 27;
  int n = 0;
  if (disc > 0) {
    const double sq = std::sqrt(disc);
    const double u = std::cbrt(-q / 2 + sq), v = std::cbrt(-q / 2 - sq);
    r[n++] = u + v - A / 3;
  } else if (p == 0) {
    r[n++] = -A / 3;
  } else {
    const double m = 2 * std::sqrt(-p / 3);
    const double arg = std::clamp(3 * q / (p * m), -1.0, 1.0);
    const double th = std::acos(arg) / 3;
    for (int k = 0; k < 3; ++k) r[n++] = m * std::cos(th - 2 * kPi * k / 3) - A / 3;
  }
  for (int i = 0; i < n; ++i) {
    for (int it = 0; it < 2; ++it) {
      const double s = r[i];
      const double f = ((c3 * s + c2) * s + c1) * s + c0, df = (3 * c3 * s + 2 * c2) * s + c1;
      if (df != 0) r[i] = s - f / df;
    }
  }
  return n;
}

struct RollExtrema {
  double max = 0, min = 0;
  // interior stationary points of phi_a (for sub-interval extrema)
  int n = 0;
  double s[24];
};

constexpr int kSamples = 24;

/// Extrema of phi_a over [0, T]: endpoints plus stationary points, located by the sign of
/// phi_a' on a 24-interval grid and refined by safeguarded Newton on phi_a' (a quartic).
void roll_extrema(const AsmpTrajectory& tr, RollExtrema* e) noexcept {
  const auto& a = tr.a;
  e->n = 0;
  e->max = std::max(poly_phi(a, 0), poly_phi(a, tr.T));
  e->min = std::min(poly_phi(a, 0), poly_phi(a, tr.T));
  const double h = tr.T / kSamples;
  double s0 = 0, d0 = poly_dphi(a, 0);
  for (int k = 1; k <= kSamples; ++k) {
    const double s1 = k * h, d1 = poly_dphi(a, s1);
    if ((d0 < 0 && d1 > 0) || (d0 > 0 && d1 < 0)) {
      double lo = s0, hi = s1, flo = d0, x = 0.5 * (s0 + s1);
      for (int it = 0; it < 40; ++it) {
        const double f = poly_dphi(a, x), df = poly_ddphi(a, x);
        if ((f < 0) == (flo < 0)) { lo = x; flo = f; } else { hi = x; }
        double xn = (df != 0) ? x - f / df : 0.5 * (lo + hi);
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
        if (std::abs(xn - x) <= 1e-15 * tr.T) { x = xn; break; }
        x = xn;
      }
      if (e->n < 24) e->s[e->n++] = x;
      const double v = poly_phi(a, x);
      e->max = std::max(e->max, v);
      e->min = std::min(e->min, v);
    }
    s0 = s1;
    d0 = d1;
  }
}

/// min of phi_a over [s_lo, s_hi] using the stationary points found by roll_extrema().
double roll_min_on(const AsmpTrajectory& tr, const RollExtrema& e, double s_lo, double s_hi) noexcept {
  double m = std::min(poly_phi(tr.a, s_lo), poly_phi(tr.a, s_hi));
  for (int i = 0; i < e.n; ++i)
    if (e.s[i] > s_lo && e.s[i] < s_hi) m = std::min(m, poly_phi(tr.a, e.s[i]));
  return m;
}

}  // namespace

void AsmpTrajectory::eval(double t, double* phi, double* phi_dot, double* phi_ddot) const noexcept {
  double s = t - t0;
  if (s >= T) {
    *phi = phi_pe;
    *phi_dot = 0;
    *phi_ddot = 0;
    return;
  }
  if (s < 0) s = 0;
  *phi = poly_phi(a, s);
  *phi_dot = poly_dphi(a, s);
  *phi_ddot = poly_ddphi(a, s);
}

AttitudeReference AsmpTrajectory::reference(double t, double z_d) const noexcept {
  AttitudeReference r;
  eval(t, &r.phi, &r.phi_dot, &r.phi_ddot);
  r.z = z_d;
  return r;
}

AsmpTrajectory make_asmp(double t0, double T, const RollInitial& in, double phi_pe) noexcept {
  AsmpTrajectory tr;
  tr.t0 = t0;
  tr.T = T;
  tr.phi_pe = phi_pe;
  const double d = phi_pe - in.phi, v = in.phi_dot, acc = in.phi_ddot;
  const double T2 = T * T, T3 = T2 * T;
  tr.a[0] = in.phi;
  tr.a[1] = v;
  tr.a[2] = 0.5 * acc;
  tr.a[3] = (20 * d - 12 * v * T - 3 * acc * T2) / (2 * T3);       // eq. (27)
  tr.a[4] = (-30 * d + 16 * v * T + 3 * acc * T2) / (2 * T3 * T);
  tr.a[5] = (12 * d - 6 * v * T - acc * T2) / (2 * T3 * T2);
  return tr;
}

CriticalTimes critical_times(const AsmpTrajectory& tr) noexcept {
  const auto& a = tr.a;
  const double T = tr.T;
  CriticalTimes c;
  // Extrema of the cubic phi_a'' on [0, T]: endpoints and roots of phi_a''' (quadratic).
  double cand[4] = {0, T, 0, 0};
  int n = 2;
  double r[2];
  const int nr = quadratic_roots(60 * a[5], 24 * a[4], 6 * a[3], r);
  for (int i = 0; i < nr; ++i)
    if (r[i] > 0 && r[i] < T) cand[n++] = r[i];
  c.tc1 = c.tc3 = 0;
  c.ddphi_max = c.ddphi_min = poly_ddphi(a, 0);
  for (int i = 1; i < n; ++i) {
    const double v = poly_ddphi(a, cand[i]);
    if (v > c.ddphi_max) { c.ddphi_max = v; c.tc1 = cand[i]; }
    if (v < c.ddphi_min) { c.ddphi_min = v; c.tc3 = cand[i]; }
  }
  // t_c2: first zero of phi_a'' in (0, T) after which it is negative.
  const double scale = std::max(std::abs(c.ddphi_max), std::abs(c.ddphi_min));
  const double eps_s = 1e-9 * T;
  // phi_a'' already negative at 0, or zero at 0 and turning negative (phi_a'''(0) < 0).
  const double dd0 = poly_ddphi(a, 0);
  if (dd0 < -1e-12 * scale || (dd0 <= 1e-12 * scale && poly_dddphi(a, 0) < 0)) {
    c.tc2 = 0;
    return c;
  }
  double z[3];
  const int nz = cubic_roots(20 * a[5], 12 * a[4], 6 * a[3], 2 * a[2], z);
  for (int i = 1; i < nz; ++i)  // insertion sort of <= 3 roots
    for (int j = i; j > 0 && z[j] < z[j - 1]; --j) std::swap(z[j], z[j - 1]);
  c.tc2 = T;
  for (int i = 0; i < nz; ++i) {
    if (!(z[i] > eps_s && z[i] < T - eps_s)) continue;
    const double after = poly_ddphi(a, std::min(T, z[i] + 1e-6 * T));
    if (after < 0) {
      c.tc2 = z[i];
      break;
    }
  }
  return c;
}

AsmpFeasibility asmp_feasibility(const QuadFaultModel& q, const AsmpTrajectory& tr, double r0) noexcept {
  AsmpFeasibility f;
  if (!(tr.T > 0) || !std::isfinite(tr.T) || !std::isfinite(r0) || !(q.kr > 0) || !(q.Iz > 0) ||
      !(q.Ix > 0) || !(q.l > 0) || q.b == 0) {
    f.status = PlanStatus::kInvalidInput;
    f.message = "asmp_feasibility: expected T > 0, finite r0, k_r > 0, b != 0";
    return f;
  }
  for (double v : tr.a)
    if (!std::isfinite(v)) {
      f.status = PlanStatus::kInvalidInput;
      f.message = "asmp_feasibility: non-finite quintic coefficients";
      return f;
    }
  const double D = q.Iz - q.Iy, babs = std::abs(q.b), mg = q.m * q.g;
  f.tc = critical_times(tr);
  RollExtrema e;
  roll_extrema(tr, &e);
  f.phi_max = e.max;
  f.phi_min = e.min;
  const double abs_max = std::max(std::abs(e.max), std::abs(e.min));
  const double abs_min = (e.min <= 0 && e.max >= 0) ? 0.0 : std::min(std::abs(e.min), std::abs(e.max));
  // Line 1 (eq. (29), with (22)): max |phi_a| <= acos(m g / (2 F_max)).
  const double ratio = mg / (2 * q.Fmax);
  f.line1 = abs_max;
  f.line1_limit = (ratio >= 0 && ratio <= 1) ? std::acos(ratio) : -1.0;
  if (!(abs_max < 0.5 * kPi)) {
    f.status = PlanStatus::kInfeasible;
    f.message = "ASMP roll reaches +-90 deg";
    return f;
  }
  // Lemma 2 (D.1)-(D.3), with the actual r0 (aligned with sign(b)).
  const double r0a = q.b > 0 ? r0 : -r0;
  f.u_r_max = babs * mg / std::cos(abs_max);
  const double r_inf_hi = f.u_r_max / q.kr;
  const double r_bar = std::max(r_inf_hi, std::abs(r0a));
  f.r_max = r_bar;
  f.u_p_max = q.Ix * (D / q.Ix * r_bar * r_bar * std::max(std::tan(e.max), 0.0) + f.tc.ddphi_max);
  f.u_r_min = babs * (mg / std::cos(abs_min) - 2.0 / q.l * f.u_p_max);
  const double r_inf_lo = f.u_r_min / q.kr;
  auto r_low = [&](double s) { return r_inf_lo + (r0a - r_inf_lo) * std::exp(-q.kr * s / q.Iz); };
  // Line 2: bar u_p <= l F_max.
  f.line2 = f.u_p_max;
  f.line2_limit = q.l * q.Fmax;
  // Line 3: on [t_c2, T] (deceleration phase), underline r clamped at 0 (docs/papers.md Q6).
  const double rl = std::max(std::min(r_low(f.tc.tc2), r_low(tr.T)), 0.0);
  f.r_low_tc2 = std::max(r_low(f.tc.tc2), 0.0);
  const double phi_min_B = roll_min_on(tr, e, f.tc.tc2, tr.T);
  const double tanB = std::tan(phi_min_B);
  const double rho = tanB >= 0 ? rl * rl : r_bar * r_bar;
  f.line3 = D / q.Ix * rho * tanB + f.tc.ddphi_min;
  // Negative roll before t_c2 (phi_a'' >= 0 there): pointwise on the sample grid.
  double lineA = 1.0;
  if (roll_min_on(tr, e, 0.0, f.tc.tc2) < 0) {
    for (int k = 0; k <= kSamples; ++k) {
      const double s = f.tc.tc2 * k / kSamples;
      const double ph = poly_phi(tr.a, s);
      if (ph >= 0) continue;
      // |r(t)| <= max(|bar r(t)|, |underline r(t)|) pointwise (both solve (D.1) from r0).
      const double rh = r_inf_hi + (r0a - r_inf_hi) * std::exp(-q.kr * s / q.Iz);
      const double rmag = std::max(std::abs(rh), std::abs(r_low(s)));
      lineA = std::min(lineA, D / q.Ix * rmag * rmag * std::tan(ph) + poly_ddphi(tr.a, s));
    }
  }
  if (r_inf_lo < -r_bar) {
    f.status = PlanStatus::kInfeasible;
    f.message = "Lemma 2: yaw-rate bounds do not close (underline u_r / k_r < -bar r)";
  } else if (f.line1_limit < 0 || f.line1 > f.line1_limit) {
    f.status = PlanStatus::kInfeasible;
    f.message = "eq. (29) line 1: max |phi_a| > acos(m g / (2 F_max))";
  } else if (e.min < 0 && tr.phi_pe < 0) {
    f.status = PlanStatus::kInfeasible;
    f.message = "eq. (29) line 1: phi_PE < 0";
  } else if (f.line2 > f.line2_limit) {
    f.status = PlanStatus::kInfeasible;
    f.message = "eq. (29) line 2: bar u_p > l F_max (upper thrust limit)";
  } else if (f.line3 < 0) {
    f.status = PlanStatus::kInfeasible;
    f.message = "eq. (29) line 3: lower bound of u_p < 0 during deceleration";
  } else if (lineA < 0) {
    f.status = PlanStatus::kInfeasible;
    f.message = "eq. (29) line 3 (negative roll before t_c2): lower bound of u_p < 0";
  } else {
    f.status = PlanStatus::kOk;
  }
  return f;
}

namespace {

bool search_ok(const HorizonSearch& s) noexcept {
  return s.T_min > 0 && s.T_max > s.T_min && s.grid >= 2 && s.tol > 0 && std::isfinite(s.T_max);
}

template <class Pred>
AsmpHorizon minimal_horizon(const HorizonSearch& s, Pred ok) noexcept {
  AsmpHorizon h;
  if (!search_ok(s)) {
    h.status = PlanStatus::kInvalidInput;
    h.message = "HorizonSearch: expected 0 < T_min < T_max, grid >= 2, tol > 0";
    return h;
  }
  const double ratio = std::pow(s.T_max / s.T_min, 1.0 / (s.grid - 1));
  double prev = 0, T = s.T_min;
  for (int k = 0; k < s.grid; ++k, prev = T, T *= ratio) {
    if (k == s.grid - 1) T = s.T_max;
    if (!ok(T)) continue;
    if (k == 0) {
      h.status = PlanStatus::kOk;
      h.T = T;
      h.message = "T_min already feasible";
      return h;
    }
    h.status = PlanStatus::kOk;
    h.T = numerics::bisect(ok, prev, T, false, s.tol).flip;  // first feasible end of the bracket
    return h;
  }
  h.status = PlanStatus::kInfeasible;
  h.message = "no horizon in [T_min, T_max] is feasible";
  return h;
}

}  // namespace

AsmpHorizon minimal_certified_horizon(const QuadFaultModel& q, double t0, const RollInitial& init,
                                      double phi_pe, double r0, const HorizonSearch& s) noexcept {
  return minimal_horizon(s, [&](double T) {
    return static_cast<bool>(asmp_feasibility(q, make_asmp(t0, T, init, phi_pe), r0));
  });
}

InverseDynamicsCheck asmp_inverse_dynamics(const QuadFaultModel& q, const AsmpTrajectory& tr, double r0,
                                           double dt) noexcept {
  InverseDynamicsCheck out;
  const int n = std::max(1, static_cast<int>(std::ceil(tr.T / dt)));
  const double h = tr.T / n;
  // Reference inverse dynamics (planner/inverse_dynamics.hpp) at tau = s, yaw rate r.
  auto inv = [&](double s, double r) { return reference_inverse_dynamics(q, tr.reference(tr.t0 + s, 0.0), r); };
  auto rdot = [&](double s, double r) { return inv(s, r).r_dot; };
  auto check = [&](const ReferenceInverse& id, double s) {
    double ex = 0;
    if (!id) ex = q.Fmax;  // singular / invalid reference point: counts as a violation
    for (double F : id.F) ex = std::max({ex, -F, F - q.Fmax});
    if (ex > 1e-12 * q.Fmax) {
      if (out.within_limits) out.first_violation = s;
      out.within_limits = false;
      out.max_excess = std::max(out.max_excess, ex);
    }
  };
  double r = r0;
  for (int k = 0; k < n; ++k) {
    const double s = k * h;
    const ReferenceInverse id = inv(s, r);
    check(id, s);
    const double k1 = id.r_dot, k2 = rdot(s + h / 2, r + h / 2 * k1);
    const double k3 = rdot(s + h / 2, r + h / 2 * k2), k4 = rdot(s + h, r + h * k3);
    r += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  check(inv(tr.T, r), tr.T);
  out.r_end = r;
  return out;
}

AsmpHorizon minimal_inverse_dynamics_horizon(const QuadFaultModel& q, double t0, const RollInitial& init,
                                             double phi_pe, double r0, const HorizonSearch& s,
                                             double dt) noexcept {
  return minimal_horizon(s, [&](double T) {
    return asmp_inverse_dynamics(q, make_asmp(t0, T, init, phi_pe), r0, dt).within_limits;
  });
}

}  // namespace ftmr
