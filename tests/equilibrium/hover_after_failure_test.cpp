// classify_failure: closed forms (Nam et al.'s quadrotor, a rectangle, the standard hexagon), the
// tilted hexacopter of Giribet et al., the heavy test quadrotor, options and failure sets.
#include <catch2/catch.hpp>

#include "equilibrium_test_util.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"
#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "ftmr/core/validation.hpp"

using namespace ftmr;
using namespace ftmr::equilibrium;
using eq_test::rad;

TEST_CASE("failure_sets: singles, then pairs, lexicographic", "[equilibrium]") {
  const auto s = failure_sets(4, 2);
  REQUIRE(s.size() == 4 + 6);
  CHECK(s[0] == std::vector<int>{0});
  CHECK(s[3] == std::vector<int>{3});
  CHECK(s[4] == std::vector<int>{0, 1});
  CHECK(s[9] == std::vector<int>{2, 3});
  CHECK(failure_sets(6, 2).size() == 21);
  CHECK_THROWS_AS(failure_sets(4, 4), std::invalid_argument);
  CHECK_THROWS_AS(failure_sets(4, 0), std::invalid_argument);
}

TEST_CASE("options are validated naming the field", "[equilibrium]") {
  HoverAfterFailureOptions o;
  o.max_rate = 0;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("HoverAfterFailureOptions.max_rate"));
  o = {};
  o.ipopt_starts = o.starts + 1;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("ipopt_starts"));
  o = {};
  o.max_orbit_radius = -1;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("max_orbit_radius"));
  o = {};
  o.kernel.rank_tolerance = 2;  // a nested member: its path
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("HoverAfterFailureOptions.kernel.rank_tolerance"));
  o = {};
  o.yaw_damping_points = 2;  // 0 (off) or >= 3
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("HoverAfterFailureOptions.yaw_damping_points"));
  o = {};
  o.yaw_damping_points = 0;
  CHECK(o.IsValid(nullptr));
  o = {};
  o.yaw_damping_range = 0;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("yaw_damping_range"));
  o = {};
  o.yaw_damping_tolerance = 0.5;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("yaw_damping_tolerance"));
  o = {};
  o.yaw_damping_ipopt_starts = o.yaw_damping_starts + 1;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("yaw_damping_ipopt_starts"));
  CHECK(HoverAfterFailureOptions{}.IsValid(nullptr));
}

TEST_CASE("Nam et al.'s quadrotor: the spinning optimum is optimise-phiPE's, the wider family does not beat it",
          "[equilibrium][quad]") {
  // Reference: optimise_phi_pe (Ipopt + NLopt over theta_PE = 0, Remark 4): Table 1 with R4 lost,
  // phi_PE* = 56.7247 deg, margin 2.2309 N (tests/optim). The general family has one more degree
  // of freedom (theta_PE != 0 splits F1 and F3): by the mirror symmetry R1 <-> R3 the margin is
  // even in theta_PE and min(F_max - F1, F_max - F3) drops at first order, so theta_PE = 0 is the
  // optimum of the wider family too.
  const Airframe a = eq_test::preset("quadrotor_paper");
  const QuadFaultModel q = quad_fault_model(a, 3).model;
  const PhiPeOptimum ref = optimise_phi_pe(q);
  REQUIRE(ref);
  const FailureCase c = classify_failure(a, {3});
  INFO(c.verdict_reason);
  CHECK(c.verdict == Verdict::kSpinning);
  CHECK_FALSE(c.controllable.fault_tolerant);  // 3 columns: never (docs: LP infeasible)
  CHECK_FALSE(c.still.exists);
  REQUIRE(c.spinning.exists);
  CHECK(*c.spinning.margin == Approx(ref.margin).margin(1e-6));
  CHECK(c.spinning.solvers_agree);
  CHECK(c.spinning.disagreement <= 1e-6);
  REQUIRE(c.spinning.theta_pe_zero.applies);
  REQUIRE(c.spinning.theta_pe_zero.margin);
  CHECK(*c.spinning.theta_pe_zero.margin == Approx(ref.margin).margin(1e-9));
  CHECK_FALSE(c.spinning.beats_theta_pe_zero);
  // The optimum is the PE at phi_PE*: tilt = phi_PE*, yaw rate psi_dot_PE, PE thrusts, drag radius.
  CHECK(c.spinning.tilt == Approx(ref.phi_opt).margin(1e-4));
  CHECK(c.spinning.up.x() == Approx(0).margin(1e-4));  // theta_PE = 0
  CHECK(c.spinning.yaw_rate == Approx(ref.pe.psi_dot).epsilon(1e-4));
  CHECK(c.spinning.sense == +1);                       // b > 0: r_PE > 0
  CHECK(c.spinning.body_rate.z() == Approx(ref.pe.r).epsilon(1e-4));
  CHECK(c.spinning.body_rate.y() == Approx(ref.pe.q).epsilon(1e-4));
  CHECK(c.spinning.thrusts[0] == Approx(ref.pe.F[0]).margin(1e-4));
  CHECK(c.spinning.thrusts[1] == Approx(ref.pe.F[1]).margin(1e-4));
  CHECK(c.spinning.thrusts[2] == Approx(ref.pe.F[2]).margin(1e-4));
  CHECK(c.spinning.thrusts[3] == 0);
  CHECK(c.spinning.orbit_radius == Approx(ref.pe.radius_drag).epsilon(1e-3));
  CHECK_FALSE(c.spinning.rate_at_cap);
  CHECK_FALSE(c.spinning.radius_at_cap);
  // The reverse (clockwise) sense has no hover within the rate cap: the next test case proves it;
  // the best sense is the optimum's.
  REQUIRE(c.spinning.margin_ccw);
  CHECK(*c.spinning.margin_ccw == Approx(*c.spinning.margin).margin(1e-12));
  if (c.spinning.margin_cw) CHECK(*c.spinning.margin_cw < 0);
}

TEST_CASE("Nam et al.'s quadrotor, R4 lost: no reverse-sense (clockwise) hover within 50 rad/s (hand proof)",
          "[equilibrium][quad]") {
  // Hand proof (docs/results.md, "Reverse spin sense of Nam et al.'s quadrotor"). Healthy rotors
  // R1 (l, 0, 0) cw, R2 (0, l, 0) ccw, R3 (-l, 0, 0) cw, axes e_z, hubs in the plane of the CoM;
  // per N of thrust A_tau has the columns p_i x e_z + s_i b e_z: R1 (0, -l, b), R2 (l, 0, -b),
  // R3 (0, l, b). I = diag(I_x, I_x, I_z), dI = I_z - I_x > 0, so n x (I n) = dI n_z (n_y, -n_x, 0),
  // and (E1), (E2) of hover_model.hpp read
  //   x:  l F2 = dI Omega^2 n_y n_z          y:  l (F3 - F1) = -dI Omega^2 n_x n_z
  //   z:  b (F1 - F2 + F3) = k_r Omega n_z   (E2):  n_z (F1 + F2 + F3) = m g.
  // A margin >= 0 needs every F_i >= 0, hence F1 + F2 + F3 > 0 and n_z > 0 by (E2). Clockwise,
  // Omega = -w with w > 0: z and (E2) give 2 F2 = m g / n_z + (k_r w / b) n_z, and x gives
  // F2 = dI w^2 n_y n_z / l <= dI w^2 n_z s / l with s = sqrt(1 - n_z^2). Both, times 2 n_z:
  //   m g <= (1 - s^2) (A s - B),   A = 2 dI w^2 / l,   B = k_r w / b,
  // so a clockwise hover with margin >= 0 at rate w needs m g <= h(w) = max_{0<=s<=1} (1 - s^2)(A s - B).
  // (1 - s^2)(A s - B) has its stationary point in s > 0 at s* = (B + sqrt(B^2 + 3 A^2)) / (3 A)
  // (A - 3 A s^2 + 2 B s = 0), the maximum on [0, 1] (it is 0 at s = 1 and -B <= 0 at s = 0). A and B
  // both grow with w, so on an interval [w_a, w_b], h(w) <= max_s (1 - s^2)(A(w_b) s - B(w_a)):
  // a rigorous bound per interval. Below it is < m g on 2000 intervals covering (0, 50] rad/s:
  // no clockwise hover exists within the cap (the root of h(w) = m g is at 57.02 rad/s; with the
  // lower limits of F1 and F3 as well it moves to ~79 rad/s).
  const Airframe a = eq_test::preset("quadrotor_paper");
  const double l = 0.1, b = a.rotors[0].moment_ratio, kr = a.body.drag_yaw, mg = a.weight();
  const double dI = a.body.inertia(2, 2) - a.body.inertia(0, 0);
  REQUIRE(dI > 0);
  auto bound = [&](double w_a, double w_b) {
    const double A = 2 * dI * w_b * w_b / l, B = kr * w_a / b;
    const double s = std::min(1.0, (B + std::sqrt(B * B + 3 * A * A)) / (3 * A));
    return (1 - s * s) * (A * s - B);
  };
  const double cap = HoverAfterFailureOptions{}.max_rate;
  REQUIRE(cap == 50.0);
  double worst = -1e300;
  const int intervals = 2000;
  for (int k = 0; k < intervals; ++k) worst = std::max(worst, bound(cap * k / intervals, cap * (k + 1) / intervals));
  INFO("largest bound on h(w) over (0, 50] rad/s: " << worst << " N, m g = " << mg << " N");
  CHECK(worst < mg);
  // Exact h at the cap (w_a = w_b = 50): about 5.0 N, far below m g = 12.58 N.
  CHECK(bound(cap, cap) < 0.5 * mg);
  // The classifier agrees: no clockwise point with margin >= 0 (a point is reported only if it
  // passes the re-check, so either none, with a reason, or a negative margin).
  const FailureCase c = classify_failure(a, {3});
  INFO(c.spinning.reason_cw);
  if (c.spinning.margin_cw) {
    CHECK(*c.spinning.margin_cw < 0);
  } else {
    CHECK_FALSE(c.spinning.reason_cw.empty());
  }
  // R1 lost (a cw rotor): the same geometry turned by 90 deg (I_x = I_y) with every healthy
  // rotor's spin reversed, i.e. b -> -b: the z row becomes b (F_nb + F_nb' - F_opp) = k_r (-Omega) n_z
  // while x and y depend on Omega^2 only. So the senses swap: counter-clockwise is the reverse
  // one, with no hover within the cap by the same bound.
  const FailureCase c2 = classify_failure(a, {0});
  REQUIRE(c2.spinning.margin_cw);
  CHECK(*c2.spinning.margin_cw == Approx(*c.spinning.margin).margin(1e-6));
  if (c2.spinning.margin_ccw) {
    CHECK(*c2.spinning.margin_ccw < 0);
  } else {
    CHECK_FALSE(c2.spinning.reason_ccw.empty());
  }
}

TEST_CASE("Vertical hexagon losing two opposite rotors: a rectangle, still hover with equal thrusts", "[equilibrium][hexa]") {
  // Hand derivation. hexacopter_paper, rotors 1 (0 deg, CW) and 4 (180 deg, CCW) lost: rotors 2
  // (60 deg, CCW), 3 (120, CW), 5 (240, CW), 6 (300, CCW) at l (cos a, sin a, 0). Per newton:
  //   tau_x = l sin a_i:           ( s,  s, -s, -s) l,   s = sin 60 deg
  //   tau_y = -l cos a_i:          (-1/2, 1/2, 1/2, -1/2) l
  //   tau_z = spin c:              (-1, 1, 1, -1) c
  // tau_y and tau_z are proportional: rank 2, no full attitude control (the positive-kernel test
  // reports rank deficiency). Zero torque: F2 + F3 = F5 + F6 and F2 + F6 = F3 + F5, i.e. F2 = F5,
  // F3 = F6. Thrust is vertical (tilt 0) and sums to m g, so min_i F_i <= m g / 4 and
  // max_i F_i >= m g / 4 with equality only for equal thrusts: the best margin is
  //   min(m g / 4, F_max - m g / 4) = min(3.43, 6.67 - 3.43) = 3.24 N  (m g = 1.4 * 9.8 = 13.72 N).
  const Airframe a = eq_test::preset("hexacopter_paper");
  const FailureCase c = classify_failure(a, {0, 3});
  INFO(c.verdict_reason);
  CHECK(c.verdict == Verdict::kStill);
  CHECK(c.controllable.status == analysis::KernelStatus::kRankDeficient);
  REQUIRE(c.still.exists);
  const double mg = 1.4 * 9.8, Fmax = 6.67;
  CHECK(*c.still.margin == Approx(std::min(mg / 4, Fmax - mg / 4)).margin(1e-9));
  CHECK(*c.still.tilt == Approx(0).margin(1e-9));
  for (int i : {1, 2, 4, 5}) CHECK(c.still.thrusts[i] == Approx(mg / 4).margin(1e-9));
  CHECK(c.still.thrusts[0] == 0);
  CHECK(c.still.thrusts[3] == 0);
  CHECK(c.still.solvers_agree);
}

TEST_CASE("Standard hexagon losing one rotor: still-hover margin exactly 0 (positive-kernel boundary)",
          "[equilibrium][hexa]") {
  // Giribet et al. Sec. III: with vertical rotors the torque map A~_j has rank 3 but no positive
  // kernel vector. Farkas: some y has y^T A~_j >= 0 (not all 0), so y . tau = 0 needs the rotors
  // with (y^T A~_j)_i > 0 at 0 N: here the rotor opposite the lost one (zero_torque_reach in
  // hover_model_test). A zero-torque hover therefore always has a rotor at its lower limit: the
  // still-hover margin is exactly 0 and no full attitude control exists.
  const Airframe a = eq_test::preset("hexacopter_paper");
  for (int j = 0; j < 6; ++j) {
    const FailureCase c = classify_failure(a, {j});
    INFO("rotor " << j + 1 << ": " << c.verdict_reason);
    CHECK(c.verdict == Verdict::kStill);
    CHECK_FALSE(c.controllable.fault_tolerant);
    REQUIRE(c.controllable.kernel_margin);
    CHECK(std::abs(*c.controllable.kernel_margin) < 1e-12);
    REQUIRE(c.still.exists);
    CHECK(*c.still.margin == 0);
    CHECK(c.still.thrusts[(j + 3) % 6] == Approx(0).margin(1e-12));  // the opposite rotor
    CHECK(*c.still.tilt == Approx(0).margin(1e-12));
  }
}

TEST_CASE("Tilted hexacopter (theta = 73 deg, Giribet et al. Example 2): controllable hover after any single failure",
          "[equilibrium][hexa]") {
  // The positive-kernel test passes at 73 deg (tests/analysis); with a positive kernel the
  // zero-torque hover keeps every rotor strictly inside its limits. The thrust of tilted rotors
  // is not along z_B for unequal thrusts: the body tilts a little to keep f vertical. Second
  // method for the still margin: the exact LP at fixed thrust direction (still_hover_lp) at the
  // reported tilt direction reproduces the margin.
  const Airframe a = with_uniform_tilt(eq_test::preset("hexacopter_paper"), rad(73));
  for (int j : {0, 3}) {
    const FailureCase c = classify_failure(a, {j});
    INFO("rotor " << j + 1 << ": " << c.verdict_reason);
    CHECK(c.verdict == Verdict::kControllable);
    CHECK(c.controllable.fault_tolerant);
    CHECK(c.controllable.hover);
    REQUIRE(c.still.exists);
    CHECK(*c.still.margin > 0.5);
    CHECK(c.still.solvers_agree);
    const HoverModel m = make_hover_model(a, {j});
    const MarginLp lp = still_hover_lp(m, c.still.up);
    REQUIRE(lp.status == LpStatus::kOk);
    CHECK(lp.margin == Approx(*c.still.margin).margin(1e-9));
  }
}

TEST_CASE("Heavy quadrotor (2 F_max < m g): a spinning hover, at least the theta_PE = 0 optimum", "[equilibrium][quad]") {
  // tests/planner/data/heavy_quadrotor.toml: PE range [4.84, 38.60] deg, optimum 0.6715 N
  // (tests/optim). The wider family contains it (tilt = phi_PE, theta_PE = 0).
  const Airframe a = eq_test::heavy_quadrotor();
  const FailureCase c = classify_failure(a, {3});
  INFO(c.verdict_reason);
  CHECK(c.verdict == Verdict::kSpinning);
  REQUIRE(c.spinning.exists);
  REQUIRE(c.spinning.theta_pe_zero.margin);
  CHECK(*c.spinning.theta_pe_zero.margin == Approx(0.6715).margin(1e-3));
  CHECK(*c.spinning.margin >= *c.spinning.theta_pe_zero.margin - 1e-6);
  CHECK(c.spinning.solvers_agree);
}

TEST_CASE("No hover at all: the reason names the rotor and its limit", "[equilibrium]") {
  // Table 1 with F_max = 0.45 m g: no PE at any phi_PE (tests/planner), and the wider family
  // cannot do it either: with F2 > 0 lifting, F1 + F3 must still exceed the 2 F_max available
  // (the best found violates a limit).
  Airframe a = eq_test::preset("quadrotor_paper");
  for (Rotor& r : a.rotors) r.command_max = 0.45 * a.weight();
  const FailureCase c = classify_failure(a, {3});
  CHECK(c.verdict == Verdict::kNone);
  CHECK_FALSE(c.spinning.exists);
  CHECK_FALSE(c.spinning.margin);
  CHECK(c.spinning.reason.find("rotor") != std::string::npos);
  CHECK(c.spinning.reason.find("limits") != std::string::npos);
  CHECK(c.still.reason.find("full column rank") != std::string::npos);
  CHECK(c.verdict_reason.find("no spinning hover") != std::string::npos);
  CHECK(c.spinning.theta_pe_zero.applies);
  CHECK_FALSE(c.spinning.theta_pe_zero.margin);
}

TEST_CASE("No yaw drag, I_x = I_y, '+' quadrotor (rotors_hummingbird): margin F_max / 3 in closed form", "[equilibrium][quad]") {
  // Hand derivation in Nam et al.'s frame (R4 lost, R2 opposite, R1/R3 its neighbours), k_r = 0,
  // I = diag(I_x, I_x, I_z), vertical rotors, arm l. (E1) with n x I n = (I_z - I_x) n_z (n_y, -n_x, 0):
  //   l F2 = Omega^2 dI n_z n_y,   l (F3 - F1) = -Omega^2 dI n_z n_x,   b (F1 - F2 + F3) = 0,
  // and (E2) n_z (F1 + F2 + F3) = m g. So F2 = F1 + F3 = m g / (2 n_z), and the margin is largest
  // with F1 = F3 = F2 / 2: min(F2 / 2, F_max - F2), balanced at F2 = 2 F_max / 3 if
  // n_z = 3 m g / (4 F_max) <= 1. rotors_hummingbird: m g = 0.68 * 9.81 = 6.6708 N,
  // F_max = 6.00318901352 N: n_z = 0.83339, tilt 33.53 deg, margin F_max / 3 = 2.001063 N, and
  // (n_x = 0) Omega^2 = l F2 / (dI n_z n_y) with l = 0.17 m, dI = 0.012 - 0.007 kg m^2.
  const Airframe a = eq_test::preset("rotors_hummingbird");
  const double mg = 0.68 * 9.81, F = 6.00318901352, nz = 3 * mg / (4 * F), ny = std::sqrt(1 - nz * nz);
  const double Om = std::sqrt(0.17 * (2 * F / 3) / (0.005 * nz * ny));
  for (int j = 0; j < 4; ++j) {
    const FailureCase c = classify_failure(a, {j});
    INFO("rotor " << j + 1 << ": " << c.verdict_reason);
    CHECK(c.verdict == Verdict::kSpinning);
    REQUIRE(c.spinning.exists);
    CHECK(*c.spinning.margin == Approx(F / 3).margin(1e-6));
    CHECK(c.spinning.tilt == Approx(std::acos(nz)).margin(1e-5));
    CHECK(std::abs(c.spinning.yaw_rate) == Approx(Om).epsilon(1e-5));
    CHECK(c.spinning.thrusts[(j + 2) % 4] == Approx(2 * F / 3).margin(1e-6));  // the opposite rotor
    CHECK_FALSE(c.spinning.rate_at_cap);
  }
}

TEST_CASE("No yaw drag, F_max < m g / 2 (px4_iris): no hover at any spin rate", "[equilibrium][quad]") {
  // The same balance as above (k_r = 0: the opposite rotor cancels the neighbours' reaction
  // torque) needs the rotor opposite the lost one at F2 >= m g / (2 n_z) >= m g / 2 = 7.3575 N,
  // above F_max = 7.0664 N, at every tilt and rate. (The arms are asymmetric and the hubs 2.3 cm
  // above the CoM, so this is the limit, not the exact figure: the best found must be below
  // F_max - m g / 2 = -0.2911 N plus a little.)
  const Airframe a = eq_test::preset("px4_iris");
  for (int j = 0; j < 4; ++j) {
    const FailureCase c = classify_failure(a, {j});
    INFO("rotor " << j + 1 << ": " << c.verdict_reason);
    CHECK(c.verdict == Verdict::kNone);
    REQUIRE(c.spinning.ipopt.margin);
    CHECK(*c.spinning.ipopt.margin < 0);
    CHECK(*c.spinning.ipopt.margin < 7.0664 - 1.5 * 9.81 / 2 + 0.01);
  }
}

TEST_CASE("What decides a spinning margin: a figure labelled as a cap's changes with the cap, a vehicle's does not",
          "[equilibrium][caps]") {
  // Independent check of decided_by: re-classify with the cap doubled. A margin decided by the
  // rate cap must change (the optimum sits on an active constraint that was moved); one decided by
  // the vehicle must not (the optimum is interior to the caps, so widening them keeps it).
  // crazyflie2x (no yaw drag): margin grows with the spin rate toward F_max - m g / 2 (docs/results.md);
  // quadrotor_paper: the PE at 11.10 rad/s (k_r = 0.02), far inside the caps.
  HoverAfterFailureOptions wide;
  wide.max_rate = 100;
  wide.yaw_damping_points = 0;
  {
    const Airframe a = eq_test::preset("crazyflie2x");
    const FailureCase c = classify_failure(a, {0});
    INFO(c.verdict_reason);
    REQUIRE(c.spinning.exists);
    CHECK(c.spinning.rate_at_cap);
    CHECK(c.spinning.decided_by == SpinLimit::kRateCap);
    CHECK(c.verdict_reason.find("decided by the rate cap") != std::string::npos);
    CHECK(c.verdict_reason.find("--max-rate") != std::string::npos);
    const FailureCase w = classify_failure(a, {0}, wide);
    REQUIRE(w.spinning.margin);
    CHECK(*w.spinning.margin > *c.spinning.margin + 1e-6);
  }
  {
    const Airframe a = eq_test::preset("quadrotor_paper");
    const FailureCase c = classify_failure(a, {3});
    CHECK(c.spinning.decided_by == SpinLimit::kVehicle);
    CHECK(c.verdict_reason.find("decided by") == std::string::npos);
    const FailureCase w = classify_failure(a, {3}, wide);
    REQUIRE(w.spinning.margin);
    CHECK(*w.spinning.margin == Approx(*c.spinning.margin).margin(1e-6));
    // It has yaw damping: no study, and the reason says why.
    CHECK_FALSE(c.spinning.yaw_damping.computed);
    CHECK(c.spinning.yaw_damping.reason.find("drag_yaw") != std::string::npos);
  }
  {
    // px4_iris: no hover; its best point is on the rate cap, and both flags say so.
    const FailureCase c = classify_failure(eq_test::preset("px4_iris"), {0}, [] {
      HoverAfterFailureOptions o;
      o.yaw_damping_points = 0;
      return o;
    }());
    CHECK(c.verdict == Verdict::kNone);
    CHECK(c.spinning.rate_at_cap);
    CHECK(c.spinning.decided_by == SpinLimit::kRateCap);
    CHECK(c.verdict_reason.find("--max-rate") != std::string::npos);
    CHECK(c.spinning.yaw_damping.reason.find("yaw_damping_points = 0") != std::string::npos);
  }
  {
    // hexacopter_paper, rotors 1 and 4 lost: the rectangle (test above), upright with equal thrusts;
    // n = e_z and I diagonal give n x (I n) = 0 and k_r = 0, so (E1)-(E3) do not depend on Omega:
    // any rate gives the same hover and no cap decides, wherever the solver left Omega.
    const FailureCase c = classify_failure(eq_test::preset("hexacopter_paper"), {0, 3});
    CHECK(c.spinning.decided_by == SpinLimit::kVehicle);
    // The verdict is still: the yaw-damping study does not apply.
    CHECK(c.verdict == Verdict::kStill);
    CHECK_FALSE(c.spinning.yaw_damping.computed);
    CHECK(c.spinning.yaw_damping.reason.find("still") != std::string::npos);
  }
}

TEST_CASE("Yaw-damping study, x500_gz without its rotor drag: the least k_r checked by independent classifications",
          "[equilibrium][yaw_damping]") {
  // x500_gz with its rotor drag removed (the preset as imported before the SDF drag terms were
  // read): drag_yaw = 0 and no rotor drag, so after any single failure no spinning hover
  // (docs/results.md, best -1.275 N on the rate cap), while with the yaw damping that the Gazebo
  // model's rotor drag amounts to, k_r ~ 0.0128 N m s/rad (docs/rotor-drag.md), one exists. So the least damping is in
  // (0, 0.0128). Independent check of the reported value k*: classify_failure (the full
  // classification: default starts, Ipopt) with body drag_yaw set to 1.05 k* finds a spinning
  // hover with margin > 0, with 0.95 k* none (margin < 0); and the margin at k* is within the
  // study's stop tolerance of 0 (kYawDampingMarginTolerance * F_max) or its bracket is narrower
  // than yaw_damping_tolerance * K. By the symmetry of the airframe (rotors at (+-0.174, +-0.174,
  // 0.06) m, equal limits, spins ccw ccw cw cw on the two diagonals, I_x = I_y), a 90 deg turn
  // about z_B combined with the mirror y -> -y maps each single failure onto another, so all four
  // least dampings are the same number r: each case's final bracket (bracket_below, k*] contains
  // r, so the four brackets must overlap.
  Airframe a = eq_test::preset("x500_gz");
  for (Rotor& r : a.rotors) r.drag_coefficient = r.rolling_moment_coefficient = 0;
  REQUIRE(a.body.drag_yaw == 0);
  REQUIRE_FALSE(a.has_rotor_drag());
  const HoverAfterFailureOptions o;
  std::vector<double> mins, belows;
  for (int j = 0; j < 4; ++j) {
    const FailureCase c = classify_failure(a, {j});
    const YawDampingStudy& y = c.spinning.yaw_damping;
    INFO("rotor " << j + 1 << ": " << c.verdict_reason << " | " << y.reason << " | " << y.min_reason);
    CHECK(c.verdict == Verdict::kNone);
    REQUIRE(y.computed);
    REQUIRE(y.sweep.size() == static_cast<size_t>(o.yaw_damping_points));
    CHECK(y.sweep.front().yaw_damping == 0);
    CHECK(y.sweep.back().yaw_damping == Approx(y.range_max).epsilon(1e-12));
    // K = 4 k_ref, k_ref = m g max|A_tau[z, i]| / max_rate = 19.62 * 0.016 / 50 (vertical rotors: the
    // yaw torque per N is the moment ratio).
    CHECK(y.reference == Approx(19.62 * 0.016 / 50).epsilon(1e-12));
    CHECK(y.range_max == Approx(4 * y.reference).epsilon(1e-12));
    // The first sweep point is the classification itself (k_r = 0).
    REQUIRE(y.sweep.front().margin);
    CHECK_FALSE(y.sweep.front().exists);
    REQUIRE(y.min_yaw_damping);
    REQUIRE(y.margin_at_min);
    REQUIRE(y.bracket_below);
    const double k = *y.min_yaw_damping;
    CHECK(k > 0);
    CHECK(k < 0.0128);
    CHECK(*y.bracket_below < k);
    CHECK(*y.margin_at_min >= 0);
    CHECK((*y.margin_at_min <= y.margin_tolerance || k - *y.bracket_below <= o.yaw_damping_tolerance * y.range_max));
    CHECK(y.margin_tolerance == Approx(1e-3 * 8.54858).epsilon(1e-12));
    CHECK(c.verdict_reason.find("k_r >= ") != std::string::npos);
    mins.push_back(k);
    belows.push_back(*y.bracket_below);
    if (j == 0) {
      Airframe above = a, below = a;
      above.body.drag_yaw = 1.05 * k;
      below.body.drag_yaw = 0.95 * k;
      const FailureCase ca = classify_failure(above, {0}), cb = classify_failure(below, {0});
      INFO(ca.verdict_reason << " | " << cb.verdict_reason);
      CHECK(ca.verdict == Verdict::kSpinning);
      REQUIRE(ca.spinning.margin);
      CHECK(*ca.spinning.margin > 0);
      CHECK(cb.verdict == Verdict::kNone);
      REQUIRE(cb.spinning.ipopt.margin);
      CHECK(*cb.spinning.ipopt.margin < 0);
      // With drag_yaw set the airframe has damping: no study.
      CHECK_FALSE(ca.spinning.yaw_damping.computed);
      // At the Gazebo model's rotor-drag damping, 0.0128 N m s/rad (docs/rotor-drag.md), a hover off the caps.
      Airframe gz = a;
      gz.body.drag_yaw = 0.0128;
      const FailureCase cg = classify_failure(gz, {0});
      CHECK(cg.verdict == Verdict::kSpinning);
      CHECK_FALSE(cg.spinning.rate_at_cap);
      CHECK(cg.spinning.decided_by == SpinLimit::kVehicle);
    }
  }
  REQUIRE(mins.size() == 4);
  CHECK(*std::max_element(belows.begin(), belows.end()) < *std::min_element(mins.begin(), mins.end()));
}

TEST_CASE("Yaw-damping study: 0 when a hover exists without damping, null with a reason when none does in range",
          "[equilibrium][yaw_damping]") {
  // rotors_hummingbird: spinning hover with k_r = 0 in closed form (F_max / 3, test above), so the
  // least damping is 0 and the first sweep point is that hover.
  HoverAfterFailureOptions o;
  o.yaw_damping_points = 3;
  const YawDampingStudy h = yaw_damping_study(eq_test::preset("rotors_hummingbird"), {0}, o);
  REQUIRE(h.computed);
  REQUIRE(h.min_yaw_damping);
  CHECK(*h.min_yaw_damping == 0);
  REQUIRE(h.margin_at_min);
  CHECK(*h.margin_at_min == Approx(6.00318901352 / 3).margin(1e-6));
  // Table 1 with F_max = 0.3 m g: (E2) n_z (F1 + F2 + F3) = m g with n_z <= 1 needs a total
  // thrust >= m g > 3 F_max, whatever the yaw balance, i.e. for every k_r: no sweep point has a hover.
  Airframe a = eq_test::preset("quadrotor_paper");
  for (Rotor& r : a.rotors) r.command_max = 0.3 * a.weight();
  const YawDampingStudy n = yaw_damping_study(a, {3}, o);
  REQUIRE(n.computed);
  CHECK_FALSE(n.min_yaw_damping);
  CHECK(n.min_reason.find("no spinning hover with margin >= 0") != std::string::npos);
  for (const YawDampingPoint& p : n.sweep) CHECK_FALSE(p.exists);
  // Off: not computed, with the reason.
  o.yaw_damping_points = 0;
  const YawDampingStudy off = yaw_damping_study(a, {3}, o);
  CHECK_FALSE(off.computed);
  CHECK(off.reason.find("yaw_damping_points = 0") != std::string::npos);
}
