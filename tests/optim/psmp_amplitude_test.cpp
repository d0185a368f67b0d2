// Tests of the PSMP amplitude optimisation (Remark 5) and the thrusts along the PSMP.
#include <catch2/catch.hpp>

#include <cmath>

#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/optim/psmp_amplitude.hpp"
#include "ftmr/planner/psmp.hpp"
#include "test_vehicles.hpp"

using namespace ftmr;
using ftmr::optim_test::crazyflie;
using ftmr::optim_test::table1;

// The inverse dynamics itself is tested in tests/planner/inverse_dynamics_test.cpp.

TEST_CASE("psmp_reference_thrusts: a = 0 is the periodic equilibrium", "[optim][psmp]") {
  // Source: eq. (24)/(B.3): with phi_d = phi_PE constant the inverse dynamics are the PE's.
  const QuadFaultModel q = table1(3);
  const double phi = 0.8;
  const PeriodicEquilibrium pe = periodic_equilibrium(q, phi);
  const PsmpThrustProfile p = psmp_reference_thrusts(q, phi, 0.0);
  REQUIRE(p.ok);
  for (int i = 0; i < 3; ++i) {
    CHECK(p.F_min[i] == Approx(pe.F[i]).epsilon(1e-9));
    CHECK(p.F_max[i] == Approx(pe.F[i]).epsilon(1e-9));
  }
  CHECK(p.r_min == Approx(pe.r).epsilon(1e-9));
  CHECK(p.r_max == Approx(pe.r).epsilon(1e-9));
  CHECK(p.min_margin == Approx(pe.margin).epsilon(1e-9));
  CHECK(p.omega == Approx(pe.psi_dot).epsilon(1e-12));
}

TEST_CASE("psmp_reference_thrusts: converged in the step count", "[optim][psmp]") {
  // Source: independent computation (RK4 with 4x more steps).
  const QuadFaultModel q = table1(3);
  PsmpThrustOptions fine;
  fine.steps_per_period = 1600;
  const PsmpThrustProfile a = psmp_reference_thrusts(q, 0.9, 0.05);
  const PsmpThrustProfile b = psmp_reference_thrusts(q, 0.9, 0.05, fine);
  CHECK(a.min_margin == Approx(b.min_margin).margin(1e-4));
  CHECK_THROWS_WITH(psmp_reference_thrusts(q, 0.9, -0.1), Catch::Contains("a:"));
  PsmpThrustOptions bad;
  bad.periods = 0;
  CHECK_THROWS_WITH(psmp_reference_thrusts(q, 0.9, 0.1, bad), Catch::Contains("periods"));
}

TEST_CASE("psmp_amplitude: the corrected bound (35) and the margin are respected",
          "[optim][psmp]") {
  for (const QuadFaultModel& q : {table1(3), crazyflie(3)}) {
    const PhiPeOptimum opt = optimise_phi_pe(q);
    REQUIRE(opt);
    for (double margin_frac : {0.2, 0.6}) {
      PsmpAmplitudeOptions o;
      o.margin = margin_frac * opt.margin;  // between 0 and the PE margin: attainable
      const PsmpAmplitudeReport r = psmp_amplitude(q, opt.phi_opt, o);
      INFO(r.message);
      REQUIRE(r.status == PsmpAmplitudeStatus::kOk);
      REQUIRE(r.a_bound > 0);
      // (35) holds at a_bound and fails just above it (unless the scan ended at phi_PE).
      CHECK(r.a_bound <= psmp_bound_at(q, opt.phi_opt, r.a_bound) + 1e-12);
      if (r.a_bound < opt.phi_opt - 1e-3)
        CHECK(r.a_bound + 1e-6 > psmp_bound_at(q, opt.phi_opt, r.a_bound + 1e-6));
      CHECK(r.a_margin <= r.a_bound);
      CHECK(r.a_opt == r.a_margin);
      CHECK(r.margin_at_a_margin >= o.margin);
      // Source: independent computation, M_PSMP on a 400-point amplitude grid: every grid
      // amplitude below a_margin keeps the margin; if the margin (not (35)) binds, the first
      // amplitude 1e-5 rad above a_margin violates it.
      for (int k = 1; k <= 400; ++k) {
        const double a = r.a_margin * k / 400.0;
        CHECK(psmp_reference_thrusts(q, opt.phi_opt, a).min_margin >= o.margin - 1e-12);
      }
      if (r.a_margin < r.a_bound - 1e-5) {
        CHECK(psmp_reference_thrusts(q, opt.phi_opt, r.a_margin + 1e-5).min_margin < o.margin);
      }
      // (F.7) and the travel time (hand derivation: T = d / v, v = m g a / (2 k_t cos^2)).
      const double c = std::cos(opt.phi_opt);
      CHECK(r.mean_speed == Approx(q.m * q.g * r.a_opt / (2 * q.kt * c * c)).epsilon(1e-12));
      CHECK(r.travel_time == Approx(o.distance / r.mean_speed).epsilon(1e-12));
    }
  }
}

TEST_CASE("psmp_amplitude: required travel time picks the smallest amplitude", "[optim][psmp]") {
  const QuadFaultModel q = table1(3);
  const PhiPeOptimum opt = optimise_phi_pe(q);
  PsmpAmplitudeOptions o;
  o.margin = 0.5;
  o.distance = 10;
  o.travel_time = 20.0;
  const PsmpAmplitudeReport r = psmp_amplitude(q, opt.phi_opt, o);
  REQUIRE(r.status == PsmpAmplitudeStatus::kOk);
  // Hand derivation: eq. (34) inverted, d / v(a) = T exactly.
  CHECK(r.a_opt == Approx(r.a_required));
  CHECK(r.travel_time == Approx(20.0).epsilon(1e-12));
  CHECK(r.a_opt < r.a_margin);
  CHECK(r.margin_at_a_opt >= r.margin_at_a_margin);  // Remark 5: smaller a, more margin

  o.travel_time = 1e-3;  // would need an enormous amplitude
  const PsmpAmplitudeReport s = psmp_amplitude(q, opt.phi_opt, o);
  CHECK(s.status == PsmpAmplitudeStatus::kTooSlow);
  CHECK(s.a_opt == s.a_margin);
}

TEST_CASE("psmp_amplitude: unattainable margin, invalid phi_PE, bad options", "[optim][psmp]") {
  const QuadFaultModel q = table1(3);
  const PhiPeOptimum opt = optimise_phi_pe(q);
  PsmpAmplitudeOptions o;
  o.margin = opt.margin + 0.1;  // more than the best PE margin (Remark 4 optimum)
  CHECK(psmp_amplitude(q, opt.phi_opt, o).status == PsmpAmplitudeStatus::kMarginUnattainable);
  CHECK(psmp_amplitude(q, opt.range.phi_max + 0.05, {}).status == PsmpAmplitudeStatus::kInvalidPe);
  PsmpAmplitudeOptions bad;
  bad.distance = 0;
  CHECK_THROWS_WITH(psmp_amplitude(q, 0.9, bad), Catch::Contains("distance"));
  bad = PsmpAmplitudeOptions{};
  bad.travel_time = -1.0;
  CHECK_THROWS_WITH(psmp_amplitude(q, 0.9, bad), Catch::Contains("travel_time"));
}
