// Periodic equilibrium, eqs. (18)-(21), Appendix B of Nam et al.; docs/papers.md Q2-Q4.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <vector>
#include <algorithm>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/sim/simulator.hpp"
#include "test_fixtures.hpp"

using namespace ftmr;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Eq. (21) exactly as printed (phi != 0 branch), used only as an independent cross-check.
double r_eq21_printed(const QuadFaultModel& q, double phi) {
  const double D = q.Iz - q.Iy, t = std::tan(phi);
  return (-q.kr * q.l / q.b +
          q.l * std::sqrt(std::pow(q.kr / q.b, 2) + 8 * q.m * q.g * D * t / (q.l * std::cos(phi)))) /
         (4 * D * t);
}
}  // namespace

TEST_CASE("PE yaw rates reproduce the authors' stored values (g = 9.81)", "[planner][pe]") {
  // docs/authors-code.md A18: r_PE for phi_PE = 0, 10, ..., 70 deg (authors' MATLAB data).
  // They are r_PE (body yaw rate, eq. (21)), not psi_dot_PE; g = 9.81 reproduces all eight to
  // 4 decimals (g = 9.80665 gives 4.1488 at phi = 0, which does not).
  const double stored[8] = {4.1502, 4.1357, 4.2457, 4.4893, 4.8944, 5.5134, 6.4337, 7.7916};
  const QuadFaultModel q = test::table1_model(9.81);
  for (int k = 0; k < 8; ++k) {
    INFO("phi_PE = " << 10 * k << " deg");
    CHECK(std::abs(pe_yaw_rate(q, 10 * k * kDeg) - stored[k]) < 0.5e-4);
  }
  const QuadFaultModel q2 = test::table1_model(9.80665);
  CHECK(std::abs(pe_yaw_rate(q2, 0) - stored[0]) > 0.5e-4);
}

TEST_CASE("r_PE: phi = 0 value, small-phi continuity, agreement with printed eq. (21)", "[planner][pe]") {
  const QuadFaultModel q = test::table1_model();
  const double r0 = q.b * q.m * q.g / q.kr;  // eq. (21), phi_PE = 0 branch
  CHECK(pe_yaw_rate(q, 0.0) == Approx(r0).epsilon(1e-15));
  // Small phi: the cancellation-free root must tend to b m g / k_r with error O(phi)
  // (d r / d phi at 0 is finite), i.e. agree to machine precision for phi <= 1e-14.
  for (double phi : {1e-16, 1e-15, 1e-14}) CHECK(std::abs(pe_yaw_rate(q, phi) - r0) <= 4e-15 * r0);
  // Printed eq. (21) at moderate phi (no catastrophic cancellation there): same root.
  for (double deg : {1.0, 5.0, 20.0, 40.0, 60.0})
    CHECK(pe_yaw_rate(q, deg * kDeg) == Approx(r_eq21_printed(q, deg * kDeg)).epsilon(1e-12));
  // ... whereas the printed form loses digits near 0 (why the rationalised form is used):
  const double printed_err = std::abs(r_eq21_printed(q, 1e-9) - pe_yaw_rate(q, 1e-9)) / r0;
  CHECK(printed_err > 1e-10);
  // Root of (B.4): (2/l)(I_z - I_y) r^2 tan(phi) + (k_r/b) r - m g / cos(phi) = 0.
  for (double deg : {0.0, 10.0, 30.0, 50.0}) {
    const double phi = deg * kDeg, r = pe_yaw_rate(q, phi);
    const double res = 2 / q.l * (q.Iz - q.Iy) * r * r * std::tan(phi) + q.kr / q.b * r - q.m * q.g / std::cos(phi);
    CHECK(std::abs(res) < 1e-12 * q.m * q.g);
  }
  // Mirror image (b < 0, lost rotor spins CW): same magnitude, opposite sign.
  QuadFaultModel qm = q;
  qm.b = -q.b;
  CHECK(pe_yaw_rate(qm, 30 * kDeg) == Approx(-pe_yaw_rate(q, 30 * kDeg)).epsilon(1e-15));
}

TEST_CASE("PE inputs and thrusts are consistent with eqs. (5), (6), (B.3)", "[planner][pe]") {
  const QuadFaultModel q = test::table1_model();
  for (double deg : {0.0, 15.0, 40.0, 60.0}) {
    const PeriodicEquilibrium pe = periodic_equilibrium(q, deg * kDeg);
    INFO(deg << " deg: " << pe.message);
    REQUIRE(pe);
    const double F1 = pe.F[0], F2 = pe.F[1], F3 = pe.F[2];
    CHECK(F1 + F2 + F3 == Approx(pe.u_f).epsilon(1e-14));           // eq. (5) row 1
    CHECK(q.l * F2 == Approx(pe.u_p).margin(1e-15));                // eq. (5) row 2
    CHECK(q.l * (F3 - F1) == Approx(0).margin(1e-15));              // eq. (5) row 3, u_q = 0
    CHECK(q.b * (F1 - F2 + F3) == Approx(pe.u_r).epsilon(1e-13));   // eq. (4) row 4, F4 = 0
    CHECK(pe.u_r == Approx(q.kr * pe.r).epsilon(1e-12));            // (B.1) r_dot = 0
    CHECK(pe.u_f == Approx(q.m * q.g / std::cos(deg * kDeg)));      // (B.3)
    CHECK(pe.psi_dot == Approx(pe.r / std::cos(deg * kDeg)).epsilon(1e-14));  // eq. (20)
    CHECK(pe.period == Approx(2 * M_PI / std::abs(pe.psi_dot)));    // eq. (19)
    // Hand derivation (drag): |V| = m g tan(phi) / sqrt(k_t^2 + m^2 w^2), R = |V| / w; tends to
    // eq. (19) as k_t -> 0 and is smaller by 1/sqrt(1 + (k_t/(m w))^2).
    const double w = std::abs(pe.psi_dot), x = q.kt / (q.m * w);
    CHECK(pe.radius_drag == Approx(pe.radius / std::sqrt(1 + x * x)).epsilon(1e-13));
  }
}

TEST_CASE("PE orbit radius at phi_PE = 40 deg uses the heading rate (0.2016 m, shipped preset)", "[planner][pe]") {
  // Eqs. (19)-(20) by hand with the authors' stored r_PE(40 deg) = 4.8944 rad/s (docs/authors-code.md
  // A18): psi_dot_PE = r_PE / cos(phi_PE) = 6.389 rad/s, R = g tan(phi_PE) / psi_dot_PE^2 = 0.2016 m
  // (a term of the planning inflation in data/scenarios/III.toml [rrt_star]). With the body yaw
  // rate r_PE in place of psi_dot_PE one would get 0.3436 m instead.
  const Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  const QuadFaultModelResult qm = quad_fault_model(a, 3);
  REQUIRE(qm);
  const double phi = 40 * kDeg, r_stored = 4.8944, g = 9.81;
  const PeriodicEquilibrium pe = periodic_equilibrium(qm.model, phi);
  REQUIRE(pe);
  const double psi_dot = r_stored / std::cos(phi);
  CHECK(pe.psi_dot == Approx(psi_dot).epsilon(2e-5));  // stored r_PE has 5 significant digits
  CHECK(pe.radius == Approx(g * std::tan(phi) / (psi_dot * psi_dot)).epsilon(5e-5));
  CHECK(pe.radius == Approx(0.2016).margin(5e-5));
  CHECK(std::abs(pe.radius - g * std::tan(phi) / (r_stored * r_stored)) > 0.1);
  CHECK(pe.radius_drag < pe.radius);  // docs/papers.md Q3
}

TEST_CASE("Allowable phi_PE range: exact 0 <= F_i <= F_max vs eq. (29)", "[planner][pe]") {
  const QuadFaultModel q = test::table1_model();
  const PeRange rg = pe_phi_range(q);
  REQUIRE(rg);
  CHECK(rg.phi_min == 0);
  // Eq. (29) line 1: acos(m g / (2 F_max)) = acos(1/2) = 60 deg for F_max = m g.
  CHECK(rg.phi_max_paper == Approx(M_PI / 3).epsilon(1e-14));
  // Exact end: F1 = F3 reaches F_max (code 11) at about 64.46 deg; independently re-check the
  // constraint on both sides of the reported end.
  CHECK(rg.limiting_constraint == 11);
  CHECK(rg.connected);
  CHECK(rg.phi_max > rg.phi_max_paper);
  const PeriodicEquilibrium in = periodic_equilibrium(q, rg.phi_max - 1e-9);
  const PeriodicEquilibrium out = periodic_equilibrium(q, rg.phi_max + 1e-9);
  CHECK(in);
  CHECK(out.status == PlanStatus::kInfeasible);
  CHECK(in.F[0] == Approx(q.Fmax).epsilon(1e-7));
  // Outside the range: status, not NaN.
  CHECK(periodic_equilibrium(q, 70 * kDeg).status == PlanStatus::kInfeasible);   // F1 > F_max
  CHECK(periodic_equilibrium(q, -5 * kDeg).status == PlanStatus::kInfeasible);   // F2 < 0
  CHECK(periodic_equilibrium(q, NAN).status == PlanStatus::kInvalidInput);
  CHECK(periodic_equilibrium(q, M_PI / 2).status == PlanStatus::kInvalidInput);
  // Cannot hover on three rotors: 2 F_max < m g.
  QuadFaultModel weak = q;
  weak.Fmax = 0.45 * q.m * q.g;
  CHECK(periodic_equilibrium(weak, 0.0).status == PlanStatus::kInfeasible);
  CHECK(pe_phi_range(weak).status == PlanStatus::kInfeasible);
}

TEST_CASE("Open-loop simulation at the PE: constant attitude, circle of the drag-corrected radius",
          "[planner][pe][sim]") {
  // Independent computation: ftmr::sim (RK4 of eq. (3) with the full wrench from core's
  // effectiveness matrix), rotor R4 failed, PE thrusts F1..F3 held constant.
  const Airframe a = test::paper_quadrotor();
  const QuadFaultModelResult qm = quad_fault_model(a, 3);
  REQUIRE(qm);
  const QuadFaultModel& q = qm.model;
  const double phi = 40 * kDeg;
  const PeriodicEquilibrium pe = periodic_equilibrium(q, phi);
  REQUIRE(pe);
  SimOptions so;
  so.dt = 1e-3;
  Simulator sim(a, so);
  sim.inject_failure(rotor_bit(3), 0.0);
  // Start on the steady orbit: psi = 0, z_dot = V = -i m g tan(phi) / (k_t + i m w) (complex
  // notation z = x + i y, derivation in periodic_equilibrium.hpp), centre at z - V/(i w).
  const double w = pe.psi_dot;
  const std::complex<double> V = std::complex<double>(0, -q.m * q.g * std::tan(phi)) /
                                 std::complex<double>(q.kt, q.m * w);
  const std::complex<double> centre = -V / std::complex<double>(0, w);
  State x = State::Zero();
  x(kZ) = 3;
  x(kVx) = V.real();
  x(kVy) = V.imag();
  x(kPhi) = phi;
  x(kQ) = pe.q;
  x(kR) = pe.r;
  sim.reset(x, 0.0);
  RotorVec u = RotorVec::Zero(4);
  for (int k = 0; k < 3; ++k) u(q.airframe_rotor[static_cast<size_t>(k)]) = pe.F[static_cast<size_t>(k)];
  double max_dphi = 0, max_dtheta = 0, max_dz = 0, rmin = 1e9, rmax = 0;
  const int steps = static_cast<int>(std::round(2 * pe.period / so.dt));
  for (int i = 0; i < steps; ++i) {
    REQUIRE(sim.step(u));
    const State& s = sim.state();
    max_dphi = std::max(max_dphi, std::abs(s(kPhi) - phi));
    max_dtheta = std::max(max_dtheta, std::abs(s(kTheta)));
    max_dz = std::max(max_dz, std::abs(s(kZ) - 3));
    const double rad = std::abs(std::complex<double>(s(kX), s(kY)) - centre);
    rmin = std::min(rmin, rad);
    rmax = std::max(rmax, rad);
  }
  CHECK(max_dphi < 1e-8);
  CHECK(max_dtheta < 1e-8);
  CHECK(max_dz < 1e-8);
  CHECK(rmin == Approx(pe.radius_drag).epsilon(1e-7));
  CHECK(rmax == Approx(pe.radius_drag).epsilon(1e-7));
  // Eq. (19) (no drag) is off by the predicted ~0.19 % (docs/papers.md Q3): resolved here.
  CHECK(std::abs(rmax - pe.radius) > 1e-3 * pe.radius);
  // Period: yaw advances by psi_dot per second.
  CHECK(sim.state()(kPsi) == Approx(w * steps * so.dt).epsilon(1e-8));
}

TEST_CASE("2 F_max < m g with a PE: the range starts at phi_lo > 0 (heavy_quadrotor test vehicle)",
          "[planner][pe][qfm]") {
  // tests/planner/data/heavy_quadrotor.toml: m = 2 kg, l = 0.2 m, I_y = 0.02, I_z = 0.035 kg m^2,
  // b = 0.01 m, k_r = 0.01 N m s/rad, F_max = 9 N, so 2 F_max = 18 N < m g = 19.62 N: at
  // phi_PE = 0 the neighbours would need m g / 2 = 9.81 N > F_max (the old refusal).
  const Airframe a = load_airframe(std::string(FTMR_TEST_DIR) + "/data/heavy_quadrotor.toml");
  REQUIRE(2 * a.rotors[0].command_max < a.weight());
  const QuadFaultModelResult qm = quad_fault_model(a, 3);
  INFO(qm.message);
  REQUIRE(qm);  // no longer refused
  const QuadFaultModel& q = qm.model;
  const PeRange rg = pe_phi_range(q);
  REQUIRE(rg);

  // Hand derivation of the ends. Where F1 = F3 = F_max the PE equations (thrust, yaw (B.1), roll)
  //   F2 = m g / cos(phi) - 2 F_max,   k_r r = b (2 F_max - F2) = b (4 F_max - m g / cos(phi)),
  //   l F2 = (I_z - I_y) r^2 tan(phi)
  // eliminate r:  h(phi) = l (m g / cos(phi) - 2 F_max) k_r^2 - (I_z - I_y) b^2 tan(phi)
  //                        (4 F_max - m g / cos(phi))^2 = 0,
  // with r > 0 (b > 0) requiring 4 F_max > m g / cos(phi). Its roots with r > 0 in (0, 86) deg,
  // by bisection here: 4.842782 deg and 38.603705 deg (the third root, 66.63 deg, has r < 0).
  const double mg = q.m * q.g, F = q.Fmax, dI = q.Iz - q.Iy;
  auto h = [&](double phi) {
    const double C = mg / std::cos(phi);
    return q.l * (C - 2 * F) * q.kr * q.kr - dI * q.b * q.b * std::tan(phi) * (4 * F - C) * (4 * F - C);
  };
  std::vector<double> roots;
  for (int k = 1; k < 15000; ++k) {
    double lo = k * 1e-4, hi = (k + 1) * 1e-4;
    if ((h(lo) > 0) == (h(hi) > 0)) continue;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((h(mid) > 0) == (h(lo) > 0) ? lo : hi) = mid;
    }
    if (4 * F > mg / std::cos(lo)) roots.push_back(lo);
  }
  REQUIRE(roots.size() == 2);
  CHECK(rg.phi_min == Approx(roots[0]).margin(1e-10));
  CHECK(rg.phi_max == Approx(roots[1]).margin(1e-10));
  CHECK(rg.phi_min == Approx(4.842782 * kDeg).margin(1e-6 * kDeg));
  CHECK(rg.phi_max == Approx(38.603705 * kDeg).margin(1e-6 * kDeg));
  CHECK(rg.limiting_constraint_min == 11);  // F1 = F3 <= F_max below phi_lo
  CHECK(rg.limiting_constraint == 11);      // and above phi_hi
  CHECK(rg.connected);
  CHECK(rg.phi_max_paper == 0);  // eq. (29) line 1 admits nothing when 2 F_max < m g

  // Independent dense scan of the per-rotor bounds 0 <= F_i <= F_max, the PE thrusts written out
  // from (B.4) with the textbook quadratic root (not the planner's rationalised form):
  // (2 dI tan / l) r^2 + (k_r / b) r - m g / cos = 0, F2 = dI r^2 tan / l, F1 = (m g / cos - F2) / 2.
  double first = -1, last = -1;
  for (int k = 0; k <= 150000; ++k) {
    const double phi = k * 1e-5;
    const double A = 2 * dI * std::tan(phi) / q.l, B = q.kr / q.b, C = mg / std::cos(phi);
    const double r = A == 0 ? C / B : (-B + std::sqrt(B * B + 4 * A * C)) / (2 * A);
    const double F2 = dI * r * r * std::tan(phi) / q.l, F1 = 0.5 * (C - F2);
    const bool ok = F1 >= 0 && F2 >= 0 && F1 <= F && F2 <= F;
    if (ok && first < 0) first = phi;
    if (ok) last = phi;
    if (ok != (phi >= rg.phi_min && phi <= rg.phi_max)) {
      INFO("phi = " << phi);
      CHECK(std::abs(phi - rg.phi_min) < 1e-9);  // only round-off at the very ends may differ
    }
  }
  CHECK(first == Approx(rg.phi_min).margin(1e-5));
  CHECK(last == Approx(rg.phi_max).margin(1e-5));
  // Inside: a valid PE; just outside either end: kInfeasible (F1 > F_max), never NaN.
  CHECK(periodic_equilibrium(q, 0.5 * (rg.phi_min + rg.phi_max)));
  CHECK(periodic_equilibrium(q, rg.phi_min + 1e-9));
  CHECK(periodic_equilibrium(q, rg.phi_min - 1e-7).status == PlanStatus::kInfeasible);
  CHECK(periodic_equilibrium(q, 0.0).status == PlanStatus::kInfeasible);
  CHECK(periodic_equilibrium(q, rg.phi_max + 1e-7).status == PlanStatus::kInfeasible);
}

TEST_CASE("No PE at any phi_PE: refusal with the reason and the best phi_PE", "[planner][pe][qfm]") {
  // Table 1 with F_max = 0.45 m g: F1 = F3 dips at most to 0.9986 m g / 2 (min over phi_PE of
  // (m g / cos - F2) / 2, dense scan in the test above's manner) > F_max, so no phi_PE works.
  QuadFaultModel q = test::table1_model();
  q.Fmax = 0.45 * q.m * q.g;
  const PeRange rg = pe_phi_range(q);
  CHECK(rg.status == PlanStatus::kInfeasible);
  CHECK(rg.best_margin < 0);
  CHECK(rg.best_limiting_constraint == 11);  // the neighbours' upper limit
  double best = -1e300;
  for (int k = 0; k < 15000; ++k) {
    const PeriodicEquilibrium pe = periodic_equilibrium(q, k * 1e-4);
    best = std::max(best, std::min({pe.F[0], pe.F[1], q.Fmax - pe.F[0], q.Fmax - pe.F[1]}));
  }
  CHECK(rg.best_margin == Approx(best).margin(1e-6));
}
