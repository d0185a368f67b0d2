// ASMP (eqs. (25)-(29)) and PSMP (eqs. (30)-(35)) of Nam et al.; docs/papers.md Q5-Q10.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "ftmr/planner/asmp.hpp"
#include "ftmr/planner/psmp.hpp"
#include "test_fixtures.hpp"

using namespace ftmr;

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST_CASE("ASMP quintic meets the boundary conditions (26) with initial rate and acceleration",
          "[planner][asmp]") {
  // Source: eq. (26)/(27) and docs/papers.md Q5 (full quintic).
  const RollInitial in{0.3, -0.7, 2.5};
  const double T = 1.3, t0 = 2.0, pe = 40 * kDeg;
  const AsmpTrajectory tr = make_asmp(t0, T, in, pe);
  double p, dp, ddp;
  tr.eval(t0, &p, &dp, &ddp);
  CHECK(std::abs(p - in.phi) < 1e-12);
  CHECK(std::abs(dp - in.phi_dot) < 1e-12);
  CHECK(std::abs(ddp - in.phi_ddot) < 1e-12);
  // At t0 + T via the polynomial itself (just before the hold takes over).
  const double s = T;
  const auto& a = tr.a;
  const double pT = a[0] + a[1] * s + a[2] * s * s + a[3] * s * s * s + a[4] * s * s * s * s + a[5] * std::pow(s, 5);
  const double dT = a[1] + 2 * a[2] * s + 3 * a[3] * s * s + 4 * a[4] * s * s * s + 5 * a[5] * std::pow(s, 4);
  const double ddT = 2 * a[2] + 6 * a[3] * s + 12 * a[4] * s * s + 20 * a[5] * s * s * s;
  CHECK(std::abs(pT - pe) < 1e-12);
  CHECK(std::abs(dT) < 1e-12);
  CHECK(std::abs(ddT) < 1e-12);
  tr.eval(t0 + T + 1, &p, &dp, &ddp);
  CHECK(p == pe);
  CHECK(dp == 0);
  CHECK(ddp == 0);
}

TEST_CASE("ASMP derivatives match central finite differences", "[planner][asmp]") {
  const AsmpTrajectory tr = make_asmp(0.0, 1.1, RollInitial{-0.2, 0.4, -1.0}, 0.6);
  const double h = 1e-5;
  for (double t : {0.1, 0.37, 0.55, 0.9, 1.05}) {
    double p0, d0, dd0, pm, dm, ddm, pp, dpp, ddpp;
    tr.eval(t, &p0, &d0, &dd0);
    tr.eval(t - h, &pm, &dm, &ddm);
    tr.eval(t + h, &pp, &dpp, &ddpp);
    CHECK(d0 == Approx((pp - pm) / (2 * h)).margin(1e-8));
    CHECK(dd0 == Approx((dpp - dm) / (2 * h)).margin(1e-7));
  }
}

TEST_CASE("Critical times: rest-to-rest closed form and dense search for nonzero rates", "[planner][asmp]") {
  // Appendix E: rest-to-rest t_c = (3 - sqrt 3) T/6, T/2, (3 + sqrt 3) T/6.
  const double T = 1.7;
  const CriticalTimes c = critical_times(make_asmp(0, T, RollInitial{0.1, 0, 0}, 0.7));
  CHECK(c.tc1 == Approx((3 - std::sqrt(3.0)) * T / 6).epsilon(1e-12));
  CHECK(c.tc2 == Approx(T / 2).epsilon(1e-12));
  CHECK(c.tc3 == Approx((3 + std::sqrt(3.0)) * T / 6).epsilon(1e-12));
  // Nonzero initial rate/acceleration (docs/papers.md Q6): compare with a dense numerical search.
  for (const RollInitial in : {RollInitial{0.2, 1.5, 0}, RollInitial{0.0, -0.8, 4.0}, RollInitial{0.5, 0.3, -3.0}}) {
    const AsmpTrajectory tr = make_asmp(0, T, in, 0.7);
    const CriticalTimes ct = critical_times(tr);
    double best_max = -1e9, best_min = 1e9, tmax = 0, tmin = 0, first_neg = T;
    bool seen_neg = false;
    const int N = 200000;
    for (int k = 0; k <= N; ++k) {
      const double t = T * k / N;
      double p, d, dd;
      tr.eval(t, &p, &d, &dd);
      if (dd > best_max) { best_max = dd; tmax = t; }
      if (dd < best_min) { best_min = dd; tmin = t; }
      if (!seen_neg && dd < 0) { seen_neg = true; first_neg = t; }
    }
    INFO("phi0 " << in.phi << " dphi0 " << in.phi_dot << " ddphi0 " << in.phi_ddot);
    CHECK(ct.tc1 == Approx(tmax).margin(2e-3));
    CHECK(ct.tc3 == Approx(tmin).margin(2e-3));
    CHECK(ct.ddphi_max == Approx(best_max).epsilon(1e-8));
    CHECK(ct.ddphi_min == Approx(best_min).epsilon(1e-8));
    CHECK(ct.tc2 == Approx(first_neg).margin(1e-4));
    // The rest-to-rest formula would be wrong here:
    CHECK(std::abs(ct.tc1 - (3 - std::sqrt(3.0)) * T / 6) + std::abs(ct.tc3 - (3 + std::sqrt(3.0)) * T / 6) > 1e-3);
  }
}

TEST_CASE("Eq. (29) certificate: minimal horizon, conservatism vs inverse dynamics", "[planner][asmp]") {
  const QuadFaultModel q = test::table1_model();
  const RollInitial in{0, 0, 0};
  const AsmpHorizon hc = minimal_certified_horizon(q, 0, in, 40 * kDeg, 0.0);
  REQUIRE(hc);
  // Certified just above T^A, not just below (independent re-evaluation of the certificate).
  CHECK(asmp_feasibility(q, make_asmp(0, hc.T + 1e-3, in, 40 * kDeg), 0.0));
  CHECK_FALSE(asmp_feasibility(q, make_asmp(0, hc.T - 2e-3, in, 40 * kDeg), 0.0));
  // docs/papers.md Q7: the reference's own inverse dynamics (NDI, zero error) stays in U for a shorter T.
  const AsmpHorizon hn = minimal_inverse_dynamics_horizon(q, 0, in, 40 * kDeg, 0.0);
  REQUIRE(hn);
  const double ratio = hc.T / hn.T;
  WARN("phi 0 -> 40 deg from rest: certified T^A = " << hc.T << " s, inverse dynamics leaves U below "
                                                      << hn.T << " s, ratio " << ratio);
  CHECK(ratio > 1.2);  // docs/papers.md Q7: (29) conservative by ~1.5-3
  CHECK(ratio < 3.5);
  // The certificate is sufficient: certified horizons keep the inverse dynamics within U.
  for (double T : {hc.T, 1.2 * hc.T, 2 * hc.T}) CHECK(asmp_inverse_dynamics(q, make_asmp(0, T, in, 40 * kDeg), 0).within_limits);
  // Roll-down from rest with r = 0 needs u_p < 0 at once: never certified (status, not NaN).
  const AsmpHorizon down = minimal_certified_horizon(q, 0, RollInitial{40 * kDeg, 0, 0}, 20 * kDeg, 0.0);
  CHECK(down.status == PlanStatus::kInfeasible);
  // Line 1 (eq. (29)): phi_PE = 62 deg > acos(1/2) = 60 deg is rejected for any T.
  CHECK(minimal_certified_horizon(q, 0, in, 62 * kDeg, 0.0).status == PlanStatus::kInfeasible);
}

namespace {

/// Eq. (29) exactly as printed, with Lemma 2 as printed (r from 0 at t0) and the rest-to-rest
/// critical times of (E.3): t_c1 = (3 - sqrt 3) T / 6, t_c2 = T / 2, t_c3 = (3 + sqrt 3) T / 6.
/// An independent implementation of the literal reading (docs/papers.md Q15), not ftmr's version.
bool printed_eq29(const QuadFaultModel& q, const AsmpTrajectory& tr) {
  auto asmp_phi = [](const AsmpTrajectory& a, double t) {
    double p = 0, pd = 0, pdd = 0;
    a.eval(a.t0 + t, &p, &pd, &pdd);
    return p;
  };
  auto asmp_ddphi = [](const AsmpTrajectory& a, double t) {
    double p = 0, pd = 0, pdd = 0;
    a.eval(a.t0 + t, &p, &pd, &pdd);
    return pdd;
  };
  const double T = tr.T, mg = q.m * q.g, D = q.Iz - q.Iy;
  double amax = 0, amin = 1e9, pmax = -1e9;
  for (int k = 0; k <= 2000; ++k) {
    const double p = asmp_phi(tr, T * k / 2000);
    amax = std::max(amax, std::abs(p));
    amin = std::min(amin, std::abs(p));
    pmax = std::max(pmax, p);
  }
  const double tc1 = (3 - std::sqrt(3.0)) * T / 6, tc2 = T / 2, tc3 = (3 + std::sqrt(3.0)) * T / 6;
  const double ur_max = q.b * mg / std::cos(amax);
  const double up_max = q.Ix * (D / q.Ix * std::pow(ur_max / q.kr, 2) * std::tan(pmax) + asmp_ddphi(tr, tc1));
  const double ur_min = q.b * (mg / std::cos(amin) - 2 / q.l * up_max);
  const double r_low = ur_min / q.kr * (1 - std::exp(-q.kr / q.Iz * tc2));
  const bool line1 = 0 <= tr.phi_pe && tr.phi_pe <= std::acos(mg / (2 * q.Fmax));
  const bool line2 = q.Ix * (D / q.Ix * std::pow(ur_max / q.kr, 2) * std::tan(tr.phi_pe) + asmp_ddphi(tr, tc1)) <=
                     q.l * q.Fmax;
  const bool line3 = 0 <= D / q.Ix * r_low * r_low * std::tan(asmp_phi(tr, tc2)) + asmp_ddphi(tr, tc3);
  return line1 && line2 && line3;
}

}  // namespace

TEST_CASE("Eq. (29) read literally certifies a roll-down from rest that needs negative thrust, ftmr's does not",
          "[planner][asmp]") {
  // docs/papers.md Q15. From phi0 = 60 deg at rest to phi_PE = 40 deg the roll acceleration is
  // negative from t0 on, so the printed t_c1 / t_c3 pick the wrong extrema: line 2 sees the minimum
  // of phi'' (< 0) and line 3 its maximum (> 0), and every horizon passes. With r = 0 at t0 a
  // negative phi'' needs u_p = I_x phi'' < 0, i.e. F_2 < 0. Independent figure (a Python Euler
  // integration of the same inverse dynamics at dt = 1e-5 s): min F_2 = -39.12 N at t = 0.011 s for
  // T = 0.05 s.
  const QuadFaultModel q = test::table1_model();
  const RollInitial in{60 * kDeg, 0, 0};
  for (double T : {0.05, 0.2, 1.0, 3.0, 9.95}) {
    const AsmpTrajectory tr = make_asmp(0, T, in, 40 * kDeg);
    INFO("T = " << T << " s");
    CHECK(printed_eq29(q, tr));                    // the literal reading certifies it
    CHECK_FALSE(asmp_feasibility(q, tr, 0.0));     // ftmr's sound version refuses it
    CHECK_FALSE(asmp_inverse_dynamics(q, tr, 0.0).within_limits);  // and the thrusts leave U
  }
  const InverseDynamicsCheck short_T = asmp_inverse_dynamics(q, make_asmp(0, 0.05, in, 40 * kDeg), 0.0);
  CHECK(short_T.max_excess == Approx(39.12).margin(1.0));  // F_2 down to about -39 N (dt 1e-3 s here)
  CHECK(minimal_certified_horizon(q, 0, in, 40 * kDeg, 0.0).status == PlanStatus::kInfeasible);
  // On the usual side (phi0 = 0 <= phi_PE) both readings certify the minimal horizon's quintic.
  const AsmpHorizon up = minimal_certified_horizon(q, 0, RollInitial{0, 0, 0}, 40 * kDeg, 0.0);
  REQUIRE(up);
  CHECK(printed_eq29(q, make_asmp(0, up.T, RollInitial{0, 0, 0}, 40 * kDeg)));
}

TEST_CASE("Lemma 2 yaw-rate bounds: negative lower bound clamped, not squared", "[planner][asmp]") {
  const QuadFaultModel q = test::table1_model();
  // Short horizon: bar u_p large -> underline u_r < 0 (hand check: phi''max = 5.77 * 0.698 / T^2
  // = 179 rad/s^2 at T = 0.15 s, so 2/l * I_x phi''max = 17 N > m g).
  const AsmpFeasibility f = asmp_feasibility(q, make_asmp(0, 0.15, RollInitial{0, 0, 0}, 40 * kDeg), 0.0);
  REQUIRE(f.u_r_min < 0);
  CHECK(f.r_low_tc2 == 0.0);
  CHECK(f.status == PlanStatus::kInfeasible);
  // With r_low clamped at 0 line 3 reduces to phi''(t_c3) (hand derivation).
  CHECK(f.line3 == Approx(f.tc.ddphi_min).epsilon(1e-12));
}

TEST_CASE("PSMP reference, eq. (34) parameters, bound (35) and mean speed (F.7)", "[planner][psmp]") {
  const QuadFaultModel q = test::table1_model();
  const PeriodicEquilibrium pe = periodic_equilibrium(q, 40 * kDeg);
  REQUIRE(pe);
  const double x = 1, y = 2, psi = 0.3, xd = 26, yd = -8, t0 = 5;
  const PsmpPlan p = design_psmp(q, pe, t0, x, y, psi, xd, yd, t0, 0.0, 0.8);
  REQUIRE(p);
  // atan2 heading (docs/papers.md Q8): (25, -10) direction is in the 4th quadrant.
  CHECK(p.heading == Approx(std::atan2(-10.0, 25.0)).epsilon(1e-14));
  // psi(t_p) = psi + psi_dot_PE (t_p - t0) = heading + pi/2 (mod 2 pi), t0 <= t_p < t0 + T_PE.
  const double psi_tp = psi + pe.psi_dot * (p.t_p - t0);
  CHECK(std::remainder(psi_tp - p.heading - M_PI / 2, 2 * M_PI) == Approx(0).margin(1e-12));
  CHECK(p.t_p >= t0);
  CHECK(p.t_p < t0 + pe.period);
  // omega_p = psi_dot_PSMP evaluated at phi_PSMP = phi_PE - a via eqs. (20), (21).
  CHECK(p.omega == Approx(pe_yaw_rate(q, pe.phi - p.a) / std::cos(pe.phi - p.a)).epsilon(1e-14));
  // (35) corrected (docs/papers.md Q10), by hand from (G.4) line 1 and (G.5):
  const double D = q.Iz - q.Iy, ph = p.phi_psmp, r = p.r_psmp, w2 = q.Ix * p.psi_dot_psmp * p.psi_dot_psmp;
  const double b1 = D * r * r * std::tan(ph), b2 = 2 * D * r * r / (std::cos(ph) * std::cos(ph));
  CHECK(p.a_max == Approx(std::min((q.l * q.Fmax - b1) / w2, b1 / (b2 + w2))).epsilon(1e-13));
  CHECK(p.a == Approx(0.8 * p.a_max).epsilon(1e-3));  // fixed point of a <-> psi_dot_PSMP
  WARN("PSMP at 40 deg: a_max = " << p.a_max / kDeg << " deg (corrected (35)), printed (35) gives "
                                  << p.a_max_printed / kDeg << " deg; mean speed " << p.mean_speed << " m/s");
  CHECK(p.a_max / kDeg > 0.5);  // docs/papers.md Q10: "a few degrees" for Table 1
  CHECK(p.a_max / kDeg < 10);
  // (F.7) by hand.
  CHECK(p.mean_speed == Approx(q.m * q.g * p.a / (2 * q.kt * std::pow(std::cos(pe.phi), 2))).epsilon(1e-14));
  // (34) with a leg duration: a = 2 k_t cos^2 d / (m g T) when below the bound.
  const PsmpPlan p2 = design_psmp(q, pe, t0, x, y, psi, xd, yd, t0, 200.0, 0.8);
  REQUIRE(p2);
  CHECK(p2.a == Approx(2 * q.kt * std::pow(std::cos(pe.phi), 2) * std::hypot(25.0, 10.0) / (q.m * q.g * 200)).epsilon(1e-14));
  // Reference: continuity at t_p, finite-difference derivatives, Definition 2 mean (docs/papers.md Q9).
  AttitudeReference before = p.reference(p.t_p - 1e-9, 0), at = p.reference(p.t_p, 0);
  CHECK(before.phi == Approx(at.phi).margin(1e-12));
  CHECK(at.phi_dot == Approx(0).margin(1e-12));
  const double h = 1e-5;
  for (double dt : {0.1, 0.4, 0.77}) {
    const double t = p.t_p + dt;
    const AttitudeReference a0 = p.reference(t, 0), am = p.reference(t - h, 0), ap = p.reference(t + h, 0);
    CHECK(a0.phi_dot == Approx((ap.phi - am.phi) / (2 * h)).margin(1e-8));
    CHECK(a0.phi_ddot == Approx((ap.phi_dot - am.phi_dot) / (2 * h)).margin(1e-7));
  }
  const double Tp = 2 * M_PI / std::abs(p.omega);
  double mean = 0;
  const int N = 100000;
  for (int k = 0; k < N; ++k) mean += p.reference(p.t_p + (k + 0.5) * Tp / N, 0).phi / N;
  CHECK(mean == Approx(pe.phi - p.a).epsilon(1e-9));  // (1/T) integral = phi_PE - a
}

TEST_CASE("design_psmp's amplitude is the 8-step fixed-point iteration, bit for bit, with or without the planner constant (seeded property)", "[planner][psmp]") {
  // Source: the definition written out independently of psmp.cpp with the public functions
  // (eq. (34) a_req, bound (35) psmp_amplitude_bound at phi_PE - a, r_PE by pe_yaw_rate, psi_dot
  // = r / cos): a_0 = min(a_req, phi_PE / 2), a_(i+1) = min(a_req, frac a_max(phi_PE - a_i)),
  // 8 steps, then the plan's means at phi_PE - a_8. design_psmp evaluates tan and cos once per
  // step and stops at an exact fixed point; both must give the same bits. Seeded draws cover the
  // a_req-bound case (short or long legs, small caps: a fixed point after one step) and the
  // bound-(35) case (no fixed point within 8 steps).
  const QuadFaultModel base = test::table1_model();
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> U(0, 1);
  int checked = 0, capped = 0, free_usable = 0;
  for (int c = 0; c < 3000; ++c) {
    QuadFaultModel q = base;
    q.Fmax = base.Fmax * (0.7 + 0.6 * U(rng));
    const PeriodicEquilibrium pe = periodic_equilibrium(q, (10 + 60 * U(rng)) * kDeg);
    const double x = -20 + 40 * U(rng), y = -20 + 40 * U(rng), xd = -50 + 100 * U(rng), yd = -50 + 100 * U(rng);
    const double duration = U(rng) < 0.2 ? 0.0 : 0.5 + 60 * U(rng), frac = 0.2 + 0.8 * U(rng);
    const double cap = U(rng) < 0.3 ? (0.1 + 5 * U(rng)) * kDeg : 1.0;
    const PsmpPlan p = design_psmp(q, pe, 0, x, y, 0.3, xd, yd, 1.0, duration, frac, cap);
    if (!pe) {
      CHECK_FALSE(p);
      continue;
    }
    // With the planner's constant (psmp_free_amplitude of this q, PE and fraction) the plan is
    // the same, bit for bit, whether or not the leg's a_req lets it skip the passes.
    const PsmpFreeAmplitude fa = psmp_free_amplitude(q, pe, frac);
    const PsmpPlan pf = design_psmp(q, pe, 0, x, y, 0.3, xd, yd, 1.0, duration, frac, cap, 0.0, 1.0, &fa);
    CHECK(pf.status == p.status);
    CHECK(pf.a == p.a);
    CHECK(pf.a_max == p.a_max);
    CHECK(pf.a_max_printed == p.a_max_printed);
    CHECK(pf.phi_psmp == p.phi_psmp);
    CHECK(pf.r_psmp == p.r_psmp);
    CHECK(pf.psi_dot_psmp == p.psi_dot_psmp);
    CHECK(pf.omega == p.omega);
    CHECK(pf.mean_speed == p.mean_speed);
    CHECK(pf.t_p == p.t_p);
    const double cpe = std::cos(pe.phi);
    double a_req = duration > 0 ? 2 * q.kt * cpe * cpe * std::hypot(xd - x, yd - y) / (q.m * q.g * duration)
                                : std::numeric_limits<double>::infinity();
    a_req = std::min(a_req, cap);
    if (fa.valid && a_req >= fa.a_used_max) ++free_usable;  // pf came from the shortcut
    double a = std::min(a_req, 0.5 * pe.phi), a_max = 0, phi = 0, r = 0, w = 0;
    for (int it = 0; it < 8; ++it) {
      phi = pe.phi - a;
      r = pe_yaw_rate(q, phi);
      w = r / std::cos(phi);
      a_max = psmp_amplitude_bound(q, phi, r, w, false);
      a = std::min(a_req, frac * a_max);
      if (!(a > 0)) break;
    }
    INFO("case " << c << ": phi_PE " << pe.phi / kDeg << " deg, a_req " << a_req << ", a " << a);
    if (!(a_max > 0) || !(a > 0) || !std::isfinite(a)) {
      CHECK_FALSE(p);
      CHECK(p.a_max == a_max);
      continue;
    }
    REQUIRE(p);
    ++checked;
    if (a == a_req) ++capped;
    CHECK(p.a == a);
    phi = pe.phi - a;
    r = pe_yaw_rate(q, phi);
    w = r / std::cos(phi);
    CHECK(p.phi_psmp == phi);
    CHECK(p.r_psmp == r);
    CHECK(p.psi_dot_psmp == w);
    CHECK(p.omega == w);
    CHECK(p.a_max == psmp_amplitude_bound(q, phi, r, w, false));
    const double printed = psmp_amplitude_bound(q, phi, r, w, true);
    CHECK(p.a_max_printed == (std::isfinite(printed) ? printed : 0.0));
    // pe_yaw_rate_tc is pe_yaw_rate with the trigonometric values given.
    CHECK(pe_yaw_rate_tc(q, std::tan(phi), std::cos(phi)) == pe_yaw_rate(q, phi));
  }
  CHECK(checked > 2000);
  CHECK(capped > 300);              // the early-stopping branch is exercised ...
  CHECK(checked - capped > 300);    // ... and so is the 8-step branch
  CHECK(free_usable > 300);         // and the planner constant's shortcut
}

TEST_CASE("Minimal certified horizon: default (coarse) search equals a fine grid search", "[planner][asmp]") {
  // Source: independent computation, the same certificate (29) scanned on a 2000-point geometric
  // grid (ratio 1.0032) before bisection. The default grid (120 points) relies on the certified
  // set {T : (29) holds} having no window narrower than its spacing before T^A; this checks that
  // on initial states with nonzero rate/acceleration/yaw rate (a 16-point grid FAILS here: phi0 =
  // -10 deg -> 30 deg is certified only for T in [1.66, 2.06] s). The returned T is re-certified.
  const QuadFaultModel q = test::table1_model();
  HorizonSearch fine;
  fine.grid = 2000;
  fine.method = HorizonMethod::kDenseGrid;  // every grid point certified (the reference)
  int compared = 0, feasible = 0;
  for (double phi0 : {-10.0, 0.0, 20.0, 35.0})
    for (double dphi0 : {-1.0, 0.0, 1.5})
      for (double ddphi0 : {-5.0, 0.0, 5.0})
        for (double r0 : {0.0, 3.0, 6.0})
          for (double pe : {30.0, 40.0, 55.0}) {
            const RollInitial in{phi0 * kDeg, dphi0, ddphi0};
            const AsmpHorizon a = minimal_certified_horizon(q, 0, in, pe * kDeg, r0);
            const AsmpHorizon b = minimal_certified_horizon(q, 0, in, pe * kDeg, r0, fine);
            INFO("phi0 " << phi0 << " dphi0 " << dphi0 << " ddphi0 " << ddphi0 << " r0 " << r0 << " phi_PE " << pe
                         << ": default " << a.T << " (" << a.message << "), fine " << b.T);
            REQUIRE(a.status == b.status);
            if (a) {
              CHECK(std::abs(a.T - b.T) <= 2 * HorizonSearch{}.tol);
              CHECK(asmp_feasibility(q, make_asmp(0, a.T, in, pe * kDeg), r0));
              ++feasible;
            }
            ++compared;
          }
  WARN("minimal certified horizon: " << feasible << " of " << compared << " initial states certified");
  CHECK(feasible > 50);
}

TEST_CASE("PSMP with the authors' constant amplitude and frequency factor (docs/authors-code.md A1)",
          "[planner][psmp]") {
  const QuadFaultModel q = test::table1_model();
  const PeriodicEquilibrium pe = periodic_equilibrium(q, 40 * kDeg);
  REQUIRE(pe);
  const double x = 1, y = 2, psi = 0.3, xd = 26, yd = -8, t0 = 5;
  // A1: a = 0.02 rad whatever (34) asks (here a 200 s leg asks a smaller one, a 0 s leg a larger
  // one) and omega_p = 1.0004 psi_dot_PSMP.
  for (double duration : {0.0, 200.0}) {
    const PsmpPlan p = design_psmp(q, pe, t0, x, y, psi, xd, yd, t0, duration, 0.8,
                                   std::numeric_limits<double>::infinity(), 0.02, 1.0004);
    REQUIRE(p);
    CHECK(p.a == 0.02);
    CHECK(p.phi_psmp == Approx(pe.phi - 0.02).epsilon(1e-15));
    // psi_dot_PSMP by eqs. (20), (21) at phi_PE - a; omega_p = 1.0004 of it.
    const double psi_dot = pe_yaw_rate(q, pe.phi - 0.02) / std::cos(pe.phi - 0.02);
    CHECK(p.psi_dot_psmp == Approx(psi_dot).epsilon(1e-14));
    CHECK(p.omega == Approx(1.0004 * psi_dot).epsilon(1e-14));
    // (35) is evaluated at that a (and 0.02 rad lies inside it at 40 deg: a_max > 0.5 deg above).
    CHECK(p.a_max == Approx(psmp_amplitude_bound(q, p.phi_psmp, p.r_psmp, p.psi_dot_psmp)).epsilon(1e-15));
    CHECK(p.mean_speed == Approx(q.m * q.g * 0.02 / (2 * q.kt * std::pow(std::cos(pe.phi), 2))).epsilon(1e-14));
    // The reference is (33) at that frequency: one period 2 pi / omega_p returns to phi_PE.
    const AttitudeReference end = p.reference(p.t_p + 2 * M_PI / std::abs(p.omega), 0);
    CHECK(end.phi == Approx(pe.phi).margin(1e-12));
    CHECK(p.reference(p.t_p + M_PI / std::abs(p.omega), 0).phi == Approx(pe.phi - 2 * 0.02).margin(1e-12));
  }
  // Not enforced: a constant amplitude above the bound is flown (the code never checks (35)).
  const PsmpPlan big = design_psmp(q, pe, t0, x, y, psi, xd, yd, t0, 0.0, 0.8,
                                   std::numeric_limits<double>::infinity(), 0.3, 1.0);
  REQUIRE(big);
  CHECK(big.a == 0.3);
  CHECK(big.a > big.a_max);
  // Out of range: invalid input, not a plan.
  CHECK(design_psmp(q, pe, t0, x, y, psi, xd, yd, t0, 0.0, 0.8, std::numeric_limits<double>::infinity(), -0.1, 1.0)
            .status == PlanStatus::kInvalidInput);
  CHECK(design_psmp(q, pe, t0, x, y, psi, xd, yd, t0, 0.0, 0.8, std::numeric_limits<double>::infinity(), 0.02, 3.0)
            .status == PlanStatus::kInvalidInput);
}
