// Tests of the optimal phi_PE (Remark 4): analytic derivatives, solver agreement, dense grid.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "test_vehicles.hpp"

using namespace ftmr;
using ftmr::optim_test::crazyflie;
using ftmr::optim_test::table1;
using ftmr::optim_test::table1_x;

namespace {
double margin_of(const QuadFaultModel& q, double phi) {
  const PeriodicEquilibrium pe = periodic_equilibrium(q, phi);
  double m = 1e300;
  for (double F : pe.F) m = std::min({m, F, q.Fmax - F});
  return m;
}
}  // namespace

TEST_CASE("pe_thrust_jet: analytic dF/dphi and d2F/dphi2 match finite differences",
          "[optim][phi_pe]") {
  // Source: independent computation (central finite differences of the planner's PE thrusts
  // and yaw rate). Truncation error h^2 F'''/6 ~ 1e-10 N for h = 1e-5; round-off eps F/h ~ 1e-10.
  for (const QuadFaultModel& q : {table1(3), table1(0), crazyflie(3), crazyflie(2)}) {
    for (double phi : {0.0, 0.05, 0.3, 0.6, 0.9, 1.1, 1.3}) {
      const PeThrustJet j = pe_thrust_jet(q, phi);
      const double h = 1e-5;
      const PeThrustJet jp = pe_thrust_jet(q, phi + h), jm = pe_thrust_jet(q, phi - h);
      const double scale = q.Fmax;
      INFO("b = " << q.b << ", phi = " << phi);
      CHECK(j.dr == Approx((jp.r - jm.r) / (2 * h)).epsilon(1e-6).margin(1e-6 * std::abs(j.r)));
      CHECK(j.d2r == Approx((jp.dr - jm.dr) / (2 * h)).epsilon(1e-6).margin(1e-6 * std::abs(j.r)));
      for (int i = 0; i < 3; ++i) {
        CHECK(j.dF[i] == Approx((jp.F[i] - jm.F[i]) / (2 * h)).margin(1e-6 * scale));
        CHECK(j.d2F[i] == Approx((jp.dF[i] - jm.dF[i]) / (2 * h)).margin(1e-6 * scale));
        // Second difference of F itself (h = 1e-4: round-off eps F / h^2 ~ 1e-7 F).
        const double H = 1e-4;
        const double f2 = (pe_thrust_jet(q, phi + H).F[i] - 2 * j.F[i] +
                           pe_thrust_jet(q, phi - H).F[i]) / (H * H);
        CHECK(j.d2F[i] == Approx(f2).margin(1e-5 * scale));
      }
    }
  }
}

TEST_CASE("pe_thrust_jet: thrusts agree with the printed eq. (21) branch", "[optim][phi_pe]") {
  // Source: Nam et al. eq. (21) (phi != 0 branch, as printed) with (B.3) and eq. (5):
  // F2 = (I_z - I_y) r^2 tan(phi) / l, F1 = F3 = (m g / cos(phi) - F2) / 2.
  const QuadFaultModel q = table1(3);
  for (double phi : {0.2, 0.7, 1.0}) {
    const double t = std::tan(phi), c = std::cos(phi), dI = q.Iz - q.Iy;
    const double r = (-q.kr * q.l / q.b +
                      q.l * std::sqrt(std::pow(q.kr / q.b, 2) + 8 * q.m * q.g * dI * t / (q.l * c))) /
                     (4 * dI * t);
    const double F2 = dI * r * r * t / q.l;
    const double F1 = 0.5 * (q.m * q.g / c - F2);
    const PeThrustJet j = pe_thrust_jet(q, phi);
    CHECK(j.r == Approx(r).epsilon(1e-12));
    CHECK(j.F[1] == Approx(F2).epsilon(1e-10));
    CHECK(j.F[0] == Approx(F1).epsilon(1e-10));
    CHECK(j.F[2] == Approx(F1).epsilon(1e-10));
  }
}

TEST_CASE("optimise_phi_pe: Ipopt and NLopt agree with each other and with a dense grid",
          "[optim][phi_pe]") {
  for (const QuadFaultModel& q : {table1(3), table1(0), crazyflie(3)}) {
    const PhiPeOptimum o = optimise_phi_pe(q);
    INFO("b = " << q.b << ": " << o.message);
    REQUIRE(o.status == PhiPeStatus::kOk);
    REQUIRE(o.runs.size() == 2);
    CHECK(o.runs[0].solver == "ipopt");
    CHECK(o.runs[1].solver == "nlopt-slsqp");
    for (const auto& r : o.runs) {
      CHECK(r.status == SolveStatus::kConverged);
      CHECK(r.iterations > 0);
    }
    // Much tighter than the 1e-4 rad acceptance: both are converged to 1e-10.
    CHECK(o.disagreement < 1e-7);

    // Source: independent computation, M(phi) on a dense grid (step ~1e-5 rad) over the exact
    // range, from the planner's PE thrusts only.
    const int n = 100001;
    const double lo = o.range.phi_min, hi = o.range.phi_max, step = (hi - lo) / (n - 1);
    double best_phi = lo, best_m = -1e300;
    for (int k = 0; k < n; ++k) {
      const double phi = lo + step * k;
      const double m = margin_of(q, phi);
      if (m > best_m) {
        best_m = m;
        best_phi = phi;
      }
    }
    CHECK(std::abs(o.phi_opt - best_phi) <= 1.5 * step);
    CHECK(o.margin >= best_m - 1e-12);                 // the optimiser beats the grid
    CHECK(o.margin <= best_m + 100 * step * q.Fmax);   // ... by no more than slope * step
    CHECK(o.margin == Approx(margin_of(q, o.phi_opt)).margin(1e-12));
    CHECK(o.margin > 0);

    // Derivative-free cross-check (COBYLA) lands on the same point.
    PhiPeOptimiserOptions oc;
    oc.solvers = PhiPeSolvers::kNlopt;
    oc.solver.nlopt_method = NloptMethod::kCobyla;
    oc.solver.max_iterations = 5000;
    const PhiPeOptimum c = optimise_phi_pe(q, oc);
    REQUIRE(c.status == PhiPeStatus::kOk);
    CHECK(c.phi_opt == Approx(o.phi_opt).margin(1e-6));
  }
}

TEST_CASE("optimise_phi_pe: first-order optimality of the max-min at the optimum",
          "[optim][phi_pe]") {
  // Hand derivation: at an interior maximiser of min_j g_j either one active g_j has g_j' = 0,
  // or the active set contains a rising (g' > 0) and a falling (g' < 0) function.
  for (const QuadFaultModel& q : {table1(3), crazyflie(3)}) {
    const PhiPeOptimum o = optimise_phi_pe(q);
    REQUIRE(o);
    REQUIRE(o.phi_opt > o.range.phi_min + 1e-6);
    REQUIRE(o.phi_opt < o.range.phi_max - 1e-6);
    const PeThrustJet j = pe_thrust_jet(q, o.phi_opt);
    bool rising = false, falling = false, flat = false;
    for (int i = 0; i < 3; ++i) {
      const double g[2] = {j.F[i], q.Fmax - j.F[i]};
      const double dg[2] = {j.dF[i], -j.dF[i]};
      for (int s = 0; s < 2; ++s) {
        if (g[s] - o.margin > 1e-6 * q.Fmax) continue;  // not active
        rising |= dg[s] > 0;
        falling |= dg[s] < 0;
        flat |= std::abs(dg[s]) < 1e-6 * q.Fmax;
      }
    }
    CHECK(((rising && falling) || flat));
  }
  // For Table 1 the active pair is F2 (rising) and F_max - F1 (falling): F2 = F_max - F1.
  const QuadFaultModel q = table1(3);
  const PhiPeOptimum o = optimise_phi_pe(q);
  CHECK(o.pe.F[1] == Approx(q.Fmax - o.pe.F[0]).margin(1e-7));
  CHECK(o.margin == Approx(o.pe.F[1]).margin(1e-9));
}

TEST_CASE("optimise_phi_pe: single solvers and bad options", "[optim][phi_pe]") {
  const QuadFaultModel q = table1(3);
  PhiPeOptimiserOptions oi;
  oi.solvers = PhiPeSolvers::kIpopt;
  const PhiPeOptimum a = optimise_phi_pe(q, oi);
  REQUIRE(a);
  CHECK(a.runs.size() == 1);
  CHECK(a.disagreement == 0.0);

  PhiPeOptimiserOptions bad;
  bad.agreement_tolerance = 0.0;
  CHECK_THROWS_WITH(optimise_phi_pe(q, bad), Catch::Contains("agreement_tolerance"));
  bad = PhiPeOptimiserOptions{};
  bad.solver.tolerance = -1.0;
  CHECK_THROWS_WITH(optimise_phi_pe(q, bad), Catch::Contains("solver.tolerance"));
  CHECK_THROWS_WITH(parse_phi_pe_solvers("cplex"), Catch::Contains("nlopt, ipopt, both"));
  CHECK(parse_phi_pe_solvers("both") == PhiPeSolvers::kBoth);

  // A solver that hits its iteration limit is reported, and the status is not kOk.
  PhiPeOptimiserOptions lim;
  lim.solver.max_iterations = 1;
  const PhiPeOptimum l = optimise_phi_pe(q, lim);
  CHECK(l.status == PhiPeStatus::kSolverFailed);
}

TEST_CASE("optimise_phi_pe: no range when the vehicle cannot hover on three rotors",
          "[optim][phi_pe]") {
  // Hand derivation: at phi_PE = 0, F1 = F3 = m g / 2 is needed (F2 = 0); F_max = 0.4 m g < m g / 2.
  QuadFaultModel q = table1(3);
  q.Fmax = 0.4 * q.m * q.g;
  const PhiPeOptimum o = optimise_phi_pe(q);
  CHECK(o.status == PhiPeStatus::kInfeasible);
  CHECK(std::isfinite(o.phi_opt));
  CHECK(std::isfinite(o.margin));
}

TEST_CASE("pe_sweep: figures of Fig. 5, consistent with the optimum", "[optim][phi_pe]") {
  const QuadFaultModel q = table1(3);
  const PhiPeOptimum o = optimise_phi_pe(q);
  REQUIRE(o);
  const auto rows = pe_sweep(q, 0.0, 1.4, 701);
  REQUIRE(rows.size() == 701u);
  for (const auto& r : rows) {
    const bool inside = r.phi >= o.range.phi_min && r.phi <= o.range.phi_max;
    // Source: the exact range definition (0 <= F_i <= F_max) and the optimum's maximality.
    if (inside) CHECK(r.margin <= o.margin + 1e-12);
    if (r.phi > o.range.phi_max + 1e-9) CHECK_FALSE(r.feasible);
    CHECK(r.margin == Approx(margin_of(q, r.phi)).margin(1e-12));
  }
  CHECK_THROWS_WITH(pe_sweep(q, 0.0, 2.0, 10), Catch::Contains("phi_hi"));
  CHECK_THROWS_WITH(pe_sweep(q, 0.0, 1.0, 1), Catch::Contains("n:"));
}

TEST_CASE("optimise_phi_pe: '+' and X presets give the same optimum for every failed rotor",
          "[optim][phi_pe]") {
  // Source: frame independence. quadrotor_paper_x is Table 1 with the arms rotated by 45 deg, so
  // the paper-frame model, hence the optimum and its margin, must equal the '+' preset's with R4
  // lost, for every lost rotor of either layout (the mirror image b < 0 has the same thrusts).
  const PhiPeOptimum ref = optimise_phi_pe(table1(3));
  REQUIRE(ref);
  for (int f = 0; f < 4; ++f) {
    for (const QuadFaultModel& q : {table1(f), table1_x(f)}) {
      const PhiPeOptimum o = optimise_phi_pe(q);
      INFO("failed rotor index " << f << ", b = " << q.b << ": " << o.message);
      REQUIRE(o);
      CHECK(o.phi_opt == Approx(ref.phi_opt).margin(1e-7));
      CHECK(o.margin == Approx(ref.margin).margin(1e-9));
      CHECK(o.range.phi_max == Approx(ref.range.phi_max).margin(1e-12));
    }
  }
}

TEST_CASE("optimise_phi_pe on a vehicle with 2 F_max < m g (range starting at phi_lo > 0)", "[optim][phi_pe]") {
  // tests/planner/data/heavy_quadrotor.toml: exact range [4.8428, 38.6037] deg (derived by hand
  // in tests/planner/periodic_equilibrium_test.cpp). Independent computation: a dense grid over
  // the range (pe_sweep, 20001 points) locates the margin optimum; only F1 = F3 <= F_max binds
  // there (F2 ~ 4.2 N is far from both limits), so the optimum is the bottom of the F1 dip.
  const Airframe a = load_airframe(std::string(FTMR_TEST_DIR) + "/../planner/data/heavy_quadrotor.toml");
  const QuadFaultModelResult qm = quad_fault_model(a, 3);
  REQUIRE(qm);
  const PhiPeOptimum o = optimise_phi_pe(qm.model);
  INFO(o.message);
  REQUIRE(o);
  CHECK(o.range.phi_min > 4.8 * M_PI / 180);
  const auto rows = pe_sweep(qm.model, o.range.phi_min, o.range.phi_max, 20001);
  const auto best = std::max_element(rows.begin(), rows.end(),
                                     [](const PeSweepPoint& x, const PeSweepPoint& y) { return x.margin < y.margin; });
  CHECK(o.margin == Approx(best->margin).margin(1e-7));
  CHECK(o.phi_opt == Approx(best->phi).margin(2e-3));
  // F_max - min_phi F1(phi) = 9 - 8.3285 N at phi = 20.33 deg (a separate 1e-4 rad scan of the PE
  // thrusts made when the vehicle was designed).
  CHECK(o.margin == Approx(0.6715).margin(1e-3));
  CHECK(o.pe.F[0] == Approx(qm.model.Fmax - o.margin).epsilon(1e-9));
}
