// Robustness of controllable / still verdicts to geometry error (equilibrium/verdict_robustness.hpp,
// docs/verdict-robustness.md): the regular hexagon and a millimetre offset derived by hand, the
// certified worst case against an independent still-margin computation on sampled geometries, the
// Typhoon-like vehicle, the survival classes.
#include <catch2/catch.hpp>

#include <Eigen/SVD>
#include <random>

#include "equilibrium_test_util.hpp"
#include "ftmr/core/validation.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"
#include "ftmr/equilibrium/verdict_robustness.hpp"

using namespace ftmr;
using namespace ftmr::equilibrium;

namespace {

Airframe typhoon_like() { return load_airframe(std::string(FTMR_TEST_DIR) + "/data/typhoon_like.toml"); }

/// Independent still-hover margin of an airframe with `failed` lost when 5 rotors stay healthy
/// (not the library's LP or NLP): the zero-torque thrusts form the 2-D kernel of the 3 x 5 torque
/// map, written out here from p x a + s c a; each kernel direction w(theta) = N (cos theta,
/// sin theta) scaled to |A_f F| = m g is a still hover, so the still margin is the maximum over
/// theta of min_i min(F_i - F_lo,i, F_hi,i - F_i): a scan of 20000 angles, then golden-section
/// refinement around the best. Can be negative (every still hover violates a limit).
double still_margin_scan(const Airframe& a, const std::vector<int>& failed) {
  std::vector<int> h;
  for (int i = 0; i < a.num_rotors(); ++i)
    if (std::find(failed.begin(), failed.end(), i) == failed.end()) h.push_back(i);
  REQUIRE(h.size() == 5);
  Eigen::MatrixXd At(3, 5), Af(3, 5);
  Eigen::VectorXd lo(5), hi(5);
  for (int c = 0; c < 5; ++c) {
    const Rotor& r = a.rotors[static_cast<size_t>(h[static_cast<size_t>(c)])];
    const Vec3 ax = r.axis_B.normalized();
    At.col(c) = r.position_B.cross(ax) + (r.spin == Spin::kCW ? 1.0 : -1.0) * r.moment_ratio * ax;
    Af.col(c) = ax;
    lo[c] = r.thrust_coefficient * r.command_min;
    hi[c] = r.thrust_coefficient * r.command_max;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(At, Eigen::ComputeFullV);
  const Eigen::MatrixXd N = svd.matrixV().rightCols(2);
  const double mg = a.body.mass * a.body.gravity;
  auto margin = [&](double th) {
    Eigen::VectorXd F = N * Eigen::Vector2d(std::cos(th), std::sin(th));
    const double f = (Af * F).norm();
    if (!(f > 0)) return -1e300;
    F *= mg / f;
    return std::min((F - lo).minCoeff(), (hi - F).minCoeff());
  };
  const int M = 20000;
  double best = -1e300, bt = 0;
  for (int k = 0; k < M; ++k) {
    const double th = 2 * eq_test::kPi * k / M, v = margin(th);
    if (v > best) {
      best = v;
      bt = th;
    }
  }
  const double step = 2 * eq_test::kPi / M;
  double lo_t = bt - step, hi_t = bt + step;
  for (int it = 0; it < 100; ++it) {  // golden section (the margin is concave near its maximum)
    const double c = hi_t - 0.618033988749895 * (hi_t - lo_t), d = lo_t + 0.618033988749895 * (hi_t - lo_t);
    if (margin(c) > margin(d)) hi_t = d;
    else lo_t = c;
  }
  return std::max(best, margin(0.5 * (lo_t + hi_t)));
}

/// The box of docs/verdict-robustness.md §1 for VERTICAL axes, written out independently of
/// perturbed_airframe: u1 = a x e_x = e_y, u2 = a x u1 = -e_x (for a = e_z the least aligned
/// coordinate axis is x, the first of the tie x, y). xi in [-1, 1]^(5 per healthy rotor).
Airframe perturb_vertical(const Airframe& a, const std::vector<int>& healthy, const Eigen::VectorXd& xi, double dp,
                          double da) {
  Airframe out = a;
  const double T = std::tan(da);
  for (size_t r = 0; r < healthy.size(); ++r) {
    Rotor& rot = out.rotors[static_cast<size_t>(healthy[r])];
    REQUIRE(rot.axis_B.isApprox(Vec3::UnitZ()));
    const Eigen::Index b = static_cast<Eigen::Index>(5 * r);
    rot.position_B += dp * Vec3(xi[b], xi[b + 1], xi[b + 2]);
    rot.axis_B = (Vec3::UnitZ() + T * xi[b + 3] * Vec3::UnitY() - T * xi[b + 4] * Vec3::UnitX()).normalized();
  }
  return out;
}

std::vector<int> healthy_of(int n, const std::vector<int>& failed) {
  std::vector<int> h;
  for (int i = 0; i < n; ++i)
    if (std::find(failed.begin(), failed.end(), i) == failed.end()) h.push_back(i);
  return h;
}

/// Samples the box (vertices and interior points, an RNG of its own) with the independent margin
/// and checks that none goes below the certified worst case; returns the smallest sampled margin.
double sampled_minimum(const Airframe& a, const std::vector<int>& failed, const VerdictRobustness& r, int vertices,
                       int interior) {
  const std::vector<int> h = healthy_of(a.num_rotors(), failed);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  double smallest = 1e300;
  for (int s = 0; s < vertices + interior; ++s) {
    Eigen::VectorXd xi(5 * static_cast<Eigen::Index>(h.size()));
    for (Eigen::Index k = 0; k < xi.size(); ++k) xi[k] = s < vertices ? (U(rng) < 0 ? -1.0 : 1.0) : U(rng);
    const double v = still_margin_scan(perturb_vertical(a, h, xi, r.position_error, r.axis_error), failed);
    CHECK(v >= *r.worst_case_margin - 1e-9);
    smallest = std::min(smallest, v);
  }
  return smallest;
}

/// The found geometry, rebuilt from found_offsets with the independent construction.
Airframe found_geometry(const Airframe& a, const VerdictRobustness& r) {
  Airframe out = a;
  for (size_t k = 0; k < r.healthy.size(); ++k) {
    Rotor& rot = out.rotors[static_cast<size_t>(r.healthy[k])];
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    rot.position_B += Vec3(r.found_offsets(i, 0), r.found_offsets(i, 1), r.found_offsets(i, 2));
    rot.axis_B = (Vec3::UnitZ() + r.found_offsets(i, 3) * Vec3::UnitY() - r.found_offsets(i, 4) * Vec3::UnitX()).normalized();
  }
  return out;
}

// hexacopter_paper (data/airframes/hexacopter_paper.toml, Giribet et al. Table I): l = 0.275 m,
// F_hi = k_f x 100 % = 0.0667 x 100 = 6.67 N, m g = 1.4 x 9.8 = 13.72 N.
constexpr double kL = 0.275, kFhi = 6.67;

}  // namespace

TEST_CASE("regular hexagon, rotor 1 lost: rotor 4's thrust is forced to 0, margin 0, boundary", "[equilibrium][robustness]") {
  // Hand (docs/verdict-robustness.md §8): with vertical axes n = e_z; tau_y (sum of x_i F_i, / (l/2))
  // gives F2 - F3 - 2 F4 - F5 + F6 = 0 and tau_z gives F3 + F5 = F2 + F4 + F6, so -3 F4 = 0: every
  // still hover has F4 = 0 = F_lo, the margin is exactly 0.
  const Airframe a = eq_test::preset("hexacopter_paper");
  const FailureCase c = classify_failure(a, {0});
  INFO(c.verdict_reason);
  REQUIRE(c.verdict == Verdict::kStill);
  REQUIRE(c.still.margin);
  CHECK(*c.still.margin == 0.0);  // the library rounds |margin| <= 1e-9 F_hi to 0
  CHECK(std::abs(c.still.thrusts[3]) <= 1e-9);
  CHECK(still_margin_scan(a, {0}) == Approx(0.0).margin(1e-9));  // independent: the kernel scan
  // Threshold: 1 % (the default fraction) of F_hi = 6.67 N -> 0.0667 N; margin 0 <= it: boundary.
  const double thr = survival_threshold(a, VerdictRobustnessOptions{});
  CHECK(thr == Approx(0.0667).epsilon(1e-12));
  CHECK(survival_class(c, thr) == Survival::kBoundary);
  // Fragile too: moving rotor 2 backward (next test case, eps < 0) loses the still hover, and the
  // search finds such a geometry (found margin < 0: proven lost).
  REQUIRE(c.robustness.analysed);
  CHECK(c.robustness.fragile);
  CHECK(c.robustness.lost_at_found);
  REQUIRE(c.robustness.worst_case_margin);
  CHECK(*c.robustness.worst_case_margin < 0);
}

TEST_CASE("regular hexagon with rotor 2 moved eps along x: margin 2 eps F_hi / (3 (l + eps)) by hand",
          "[equilibrium][robustness]") {
  // Hand (docs/verdict-robustness.md §8): x_2 = l/2 + eps, e = eps / l. tau_y becomes
  // (1 + 2e) F2 - F3 - 2 F4 - F5 + F6 = 0 and with tau_z: F4 = (2e/3) F2. With a = F2 and
  // m g / 2 = 6.86 N: F = (a, mg/2 - a(1 + e/3), (2e/3) a, a (1 + e/3), mg/2 - a(1 + 2e/3)). For
  // eps > 0 the margin is where F4 = (2e/3) a (rising) meets F_hi - F5 = F_hi - a(1 + e/3)
  // (falling): a* = F_hi / (1 + e), margin = (2e/3) a* = 2 eps F_hi / (3 (l + eps)); at a* every
  // other limit is farther (F3, F6 ~ 0.2 N, F_hi - F2 = e a*). Positive kernel + positive margin:
  // controllable. eps = 1 mm: 0.0161111 N; 3 mm: 0.0479856 N.
  for (double eps : {0.001, 0.003}) {
    Airframe a = eq_test::preset("hexacopter_paper");
    a.rotors[1].position_B.x() += eps;
    const double hand = 2 * eps * kFhi / (3 * (kL + eps));
    const FailureCase c = classify_failure(a, {0});
    INFO("eps = " << eps << ": " << c.verdict_reason);
    CHECK(c.verdict == Verdict::kControllable);
    REQUIRE(c.still.margin);
    // Tolerance 1e-9 N: the still hover of parallel axes is the exact LP (round-off only).
    CHECK(*c.still.margin == Approx(hand).margin(1e-9));
    CHECK(c.still.thrusts[1] == Approx(kFhi / (1 + eps / kL)).margin(1e-9));  // a* = F_hi / (1 + e)
    CHECK(c.still.thrusts[3] == Approx(hand).margin(1e-9));                   // F4 = (2e/3) a*
    CHECK(still_margin_scan(a, {0}) == Approx(hand).margin(1e-9));            // independent
    // The relaxation LP is exact for vertical axes and position errors (doc §5).
    const std::optional<double> ub = still_margin_upper_bound(make_hover_model(a, {0}), Vec3::UnitZ());
    REQUIRE(ub);
    CHECK(*ub == Approx(hand).margin(1e-9));
  }
  // eps < 0: F4 = (2e/3) F2 < 0 for F2 > 0 (and F2 < 0 otherwise): no still hover at all.
  Airframe back = eq_test::preset("hexacopter_paper");
  back.rotors[1].position_B.x() -= 0.001;
  const FailureCase c = classify_failure(back, {0});
  CHECK_FALSE(c.still.exists);
  CHECK((c.verdict == Verdict::kSpinning || c.verdict == Verdict::kNone));
  CHECK(still_margin_scan(back, {0}) < 0);
  CHECK_FALSE(c.robustness.analysed);  // spinning / none: not analysed
}

TEST_CASE("the certified worst case is never undercut by sampled geometries, and the found one comes close",
          "[equilibrium][robustness]") {
  // Independent computation: still_margin_scan on geometries of the same box (docs §1) sampled with
  // an RNG of the test (box vertices and interior points); the worst-case margin is a certified
  // lower bound (doc §4), so no sample may go below it. The found geometry's margin (scan) must not
  // exceed found_margin (an upper bound, doc §5). How close the bound is: the gap between the
  // certified worst case and the best counterexample is reported and bounded below.
  struct Case {
    const char* what;
    Airframe a;
    std::vector<int> failed;
  };
  Airframe plus1 = eq_test::preset("hexacopter_paper");
  plus1.rotors[1].position_B.x() += 0.001;
  const std::vector<Case> cases = {{"regular hexagon, R1 lost", eq_test::preset("hexacopter_paper"), {0}},
                                   {"hexagon with rotor 2 moved +1 mm, R1 lost", plus1, {0}},
                                   {"typhoon_like, R1 lost", typhoon_like(), {0}},
                                   {"typhoon_like, R3 lost", typhoon_like(), {2}}};
  for (const Case& k : cases) {
    const FailureCase c = classify_failure(k.a, k.failed);
    const VerdictRobustness& r = c.robustness;
    INFO(k.what << ": " << c.verdict_reason << " / " << r.reason);
    REQUIRE(r.analysed);
    REQUIRE(r.worst_case_margin);
    REQUIRE(r.found_margin);
    CHECK(*r.found_margin >= *r.worst_case_margin);
    CHECK(*r.first_order_margin >= *r.worst_case_margin);
    CHECK(*r.remainder >= 0);
    const double smallest = sampled_minimum(k.a, k.failed, r, 60, 60);
    const double at_found = still_margin_scan(found_geometry(k.a, r), k.failed);
    CHECK(at_found <= *r.found_margin + 1e-9);
    CHECK(at_found >= *r.worst_case_margin - 1e-9);
    const double drop = *r.nominal_margin - *r.worst_case_margin;
    WARN(k.what << ": nominal " << *r.nominal_margin << " N, certified worst case " << *r.worst_case_margin
                << " N (first order " << *r.first_order_margin << ", remainder " << *r.remainder << "), found "
                << *r.found_margin << " N (scan there " << at_found << "), smallest sampled " << smallest << " N");
    // Close: the best counterexample (found, or the samples) recovers at least 70 % of the certified
    // drop nominal -> worst case.
    CHECK(*r.nominal_margin - std::min(at_found, smallest) >= 0.7 * drop);
  }
}

TEST_CASE("typhoon_like: controllable after every single failure with 0.04-0.13 N, every verdict fragile",
          "[equilibrium][robustness]") {
  // Expected (the Typhoon H480 imported from its Gazebo model): controllable after every
  // single failure with 0.04-0.13 N of margin (0.2-0.7 % of F_hi = 19.234305 N), only because the
  // CAD rotor positions are <= 2.9 mm off a regular hexagon; tests/equilibrium/data/typhoon_like.toml
  // is that model (README.md beside it). With the default box (5 mm, 1 deg) the regular-hexagon
  // mechanism of §8 (a few mm decide the sign of the forced rotor's thrust) loses each verdict:
  // fragile, and the search finds a geometry where it is lost. The margin is below 1 % of F_hi
  // (0.192 N): the headline class is boundary.
  const Airframe a = typhoon_like();
  const double thr = survival_threshold(a, VerdictRobustnessOptions{});
  CHECK(thr == Approx(0.19234305).epsilon(1e-12));  // 1 % of 19.234305 N
  for (int j = 0; j < 6; ++j) {
    const FailureCase c = classify_failure(a, {j});
    INFO("rotor " << j + 1 << " lost: " << c.verdict_reason);
    CHECK(c.verdict == Verdict::kControllable);
    REQUIRE(c.still.margin);
    CHECK(*c.still.margin >= 0.03);
    CHECK(*c.still.margin <= 0.14);
    CHECK(c.robustness.fragile);
    CHECK(c.robustness.lost_at_found);
    CHECK(survival_class(c, thr) == Survival::kBoundary);
    WARN("typhoon_like R" << j + 1 << ": margin " << *c.still.margin << " N, worst case >= "
                          << c.robustness.worst_case_margin.value_or(-999) << " N, found <= "
                          << c.robustness.found_margin.value_or(-999) << " N");
  }
}

TEST_CASE("the regular hexagon's opposite pair: still with 3.24 N, but only on the exact rectangle (fragile)",
          "[equilibrium][robustness]") {
  // Expected: rotors 1 and 4 lost, the four others form a rectangle symmetric about the CoM, each
  // carries m g / 4 at the still hover: margin F_hi - m g / 4 = 6.67 - 13.72 / 4 = 3.24 N (the
  // rectangle of hover_after_failure_test.cpp; docs/results.md: opposite pairs 3.24 N).
  // Hand (docs/verdict-robustness.md §6): with rotors 2, 3, 5, 6 at x = l/2, -l/2, -l/2, l/2 and
  // spins -, +, +, -, tau_y (x_i F_i) and tau_z are proportional: F2 - F3 - F5 + F6 = 0 both. Move
  // rotor 2 by eps along x: (1 + 2e) F2 - F3 - F5 + F6 = 0 and -F2 + F3 + F5 - F6 = 0 give F2 = 0;
  // tau_x (F2 + F3 = F5 + F6) and tau_z then give F5 = 0, F3 = F6 = m g / 2 = 6.86 N > 6.67 N: the
  // only zero-torque thrusts with |f| = m g have margin min(0, 6.67 - 6.86) = -0.19 N, for any eps.
  const Airframe a = eq_test::preset("hexacopter_paper");
  const FailureCase c = classify_failure(a, {0, 3});
  INFO(c.verdict_reason << " / " << c.robustness.reason);
  REQUIRE(c.still.margin);
  CHECK(*c.still.margin == Approx(kFhi - 1.4 * 9.8 / 4).margin(1e-9));
  for (double eps : {0.001, -0.001, 1e-5}) {
    Airframe b = a;
    b.rotors[1].position_B.x() += eps;
    const FailureCase cb = classify_failure(b, {0, 3});
    INFO("eps = " << eps << ": " << cb.verdict_reason);
    CHECK_FALSE(cb.still.exists);
    // The relaxation LP is exact here (vertical axes, positions only; 1-D zero-torque kernel).
    const std::optional<double> ub = still_margin_upper_bound(make_hover_model(b, {0, 3}), Vec3::UnitZ());
    REQUIRE(ub);
    CHECK(*ub == Approx(kFhi - 1.4 * 9.8 / 2).margin(1e-9));  // 6.67 - 6.86 = -0.19 N
  }
  // The library cannot certify it (E is rank deficient, doc §6) and finds a geometry that loses it.
  CHECK(c.robustness.analysed);
  CHECK_FALSE(c.robustness.worst_case_margin);
  CHECK(c.robustness.fragile);
  CHECK(c.robustness.lost_at_found);
  REQUIRE(c.robustness.found_margin);
  CHECK(*c.robustness.found_margin < 0);
  // Margin 3.24 N > 0.0667 N but fragile: the headline counts it as fragile, not survived.
  CHECK(survival_class(c, survival_threshold(a, {})) == Survival::kFragile);
}

TEST_CASE("a zero box: the worst case is the nominal margin", "[equilibrium][robustness]") {
  // With delta_p = delta_a = 0 every generator and every remainder term is 0 (docs §3-§4), so the
  // certified worst case equals the nominal margin (hand: 2 eps F_hi / (3 (l + eps)), eps = 1 mm).
  Airframe a = eq_test::preset("hexacopter_paper");
  a.rotors[1].position_B.x() += 0.001;
  HoverAfterFailureOptions o;
  o.robustness.position_error = 0;
  o.robustness.axis_error = 0;
  const FailureCase c = classify_failure(a, {0}, o);
  REQUIRE(c.robustness.worst_case_margin);
  CHECK(*c.robustness.worst_case_margin == Approx(2 * 0.001 * kFhi / (3 * (kL + 0.001))).margin(1e-9));
  CHECK_FALSE(c.robustness.fragile);
  // The regular hexagon (margin 0, first test case) in a zero box: worst case 0 up to round-off,
  // still guaranteed (the box holds only the nominal geometry): not fragile.
  const FailureCase r = classify_failure(eq_test::preset("hexacopter_paper"), {0}, o);
  REQUIRE(r.robustness.worst_case_margin);
  CHECK(*r.robustness.worst_case_margin == Approx(0.0).margin(1e-9));
  CHECK_FALSE(r.robustness.fragile);
}

TEST_CASE("robustness options are validated naming the field, disabled means not analysed", "[equilibrium][robustness]") {
  HoverAfterFailureOptions o;
  o.robustness.position_error = -1e-3;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"),
                    Catch::Contains("HoverAfterFailureOptions.robustness.position_error"));
  o = {};
  o.robustness.axis_error = 0.5;  // > 10 deg
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("robustness.axis_error"));
  o = {};
  o.robustness.survival_margin_fraction = 0.9;
  CHECK_THROWS_WITH(ValidateOrThrow(o, "HoverAfterFailureOptions"), Catch::Contains("survival_margin_fraction"));
  o = {};
  o.robustness.enabled = false;
  const FailureCase c = classify_failure(eq_test::preset("hexacopter_paper"), {0}, o);
  CHECK_FALSE(c.robustness.analysed);
  CHECK_FALSE(c.robustness.worst_case_margin);
  CHECK_FALSE(c.robustness.reason.empty());
  CHECK(VerdictRobustnessOptions{}.IsValid(nullptr));
}
