// Every reported equilibrium of every shipped preset (each single failure, and each pair for the
// hexacopters), of the heavy test quadrotor and of the tilted hexacopter is re-checked two ways:
//   1. by simulation: the open-loop 12-state model (sim/dynamics.hpp, RK4) started on it holds the
//      attitude, the body rates, the altitude and the orbit (eq_test::simulate_on, independent of
//      the module: wrench from core's effectiveness matrix, attitude and orbit velocity derived in
//      the helper);
//   2. by a second method: the exact LP in the thrusts at fixed tilt direction and yaw rate
//      (relaxed_hover_lp), searched over both without any NLP solver (eq_test::lp_search), must
//      reach the NLP optimum (and never beat it: the NLP is a global claim); for the still hover
//      an exact bisection on the margin over the zero-torque polygon (eq_test::still_bisection).
//
// Tolerances. The equilibria are polished to round-off (Newton on (E1)-(E3)); open-loop they are
// unstable or neutrally stable, so the state leaves them at the rate the round-off grows.
// Over 3 periods 2 pi / |Omega| (spinning) or 3 s (still hover): body rates within 1e-6 rad/s,
// attitude within 1e-6 rad, altitude within 1e-6 m, orbit radius within 1e-6 m, mean yaw rate
// within 1e-6 rad/s of Omega. Second method: the spinning search within 1e-6 N below the NLP
// optimum and at most 1e-9 N above it; the still bisection within 1e-6 N.
#include <catch2/catch.hpp>

#include "equilibrium_test_util.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"

using namespace ftmr;
using namespace ftmr::equilibrium;

namespace {

constexpr double kSimTol = 1e-6;

void check_drift(const eq_test::Drift& d) {
  CHECK(d.rate < kSimTol);
  CHECK(d.attitude < kSimTol);
  CHECK(d.altitude < kSimTol);
  CHECK(d.radius < kSimTol);
  CHECK(d.yaw_rate < kSimTol);
}

/// Re-checks every failure set of `size_lo`..`size_hi` rotors.
void recheck(const Airframe& a, int size_lo, int size_hi) {
  const HoverAfterFailureOptions o;
  for (const auto& set : failure_sets(a.num_rotors(), size_hi)) {
    if (static_cast<int>(set.size()) < size_lo) continue;
    const FailureCase c = classify_failure(a, set, o);
    std::string label = a.name + ", failed";
    for (int j : set) label += " " + std::to_string(j + 1);
    INFO(label << ": " << c.verdict_reason);
    if (c.still.exists) {
      INFO("still hover, margin " << *c.still.margin);
      check_drift(eq_test::simulate_on(a, c.still.thrusts, c.still.up, 0.0, 3.0));
    }
    if (c.spinning.exists) {
      INFO("spinning hover, margin " << *c.spinning.margin << ", Omega " << c.spinning.yaw_rate);
      CHECK(c.spinning.solvers_agree);
      const double T = c.spinning.yaw_rate != 0 ? 3 * 2 * eq_test::kPi / std::abs(c.spinning.yaw_rate) : 3.0;
      check_drift(eq_test::simulate_on(a, c.spinning.thrusts, c.spinning.up, c.spinning.yaw_rate, T));
    }
    // Second method, still hover: exact bisection on the margin (2-D zero-torque kernel).
    if (c.still.exists) {
      const double s = eq_test::still_bisection(make_hover_model(a, set));
      INFO("still: bisection " << s << ", NLP " << *c.still.margin);
      REQUIRE(s > -1e299);  // every still hover here has a 2-D zero-torque kernel
      CHECK(std::abs(s - *c.still.margin) <= 1e-6);
    }
    // Second method, spinning hover (also when none exists: the best violation must match).
    if (c.spinning.ipopt.margin) {
      const HoverModel m = make_hover_model(a, set);
      const eq_test::LpSearch s = eq_test::lp_search(m, o.max_rate, o.max_orbit_radius);
      const double nlp = std::max(*c.spinning.ipopt.margin, c.spinning.nlopt.margin.value_or(-1e300));
      INFO("LP search " << s.margin << " at Omega " << s.Omega << ", NLP " << nlp);
      CHECK(s.margin <= nlp + 1e-9);
      CHECK(s.margin >= nlp - 1e-6);
    }
  }
}

}  // namespace

TEST_CASE("re-check: quadrotor_paper", "[equilibrium][recheck]") { recheck(eq_test::preset("quadrotor_paper"), 1, 1); }
TEST_CASE("re-check: quadrotor_paper_x", "[equilibrium][recheck]") { recheck(eq_test::preset("quadrotor_paper_x"), 1, 1); }
TEST_CASE("re-check: crazyflie2x", "[equilibrium][recheck]") { recheck(eq_test::preset("crazyflie2x"), 1, 1); }
TEST_CASE("re-check: mrs_f450", "[equilibrium][recheck]") { recheck(eq_test::preset("mrs_f450"), 1, 1); }
TEST_CASE("re-check: px4_iris", "[equilibrium][recheck]") { recheck(eq_test::preset("px4_iris"), 1, 1); }
TEST_CASE("re-check: rotors_hummingbird", "[equilibrium][recheck]") { recheck(eq_test::preset("rotors_hummingbird"), 1, 1); }
TEST_CASE("re-check: hexacopter_paper, single failures", "[equilibrium][recheck]") {
  recheck(eq_test::preset("hexacopter_paper"), 1, 1);
}
TEST_CASE("re-check: hexacopter_paper, pairs", "[equilibrium][recheck]") { recheck(eq_test::preset("hexacopter_paper"), 2, 2); }
TEST_CASE("re-check: rotors_firefly, single failures", "[equilibrium][recheck]") {
  recheck(eq_test::preset("rotors_firefly"), 1, 1);
}
TEST_CASE("re-check: rotors_firefly, pairs", "[equilibrium][recheck]") { recheck(eq_test::preset("rotors_firefly"), 2, 2); }
TEST_CASE("re-check: heavy test quadrotor", "[equilibrium][recheck]") { recheck(eq_test::heavy_quadrotor(), 1, 1); }
TEST_CASE("re-check: hexacopter tilted to 73 deg", "[equilibrium][recheck]") {
  recheck(with_uniform_tilt(eq_test::preset("hexacopter_paper"), eq_test::rad(73)), 1, 1);
}
