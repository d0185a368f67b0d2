#include "ftmr/planner/asmp.hpp"

#include "ftmr/planner/inverse_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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
  {
    // phi_a'(s T) = sum_j c_j s^j on s in [0, 1]: if its Bernstein coefficients share a sign,
    // phi_a is monotone and its extrema are the end values (no sampling needed).
    double c[5], tp = 1, sc = 0;
    for (int j = 0; j < 5; ++j, tp *= tr.T) {
      c[j] = (j + 1) * a[j + 1] * tp;
      sc += std::abs(c[j]);
    }
    const double b[5] = {c[0], c[0] + 0.25 * c[1], c[0] + 0.5 * c[1] + c[2] / 6,
                         c[0] + 0.75 * c[1] + 0.5 * c[2] + 0.25 * c[3], c[0] + c[1] + c[2] + c[3] + c[4]};
    const double bmin = std::min({b[0], b[1], b[2], b[3], b[4]}), bmax = std::max({b[0], b[1], b[2], b[3], b[4]});
    // >= 0 (<= 0) coefficients: phi_a' >= 0 (<= 0) on [0, T] (convex hull), zeros at the ends
    // included (rest-to-rest), so phi_a is monotone; round-off of 1e-12 of the scale is accepted.
    if (sc > 0 && (bmin >= -1e-12 * sc || bmax <= 1e-12 * sc)) return;
  }
  const double h = tr.T / kSamples;
  double s0 = 0, d0 = poly_dphi(a, 0);
  for (int k = 1; k <= kSamples; ++k) {
    const double s1 = k * h, d1 = poly_dphi(a, s1);
    // The sampled values bound the extrema too (a pair of stationary points inside one sample
    // interval has no sign change of phi_a' at the samples): docs/asmp-horizon.md relies on it.
    const double p1 = poly_phi(a, s1);
    e->max = std::max(e->max, p1);
    e->min = std::min(e->min, p1);
    if ((d0 < 0 && d1 > 0) || (d0 > 0 && d1 < 0)) {
      double lo = s0, hi = s1, flo = d0, x = 0.5 * (s0 + s1);
      for (int it = 0; it < 40; ++it) {
        const double f = poly_dphi(a, x), df = poly_ddphi(a, x);
        if ((f < 0) == (flo < 0)) { lo = x; flo = f; } else { hi = x; }
        double xn = (df != 0) ? x - f / df : 0.5 * (lo + hi);
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
        if (std::abs(xn - x) <= 1e-13 * tr.T) { x = xn; break; }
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
  // phi_a''(T) = 0 by (26) for make_asmp() trajectories; the evaluated cubic returns round-off of
  // either sign there, which made line 3 flip between certified and not from one T to the next
  // when the minimum of phi_a'' is at T (docs/asmp-horizon.md). Snap round-off to 0.
  const double coef_scale = std::abs(2 * a[2]) + std::abs(6 * a[3] * T) + std::abs(12 * a[4] * T * T) +
                            std::abs(20 * a[5] * T * T * T);
  double val[4] = {c.ddphi_max, 0, 0, 0};
  for (int i = 1; i < n; ++i) {
    double v = poly_ddphi(a, cand[i]);
    if (i == 1 && std::abs(v) <= 1e-12 * coef_scale) v = 0;
    val[i] = v;
    if (v > c.ddphi_max) { c.ddphi_max = v; c.tc1 = cand[i]; }
    if (v < c.ddphi_min) { c.ddphi_min = v; c.tc3 = cand[i]; }
  }
  // t_c2: first zero of phi_a'' in (0, T) after which it is negative.
  const double scale = std::max(std::abs(c.ddphi_max), std::abs(c.ddphi_min));
  // phi_a'' already negative at 0, or zero at 0 and turning negative (phi_a'''(0) < 0).
  const double dd0 = val[0];
  if (dd0 < -1e-12 * scale || (dd0 <= 1e-12 * scale && poly_dddphi(a, 0) < 0)) {
    c.tc2 = 0;
    return c;
  }
  // phi_a'' is monotone between consecutive points of {0, T, roots of phi_a'''}: the first
  // segment that starts >= 0 and ends < 0 holds t_c2 (safeguarded Newton on the cubic: the same
  // root as the closed-form cubic formula, without its trigonometric functions).
  for (int i = 1; i < n; ++i)  // insertion sort of the <= 4 points (with their values)
    for (int j = i; j > 0 && cand[j] < cand[j - 1]; --j) {
      std::swap(cand[j], cand[j - 1]);
      std::swap(val[j], val[j - 1]);
    }
  c.tc2 = T;
  for (int i = 0; i + 1 < n; ++i) {
    if (!(val[i] >= (i == 0 ? -1e-12 * scale : 0.0) && val[i + 1] < 0)) continue;
    double lo = cand[i], hi = cand[i + 1], x = 0.5 * (lo + hi);
    for (int it = 0; it < 60; ++it) {
      const double f = poly_ddphi(a, x), df = poly_dddphi(a, x);
      if (f == 0) break;  // the root itself (rest-to-rest: T/2)
      if (f > 0) lo = x; else hi = x;
      double xn = df != 0 ? x - f / df : 0.5 * (lo + hi);
      if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
      const bool done = std::abs(xn - x) <= 1e-12 * T || hi - lo <= 1e-12 * T;
      x = xn;
      if (done) break;
    }
    c.tc2 = x;
    break;
  }
  return c;
}

namespace {

/// Last argument and value of each elementary function of the certificate: a horizon search
/// certifies many quintics of one initial state, whose extrema are often the same end values
/// (from rest: for every T), so the same cos / tan / acos would be recomputed. Bit-identical.
struct CertificateMemo {
  double in[5] = {NAN, NAN, NAN, NAN, NAN};
  double out[5] = {0, 0, 0, 0, 0};
  /// Records out = fn(x) computed elsewhere (with the same std function) if `valid`.
  void seed(int k, double x, double out_k, bool valid) noexcept {
    if (!valid) return;
    in[k] = x;
    out[k] = out_k;
  }
  template <class F>
  double get(int k, double x, F fn) noexcept {
    if (!(x == in[k])) {
      in[k] = x;
      out[k] = fn(x);
    }
    return out[k];
  }
};

AsmpFeasibility certify(const QuadFaultModel& q, const AsmpTrajectory& tr, double r0, CertificateMemo& mm) noexcept;

}  // namespace

AsmpFeasibility asmp_feasibility(const QuadFaultModel& q, const AsmpTrajectory& tr, double r0) noexcept {
  CertificateMemo mm;
  return certify(q, tr, r0, mm);
}

namespace {

AsmpFeasibility certify(const QuadFaultModel& q, const AsmpTrajectory& tr, double r0, CertificateMemo& mm) noexcept {
  auto m_acos = [](double x) { return std::acos(x); };
  auto m_cos = [](double x) { return std::cos(x); };
  auto m_tan = [](double x) { return std::tan(x); };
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
  f.line1_limit = (ratio >= 0 && ratio <= 1) ? mm.get(0, ratio, m_acos) : -1.0;
  if (!(abs_max < 0.5 * kPi)) {
    f.status = PlanStatus::kInfeasible;
    f.message = "ASMP roll reaches +-90 deg";
    return f;
  }
  // Lemma 2 (D.1)-(D.3), with the actual r0 (aligned with sign(b)).
  const double r0a = q.b > 0 ? r0 : -r0;
  f.u_r_max = babs * mg / mm.get(1, abs_max, m_cos);
  const double r_inf_hi = f.u_r_max / q.kr;
  const double r_bar = std::max(r_inf_hi, std::abs(r0a));
  f.r_max = r_bar;
  f.u_p_max = q.Ix * (D / q.Ix * r_bar * r_bar * std::max(mm.get(2, e.max, m_tan), 0.0) + f.tc.ddphi_max);
  f.u_r_min = babs * (mg / mm.get(3, abs_min, m_cos) - 2.0 / q.l * f.u_p_max);
  const double r_inf_lo = f.u_r_min / q.kr;
  auto r_low = [&](double s) { return r_inf_lo + (r0a - r_inf_lo) * std::exp(-q.kr * s / q.Iz); };
  // Line 2: bar u_p <= l F_max.
  f.line2 = f.u_p_max;
  f.line2_limit = q.l * q.Fmax;
  // Line 3: on [t_c2, T] (deceleration phase), underline r clamped at 0 (docs/papers.md Q6).
  const double r_low_tc2 = r_low(f.tc.tc2);  // one exp for both uses
  const double rl = std::max(std::min(r_low_tc2, r_low(tr.T)), 0.0);
  f.r_low_tc2 = std::max(r_low_tc2, 0.0);
  const double phi_min_B = roll_min_on(tr, e, f.tc.tc2, tr.T);
  const double tanB = mm.get(4, phi_min_B, m_tan);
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
  f.line3_neg = lineA;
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

}  // namespace

double asmp_margin(const QuadFaultModel& q, const AsmpFeasibility& f) noexcept {
  if (f.status == PlanStatus::kInvalidInput || !(q.Ix > 0) || !(q.kr > 0))
    return -std::numeric_limits<double>::infinity();
  double g = f.line1_limit - f.line1;                      // rad
  g = std::min(g, (f.line2_limit - f.line2) / q.Ix);       // rad/s^2
  g = std::min(g, f.line3);                                // rad/s^2
  g = std::min(g, f.line3_neg);                            // rad/s^2
  g = std::min(g, f.u_r_min / q.kr + f.r_max);             // rad/s, Lemma 2 closure
  if (f.status == PlanStatus::kOk) return std::max(g, 0.0);
  return std::min(g, -std::numeric_limits<double>::min());  // phi_PE < 0 case: no own margin
}

namespace {

bool search_ok(const HorizonSearch& s) noexcept {
  return s.T_min > 0 && s.T_max > s.T_min && s.grid >= 2 && s.tol > 0 && std::isfinite(s.T_max);
}

/// Grid point k of the geometric grid (shared by both searches, so they see the same T_k).
inline double grid_T(const HorizonSearch& s, double log_ratio, int k) noexcept {
  if (k <= 0) return s.T_min;
  if (k >= s.grid - 1) return s.T_max;
  return s.T_min * std::exp(log_ratio * k);
}

template <class Pred>
AsmpHorizon minimal_horizon(const HorizonSearch& s, Pred ok) noexcept {
  AsmpHorizon h;
  if (!search_ok(s)) {
    h.status = PlanStatus::kInvalidInput;
    h.message = "HorizonSearch: expected 0 < T_min < T_max, grid >= 2, tol > 0";
    return h;
  }
  const double lr = std::log(s.T_max / s.T_min) / (s.grid - 1);
  int evals = 0;
  auto counted = [&](double T) { ++evals; return static_cast<bool>(ok(T)); };
  for (int k = 0; k < s.grid; ++k) {
    const double T = grid_T(s, lr, k);
    if (!counted(T)) continue;
    h.status = PlanStatus::kOk;
    if (k == 0) {
      h.T = T;
      h.message = "T_min already feasible";
    } else {
      h.T = numerics::bisect(counted, grid_T(s, lr, k - 1), T, false, s.tol).flip;  // first feasible end
    }
    h.certificates = evals;
    return h;
  }
  h.status = PlanStatus::kInfeasible;
  h.message = "no horizon in [T_min, T_max] is feasible";
  h.certificates = evals;
  return h;
}

// ---- Pruned search (docs/asmp-horizon.md) ------------------------------------------------
// With s = tau / T in [0, 1], u = 1 / T and d = phi_PE - phi0, the quintic (25)/(27) is
//   phi_a(s; T)   = phi0 + d H_d(s) + phi_dot0 T H_v(s) + phi_ddot0 T^2 H_a(s),
//   phi_a''(s; u) = d u^2 H_d''(s) + phi_dot0 u H_v''(s) + phi_ddot0 H_a''(s),
// so at a fixed s the roll is a quadratic in T and the roll acceleration a quadratic in u.

inline double Hd(double s) noexcept { return s * s * s * (10 + s * (-15 + 6 * s)); }
inline double Hv(double s) noexcept { return s * (1 + s * s * (-6 + s * (8 - 3 * s))); }
inline double Ha(double s) noexcept { return 0.5 * s * s * (1 + s * (-3 + s * (3 - s))); }
inline double Hd2(double s) noexcept { return s * (60 + s * (-180 + 120 * s)); }
inline double Hv2(double s) noexcept { return s * (-36 + s * (96 - 60 * s)); }
inline double Ha2(double s) noexcept { return 1 + s * (-9 + s * (18 - 10 * s)); }

/// min and max of A x^2 + B x + C over [x0, x1] (x0 <= x1).
inline void quad_range(double A, double B, double C, double x0, double x1, double* lo, double* hi) noexcept {
  const double f0 = (A * x0 + B) * x0 + C, f1 = (A * x1 + B) * x1 + C;
  *lo = std::min(f0, f1);
  *hi = std::max(f0, f1);
  if (A != 0) {
    const double xv = -B / (2 * A);
    if (xv > x0 && xv < x1) {
      const double fv = (A * xv + B) * xv + C;
      *lo = std::min(*lo, fv);
      *hi = std::max(*hi, fv);
    }
  }
}

/// Closed-form bounds of lines 1-3 of (29) over T-intervals (T-independent parts precomputed).
struct CertificateBounds {
  double phi0 = 0, d = 0, v = 0, acc = 0;
  double Ix = 0, D = 0, lF = 0, l_arm = 1, k = 0, r0a = 0, phi_lim = -1;
  double ratio = 0;             // m g / (2 F_max): phi_lim = acos(ratio)
  double cos_ends_abs_max = 0;  // std::cos(ends_abs_max) (0 if ends_abs_max >= pi/2)
  double abs_min_ends = 0, cos_abs_min_ends = 1;  // min(|phi0|, |phi_PE|) and its std::cos
  double ends_abs_max = 0;      // max(|phi0|, |phi_PE|) <= max |phi_a|
  double ends_max = 0;          // max(phi0, phi_PE) <= max phi_a
  double tan_ends_max = 0;      // max(tan(min(ends_max, phi_lim)), 0)
  double r_lb = 0;              // <= bar r (Lemma 2) for any T
  double ur_coef = 0;           // |b| / k_r
  double mg_over_cos_absmin_ub = 0;  // >= m g / cos(min |phi_a|)
  double sample_s[3] = {0.25, 0.5, 0.75};  // = 6/24, 12/24, 18/24: samples of roll_extrema()
  double phi_c0[3] = {0, 0, 0}, phi_c1[3] = {0, 0, 0}, phi_c2[3] = {0, 0, 0};

  void init(const QuadFaultModel& q, const RollInitial& in, double phi_pe, double r0) noexcept {
    phi0 = in.phi;
    d = phi_pe - in.phi;
    v = in.phi_dot;
    acc = in.phi_ddot;
    Ix = q.Ix;
    D = q.Iz - q.Iy;
    lF = q.l * q.Fmax;
    l_arm = q.l;
    k = q.kr / q.Iz;
    r0a = q.b > 0 ? r0 : -r0;
    const double mg = q.m * q.g, babs = std::abs(q.b);
    ratio = mg / (2 * q.Fmax);
    phi_lim = (ratio >= 0 && ratio <= 1) ? std::acos(ratio) : -1.0;
    ends_abs_max = std::max(std::abs(phi0), std::abs(phi_pe));
    ends_max = std::max(phi0, phi_pe);
    tan_ends_max = ends_max > 0 && phi_lim > 0 ? std::tan(std::min(ends_max, phi_lim)) : 0.0;
    ur_coef = babs / q.kr;
    const double c_hi = ends_abs_max < 0.5 * kPi ? std::cos(ends_abs_max) : 0.0;
    cos_ends_abs_max = c_hi;
    r_lb = std::max(c_hi > 0 ? ur_coef * mg / c_hi : 0.0, std::abs(r0a));
    abs_min_ends = std::min(std::abs(phi0), std::abs(phi_pe));
    const double c_lo = std::cos(abs_min_ends);
    cos_abs_min_ends = c_lo;
    mg_over_cos_absmin_ub = c_lo > 0 ? mg / c_lo : std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const double sv = sample_s[i];
      phi_c0[i] = phi0 + d * Hd(sv);
      phi_c1[i] = v * Hv(sv);
      phi_c2[i] = acc * Ha(sv);
    }
  }

  /// phi_a''(s; u) as a quadratic in u: coefficients at s.
  void dd_coef(double s, double* A, double* B, double* C) const noexcept {
    *A = d * Hd2(s);
    *B = v * Hv2(s);
    *C = acc * Ha2(s);
  }
  double dd(double s, double u) const noexcept {
    double A, B, C;
    dd_coef(s, &A, &B, &C);
    return (A * u + B) * u + C;
  }

  /// From rest (v = acc = 0) and d > 0 only: excludes(T_min, T) as a scalar formula. There
  /// phi_a'' = d u^2 Hd''(s): its max d u^2 10/sqrt(3) and min -d u^2 10/sqrt(3) are at s
  /// independent of u, its sign change at s = 1/2 (so excludes() takes s* = 1/2 + 1e-3), phi_a
  /// stays in [phi0, phi_PE] (max phi_a = ends_max), and every interval bound over [T_a, T] is
  /// its value at T: line 2 with u_p = D r_lb^2 tan_ends_max + I_x d u^2 10/sqrt(3), line 3 with
  /// phi_a(s*) and the lower yaw rate at s* T. Violated lines decrease with T (u^2 terms shrink,
  /// exp(-k s* T) too), so the predicate is monotone: used only to ORDER the bound evaluations.
  /// tB = rest_tan_b() (T-independent).
  static constexpr double kRestS = 0.501;
  double rest_tan_b() const noexcept {
    const double phis = phi0 + d * Hd(kRestS);
    return phis > 0 ? std::tan(std::min(phis, phi_lim)) : 0.0;
  }
  bool rest_excludes(double T, double tB) const noexcept {
    const double slack = 1e-9, c = 5.773502691896258, u2 = 1 / (T * T);  // c = 10 / sqrt(3)
    const double up_lb = D * r_lb * r_lb * tan_ends_max + Ix * d * c * u2;
    if (up_lb > lF + slack * (std::abs(lF) + std::abs(up_lb))) return true;
    const double s_star = kRestS, ddmin_ub = -d * c * u2;
    double rl = 0;
    if (tB > 0) {
      const double Rub = ur_coef * (mg_over_cos_absmin_ub - 2 * up_lb / l_arm);
      rl = std::max(Rub + (r0a - Rub) * std::exp(-k * s_star * T), 0.0);
    }
    return D / Ix * rl * rl * tB + ddmin_ub < -slack * (1 + std::abs(ddmin_ub));
  }

  /// From rest, as rest_excludes(): an estimate of the horizon where rest_excludes() turns false,
  /// in [T_lo, T_hi] (T_hi if it never does), only the starting index of the bisection of the
  /// guess below (the guess itself is still decided by rest_excludes()). Without the slack terms:
  ///   line 2: u_p(T) = A0 + A1 / T^2 <= l F_max  <=>  T >= T2 = sqrt(A1 / (l F_max - A0)),
  ///           A0 = D r_lb^2 tan_ends_max, A1 = I_x d 10/sqrt(3) (closed form);
  ///   line 3: h(T) = (D / I_x) tB rl(T)^2 - d 10/sqrt(3) / T^2 >= 0, rl = max(R + (r0 - R) E, 0),
  ///           R(T) = R0 - R1 / T^2, E = exp(-k s* T) (R0, R1 from R_ub of rest_excludes): h
  ///           increases with T (as the predicate is monotone), root by safeguarded Newton.
  double rest_boundary(double T_lo, double T_hi, double tB) const noexcept {
    const double c = 5.773502691896258, A0 = D * r_lb * r_lb * tan_ends_max, A1 = Ix * d * c;
    const double den = lF - A0;
    if (!(den > 0) || !(tB > 0)) return T_hi;  // line 2, or line 3 with rl = 0, excludes every T
    const double T2 = std::sqrt(A1 / den);
    if (!(T2 < T_hi)) return T_hi;
    const double K = D / Ix * tB, ks = k * kRestS, dc = d * c;
    const double R0 = ur_coef * (mg_over_cos_absmin_ub - 2 * A0 / l_arm), R1 = 2 * ur_coef * A1 / l_arm;
    auto h = [&](double T, double* dh) {
      const double u2 = 1 / (T * T), R = R0 - R1 * u2, E = std::exp(-ks * T), rl = R + (r0a - R) * E;
      if (!(rl > 0)) {  // clamped: h = -d c / T^2
        *dh = 2 * dc * u2 / T;
        return -dc * u2;
      }
      const double dR = 2 * R1 * u2 / T, drl = dR * (1 - E) - ks * (r0a - R) * E;
      *dh = 2 * K * rl * drl + 2 * dc * u2 / T;
      return K * rl * rl - dc * u2;
    };
    double a = std::max(T_lo, T2), b = T_hi, dh = 0;
    const double ha = h(a, &dh);
    if (!(ha < 0)) return a;
    double x = a, hx = ha;
    for (int it = 0; it < 8; ++it) {
      double xn = dh > 0 ? x - hx / dh : 0.5 * (a + b);
      if (!(xn > a && xn < b)) xn = std::sqrt(a * b);
      const bool done = std::abs(xn - x) <= 1e-3 * x;
      x = xn;
      if (done) break;
      hx = h(x, &dh);
      if (hx < 0) a = x;
      else b = x;
    }
    return x;
  }

  /// True if NO T in [Ta, Tb] satisfies (29) as asmp_feasibility() evaluates it (a sufficient
  /// test: false means "not excluded"). Lines 1-3 only; docs/asmp-horizon.md derives each bound.
  /// *margin_ub: an upper bound of asmp_margin() over the interval, from the conditions bounded
  /// before the test stopped (+inf if none), used as the regula falsi value of an excluded point.
  bool excludes(double Ta, double Tb, double* margin_ub) const noexcept {
    const double slack = 1e-9;
    *margin_ub = std::numeric_limits<double>::infinity();
    // Line 1: max |phi_a| >= |phi0|, |phi_PE| and >= |phi_a| at the samples s = 1/4, 1/2, 3/4.
    if (!(phi_lim > 0) || ends_abs_max > phi_lim + slack) {
      *margin_ub = phi_lim - ends_abs_max;
      return true;
    }
    double phimax_lb = ends_max;
    for (int i = 0; i < 3; ++i) {
      double lo, hi;
      quad_range(phi_c2[i], phi_c1[i], phi_c0[i], Ta, Tb, &lo, &hi);
      const double abs_lb = lo > 0 ? lo : (hi < 0 ? -hi : 0.0);
      if (abs_lb > phi_lim + slack) {
        *margin_ub = phi_lim - abs_lb;
        return true;
      }
      phimax_lb = std::max(phimax_lb, lo);
    }
    // phi_a'' at the middle of the interval: a cubic in s, extrema at the roots of its derivative.
    const double ua = 1 / Tb, ub = 1 / Ta, um = 2 / (Ta + Tb);
    const double A = d * um * um, B = v * um;
    const double p1 = 60 * A - 36 * B - 9 * acc, p2 = -180 * A + 96 * B + 18 * acc, p3 = 120 * A - 60 * B - 10 * acc;
    double cand[4] = {0, 1, 0, 0}, roots[2];
    int nc = 2;
    const int nr = quadratic_roots(3 * p3, 2 * p2, p1, roots);
    for (int i = 0; i < nr; ++i)
      if (roots[i] > 0 && roots[i] < 1) cand[nc++] = roots[i];
    double s_max = 0, s_min = 1, v_max = -1e300, v_min = 1e300;
    for (int i = 0; i < nc; ++i) {
      const double sc = cand[i], val = acc + sc * (p1 + sc * (p2 + sc * p3));
      if (val > v_max) { v_max = val; s_max = cand[i]; }
      if (val < v_min) { v_min = val; s_min = cand[i]; }
    }
    double Aq, Bq, Cq, lo, hi;
    // max phi_a'' >= phi_a''(0) = phi_ddot0 and >= inf over u of phi_a''(s_max; u).
    dd_coef(s_max, &Aq, &Bq, &Cq);
    quad_range(Aq, Bq, Cq, ua, ub, &lo, &hi);
    const double ddmax_lb = std::max(acc, lo);
    // min phi_a'' <= phi_a''(1) = 0 and <= sup over u of phi_a''(s_min; u).
    dd_coef(s_min, &Aq, &Bq, &Cq);
    quad_range(Aq, Bq, Cq, ua, ub, &lo, &hi);
    const double ddmin_ub = std::min(0.0, hi);
    // Line 2: bar u_p = D bar r^2 max(tan max phi_a, 0) + I_x max phi_a'' <= l F_max.
    const double tmax_lb = phimax_lb <= ends_max ? tan_ends_max
                           : (phimax_lb > 0 ? std::tan(std::min(phimax_lb, phi_lim)) : 0.0);
    const double up_lb = D >= 0 ? D * r_lb * r_lb * tmax_lb + Ix * ddmax_lb
                                : -std::numeric_limits<double>::infinity();
    *margin_ub = (lF - up_lb) / Ix;
    if (up_lb > lF + slack * (std::abs(lF) + std::abs(up_lb))) return true;
    if (!(D >= 0)) return false;
    // Line 3: find s* whose phi_a''(s*; u) < 0 for every u of the interval, so t_c2 <= s* T
    // (phi_a'' turned negative before s*): then min phi_a on [t_c2, T] <= phi_a(s*) and the
    // clamped lower yaw rate min(r_low(t_c2), r_low(T)) <= r_low(s* T). s* = 1 always works
    // (phi_a(T) = phi_PE, r_low(T)).
    const double neg = -1e-9 * (std::abs(A) * 60 + std::abs(B) * 36 + std::abs(acc) * 9 + 1e-300);
    double s_star = 1;
    if (v_min < 0) {
      // first sign change of phi_a''(.; u_m) before s_min: bisection between a non-negative point and s_min
      double sa = -1;
      if (acc >= 0) sa = 0;
      if (s_max < s_min && v_max >= 0) sa = std::max(sa, s_max);
      double try_s[3] = {s_min, 0.5 * (s_min + 1), 1};
      if (sa >= 0) {
        double a0 = sa, b0 = s_min;
        // phi_a''(s; u_m) = acc + p1 s + p2 s^2 + p3 s^3: 3 bisection steps, then Newton in the bracket
        for (int it = 0; it < 3; ++it) {
          const double m = 0.5 * (a0 + b0);
          if (acc + m * (p1 + m * (p2 + m * p3)) >= 0) a0 = m; else b0 = m;
        }
        double x = b0;
        for (int it = 0; it < 3; ++it) {
          const double f = acc + x * (p1 + x * (p2 + x * p3)), df = p1 + x * (2 * p2 + x * 3 * p3);
          x = std::clamp(df != 0 ? x - f / df : x, a0, b0);
        }
        try_s[0] = std::min(s_min, x + 1e-3);
        try_s[1] = std::min(s_min, x + 0.05);
        try_s[2] = s_min;
      } else {
        try_s[0] = 0;  // phi_a''(0) = phi_ddot0 < 0: t_c2 = 0
        try_s[1] = s_min;
        try_s[2] = 1;
      }
      for (double sc : try_s) {
        dd_coef(sc, &Aq, &Bq, &Cq);
        quad_range(Aq, Bq, Cq, ua, ub, &lo, &hi);
        if (hi < neg) { s_star = sc; break; }
      }
    }
    double phis_hi;
    quad_range(acc * Ha(s_star), v * Hv(s_star), phi0 + d * Hd(s_star), Ta, Tb, &lo, &phis_hi);
    const double tB = phis_hi > 0 ? std::tan(std::min(phis_hi, phi_lim)) : 0.0;
    double rl_ub = 0;
    if (tB > 0) {
      // underline r(t) = R + (r0 - R) exp(-k t) grows with R = underline u_r / k_r <= R_ub.
      const double Rub = ur_coef * (mg_over_cos_absmin_ub - 2 * up_lb / l_arm);
      // linear in E = exp(-k s* T): the largest E (at Ta) if r0 >= R_ub, else the smallest (at Tb)
      const double E = std::exp(-k * s_star * (r0a >= Rub ? Ta : Tb));
      rl_ub = std::max(Rub + (r0a - Rub) * E, 0.0);
    }
    const double line3_ub = D / Ix * rl_ub * rl_ub * tB + ddmin_ub;
    *margin_ub = std::min(*margin_ub, line3_ub);
    return line3_ub < -slack * (1 + std::abs(ddmin_ub));
  }
};

}  // namespace

AsmpHorizon minimal_certified_horizon_dense(const QuadFaultModel& q, double t0, const RollInitial& init,
                                            double phi_pe, double r0, const HorizonSearch& s) noexcept {
  AsmpFeasibility last;
  AsmpHorizon h = minimal_horizon(s, [&](double T) {
    last = asmp_feasibility(q, make_asmp(t0, T, init, phi_pe), r0);
    return static_cast<bool>(last);
  });
  if (h) h.feasibility = asmp_feasibility(q, make_asmp(t0, h.T, init, phi_pe), r0);
  return h;
}

AsmpHorizon minimal_certified_horizon(const QuadFaultModel& q, double t0, const RollInitial& init,
                                      double phi_pe, double r0, const HorizonSearch& s) noexcept {
  if (s.method == HorizonMethod::kDenseGrid) return minimal_certified_horizon_dense(q, t0, init, phi_pe, r0, s);
  AsmpHorizon h;
  if (!search_ok(s)) {
    h.status = PlanStatus::kInvalidInput;
    h.message = "HorizonSearch: expected 0 < T_min < T_max, grid >= 2, tol > 0";
    return h;
  }
  // Inputs the certificate refuses (kInvalidInput at every T): the dense search's answer.
  if (!std::isfinite(init.phi) || !std::isfinite(init.phi_dot) || !std::isfinite(init.phi_ddot) ||
      !std::isfinite(phi_pe) || !std::isfinite(r0) || !(q.kr > 0) || !(q.Iz > 0) || !(q.Ix > 0) ||
      !(q.l > 0) || q.b == 0 || !(q.Fmax > 0) || !std::isfinite(q.m * q.g))
    return minimal_certified_horizon_dense(q, t0, init, phi_pe, r0, s);
  CertificateBounds cb;
  cb.init(q, init, phi_pe, r0);
  const double lr = std::log(s.T_max / s.T_min) / (s.grid - 1);
  // Grid points by index, memoised: the search revisits a few indices (the guess and its
  // neighbour, the first index past an excluded range, the final bracket). Bit-identical.
  int memo_k[8];
  double memo_T[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int& k : memo_k) k = std::numeric_limits<int>::min();
  auto T_at = [&](int k) {
    const int slot = k & 7;
    if (memo_k[slot] != k) {
      memo_k[slot] = k;
      memo_T[slot] = grid_T(s, lr, k);
    }
    return memo_T[slot];
  };
  CertificateMemo memo;
  // The certificate's elementary functions of the end values, already evaluated by cb.init (the
  // same std function of the same argument: bit-identical). From rest max |phi_a| and min |phi_a|
  // are the end values at every T, so the certificates need none of these again.
  memo.seed(0, cb.ratio, cb.phi_lim, cb.ratio >= 0 && cb.ratio <= 1);
  memo.seed(1, cb.ends_abs_max, cb.cos_ends_abs_max, cb.ends_abs_max < 0.5 * kPi);
  memo.seed(3, cb.abs_min_ends, cb.cos_abs_min_ends, true);
  memo.seed(2, cb.ends_max, cb.tan_ends_max, cb.ends_max > 0 && cb.phi_lim > 0 && cb.ends_max <= cb.phi_lim);
  auto cert = [&](double T, AsmpFeasibility* f) {
    ++h.certificates;
    *f = certify(q, make_asmp(t0, T, init, phi_pe), r0, memo);
    return static_cast<bool>(*f);
  };
  // Scan of the grid in increasing index: from the first unresolved index i, a binary search
  // finds a j with [T_i, T_j] excluded by the bounds (every index i..j is uncertified), then the
  // next index is tested alone (point bound, else the certificate). The first certified index is
  // the smallest certified grid index: an index is skipped only inside an excluded range.
  const int N = s.grid;
  int i = 0, found = -1, last_leaf = -1;
  double g_last = 0, ub = 0;
  AsmpFeasibility f_found, f_tmp;
  auto excl = [&](double Tlo, double Thi) {
    ++h.bounds;
    return cb.excludes(Tlo, Thi, &ub);
  };
  // point_next: test index i alone first (after a certificate failure); after a range search the
  // index just past the excluded range goes straight to the certificate (the range bound up to it
  // failed, so its point bound would almost always fail too).
  bool range_next = true, point_next = false;
  // From rest (phi_dot0 = phi_ddot0 = 0, phi_PE > phi0) the first range search starts from a
  // guess: the largest grid index j with rest_excludes(T_j), by bisection over the indices of
  // that scalar (monotone) formula of the bounds. The guess only ORDERS the bound evaluations
  // (excludes(T_0, T_guess), then excludes(T_0, T_guess+1)); every skipped index is still inside
  // a range that excludes() itself excluded, so the first certified index is unchanged
  // (docs/asmp-horizon.md).
  const bool from_rest = init.phi_dot == 0 && init.phi_ddot == 0;
  int guess = -1;
  const double rest_tb = from_rest && cb.d > 0 ? cb.rest_tan_b() : 0.0;
  if (from_rest && cb.d > 0 && cb.D >= 0 && cb.phi_lim > 0 && cb.ends_abs_max <= cb.phi_lim &&
      cb.rest_excludes(s.T_min, rest_tb)) {
    int lo = 0, hi = N;  // rest_excludes(T_lo) holds; hi: first index known not to (N: none yet)
    if (cb.rest_excludes(s.T_max, rest_tb)) {
      lo = N - 1;
    } else {
      hi = N - 1;
      // Narrow the bracket [lo, hi] at the index of the estimated boundary and its neighbour
      // (two evaluations when the estimate is right, instead of a bisection over all indices;
      // the predicate is monotone, so the bisection below ends at the same index either way).
      const double Tb = cb.rest_boundary(s.T_min, s.T_max, rest_tb);
      double jd = std::floor(std::log(Tb / s.T_min) / lr);
      if (!(jd >= 1)) jd = 1;  // also NaN: no conversion of a non-finite value
      if (!(jd <= N - 2)) jd = N - 2;
      const int j = static_cast<int>(jd);
      if (cb.rest_excludes(T_at(j), rest_tb)) {
        lo = j;
        if (j + 1 < hi) {
          if (cb.rest_excludes(T_at(j + 1), rest_tb)) lo = j + 1;
          else hi = j + 1;
        }
      } else {
        hi = j;
        if (j - 1 > lo) {
          if (cb.rest_excludes(T_at(j - 1), rest_tb)) lo = j - 1;
          else hi = j - 1;
        }
      }
    }
    while (hi - lo > 1) {
      const int m = lo + (hi - lo) / 2;
      if (cb.rest_excludes(T_at(m), rest_tb)) lo = m;
      else hi = m;
    }
    guess = std::min(lo, N - 2);
  }
  while (i < N) {
    const double Ti = T_at(i);
    if (!range_next) {
      if (point_next && excl(Ti, Ti)) {
        last_leaf = i;
        g_last = ub;  // >= asmp_margin there, < 0
      } else {
        if (cert(Ti, &f_tmp)) {
          found = i;
          f_found = f_tmp;
          break;
        }
        last_leaf = i;
        g_last = asmp_margin(q, f_tmp);
        ++i;
        point_next = true;
        continue;
      }
    }
    // Largest excluded [i, j]: good = last index known excluded from i (i - 1: none yet).
    int good = range_next ? i - 1 : i, bad = N;
    double ub_good = g_last;
    bool searched = false;
    if (guess >= i && range_next) {
      // [T_i, T_guess] excluded and [T_i, T_guess+1] not: done with two bounds.
      if (excl(Ti, T_at(guess))) {
        good = guess;
        ub_good = ub;
        if (!excl(Ti, T_at(guess + 1))) {
          bad = guess + 1;
          searched = true;
        } else {
          good = guess + 1;
          ub_good = ub;
        }
      } else {
        bad = guess;
        searched = bad - good <= 1;
      }
      guess = -1;
    }
    if (!searched) {
      if (bad == N) {
        if (excl(Ti, s.T_max)) {
          good = N - 1;
          ub_good = ub;
        } else {
          bad = N - 1;
        }
      }
      while (bad - good > 1) {
        const int m = good + (bad - good) / 2;
        if (excl(Ti, T_at(m))) {
          good = m;
          ub_good = ub;
        } else {
          bad = m;
        }
      }
    }
    if (good >= i) {
      // excluded as part of a range: the range's bound of the margin also bounds it at `good`
      last_leaf = good;
      g_last = ub_good;
    }
    i = good + 1;
    range_next = false;
    point_next = false;
  }
  if (found < 0) {
    h.status = PlanStatus::kInfeasible;
    h.message = "no horizon in [T_min, T_max] is feasible";
    return h;
  }
  h.status = PlanStatus::kOk;
  double b = T_at(found);
  if (found == 0) {
    h.T = b;
    h.message = "T_min already feasible";
    h.feasibility = f_found;
    return h;
  }
  // Bracket [T_(k-1) uncertified, T_k certified], closed to tol by Illinois regula falsi on the
  // margin (bisection step when one end is kept twice in a row).
  double a = T_at(found - 1);
  double fa;
  if (last_leaf == found - 1) {
    fa = g_last;  // certificate margin, or the bound of it when the point was excluded
  } else {
    ++h.bounds;
    if (cb.excludes(a, a, &ub)) {
      fa = ub;
    } else {
      (void)cert(a, &f_tmp);
      fa = asmp_margin(q, f_tmp);
    }
  }
  double fb = asmp_margin(q, f_found);
  fa = std::min(fa, -std::numeric_limits<double>::min());
  int side = 0, same = 0;
  for (int it = 0; it < 200 && b - a > s.tol; ++it) {
    const bool bisection = same >= 2;
    double x = bisection ? 0.5 * (a + b) : (a * fb - b * fa) / (fb - fa);
    const double hgap = 0.5 * s.tol;
    if (!(x > a + hgap)) x = a + hgap;
    if (!(x < b - hgap)) x = b - hgap;
    const bool ok = cert(x, &f_tmp);
    const double g = asmp_margin(q, f_tmp);
    if (ok) {
      b = x;
      fb = g;
      f_found = f_tmp;
      if (side == 1) { fa *= 0.5; ++same; } else { same = 0; }
      side = 1;
    } else {
      a = x;
      fa = std::min(g, -std::numeric_limits<double>::min());
      if (side == -1) { fb *= 0.5; ++same; } else { same = 0; }
      side = -1;
    }
    if (bisection) same = 0;  // after a bisection step, regula falsi again
  }
  h.T = b;
  h.feasibility = f_found;
  return h;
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
