// PX4's coaxial octocopter (data/airframes/px4_octo_cox.toml): the verdict of every single and
// pair failure, expected from a hand derivation on the airframe's geometry, not from a run.
//
// The frame: four arms at (+-d, +-d), d = 0.35 m, each with one counter-clockwise and one clockwise
// rotor (z = +-0.05 m), every axis vertical, the same moment ratio c and limits [0, T]; no body or
// rotor drag; I = diag(Ixx, Ixx, Izz). With vertical axes, rotor i's torque per newton is
// (y_i, -x_i, s_i c) (z offsets drop out) and its force (0, 0, 1), so for thrusts F:
//   roll  sum F_i y_i,  pitch -sum F_i x_i,  yaw c (sum_cw F - sum_ccw F),  force (0, 0, sum F).
// The spinning hover's balance (hover_model.hpp) is A_tau F = Omega^2 n x (I n) with
// n x (I n) = ((Izz - Ixx) n_y n_z, (Ixx - Izz) n_x n_z, 0) for Ixx = Iyy: no yaw component, so
// sum_cw F = sum_ccw F in every hover; and n . (0, 0, sum F) = m g, i.e. sum F = m g / n_z >= m g.
//
// (S) One rotor lost (rotor 1 here; every single failure is its image under the frame's symmetry,
//     which maps arms to arms and at most swaps the spins, leaving the yaw balance as it is):
//     controllable, still margin s* = (6 T - m g) / 8. Attained by (rotor 1 = FR upper ccw,
//     6 = FR lower cw, 2 = FL upper cw, 5 = FL lower ccw, 3 = RL upper ccw, 8 = RL lower cw,
//     4 = RR upper cw, 7 = RR lower ccw): F8 = s*, F5 = F6 = F7 = T - s*, F2 = F3 = F4 = T - 2 s*
//     (arm sums FR = RL, FL = RR: roll and pitch vanish; ccw F3 + F5 + F7 = cw F2 + F4 + F6 + F8
//     = m g / 2). Upper bound: pitch and roll give F6 = F3 + F8; with F5, F6, F7 <= T - s the sum
//     gives F2 + F3 + F4 + F8 >= m g - 3 T + 3 s; the cw balance F2 + F4 + F3 + 2 F8 = m g / 2
//     then gives F8 <= 3 T - m g / 2 - 3 s, and F8 >= s gives s <= (6 T - m g) / 8. The attaining
//     F is > 0 and has zero torque, so the torque map has a positive kernel vector: controllable.
// (P) Two rotors lost that are each other's point reflection (p_k = -p_j; then s_k = -s_j): the six
//     left are point symmetric, 3 ccw and 3 cw: equal thrusts m g / 6 hover still with zero
//     torque; margin T - m g / 6, the best since sum F = m g puts some F_i >= m g / 6. Controllable.
// (Y) Two rotors of the same spin lost: that spin keeps two rotors, so sum F = 2 sum_same <= 4 T
//     = 34.19 N < m g = 39.24 N (and sum F >= m g in any hover): no still and no spinning hover.
//     The best margin any search can find is at most T - m g / 4 (the two carry >= m g / 2).
// (O) The other twelve pairs (opposite spins, not point reflections: the two lost are on one side
//     of the frame or on one arm): no still hover. Both on one side (front, rear, left or right:
//     |x| = d, resp. |y| = d, for every rotor): the pitch (resp. roll) balance gives each side
//     m g / 2, and that side has two rotors left: one F >= m g / 4 = 9.81 N > T. Both on one arm
//     (a coaxial pair): the moment about the diagonal through the two neighbouring arms makes the
//     opposite arm's sum equal to the lost arm's, 0; the moment about the other diagonal gives the
//     two neighbouring arms m g / 2 each, on two rotors: again F >= 9.81 N > T.
//     Spinning: at the rate cap Omega = max_rate, equal thrusts
//     F = m g / (6 n_z) (3 ccw, 3 cw: yaw balanced) with n solving the roll and pitch balances
//       F sum y = (Izz - Ixx) Omega^2 n_y n_z,  F sum x = (Izz - Ixx) Omega^2 n_x n_z
//     (a fixed point, solved below; the orbit radius |f_h| / (m Omega^2) is tiny) are a spinning
//     hover with margin T - F > 0: a lower bound on the maximised margin, whose upper bound is
//     T - m g / 6 (sum F >= m g). Verdict spinning.
#include <catch2/catch.hpp>

#include <cmath>

#include "equilibrium_test_util.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"

using namespace ftmr;
using namespace ftmr::equilibrium;

namespace {

enum class PairKind { kPointSymmetric, kSameSpin, kOther };

PairKind kind_of(const Airframe& a, int j, int k) {
  const Rotor& rj = a.rotors[static_cast<size_t>(j)];
  const Rotor& rk = a.rotors[static_cast<size_t>(k)];
  if ((rj.position_B + rk.position_B).norm() < 1e-12) return PairKind::kPointSymmetric;
  if (rj.spin == rk.spin) return PairKind::kSameSpin;
  return PairKind::kOther;
}

/// (O): the equal-thrust spinning hover at Omega = max_rate; its margin T - F.
double equal_thrust_spinning_margin(const Airframe& a, int j, int k, double Omega) {
  double sx = 0, sy = 0;
  for (int i = 0; i < a.num_rotors(); ++i)
    if (i != j && i != k) {
      sx += a.rotors[static_cast<size_t>(i)].position_B.x();
      sy += a.rotors[static_cast<size_t>(i)].position_B.y();
    }
  const double mg = a.body.mass * a.body.gravity;
  const double dI = a.body.inertia(2, 2) - a.body.inertia(0, 0);
  double nz = 1, nx = 0, ny = 0;
  for (int it = 0; it < 100; ++it) {  // contraction: |n_x|, |n_y| ~ 1e-2
    const double F = mg / (6 * nz);
    nx = F * sx / (dI * Omega * Omega * nz);
    ny = F * sy / (dI * Omega * Omega * nz);
    nz = std::sqrt(1 - nx * nx - ny * ny);
  }
  return a.rotors[0].command_max * a.rotors[0].thrust_coefficient - mg / (6 * nz);
}

}  // namespace

TEST_CASE("px4_octo_cox: every single and pair verdict as derived from the geometry", "[equilibrium][octo]") {
  const Airframe a = eq_test::preset("px4_octo_cox");
  REQUIRE(a.num_rotors() == 8);
  const double mg = a.body.mass * a.body.gravity;
  const double T = a.rotors[0].command_max * a.rotors[0].thrust_coefficient;
  for (const Rotor& r : a.rotors) {  // the premises of the derivation
    REQUIRE(r.axis_B.isApprox(Vec3::UnitZ(), 1e-15));
    REQUIRE(r.command_min == 0);
    REQUIRE(r.command_max * r.thrust_coefficient == T);
    REQUIRE(std::abs(std::abs(r.position_B.x()) - 0.35) < 1e-15);
    REQUIRE(std::abs(std::abs(r.position_B.y()) - 0.35) < 1e-15);
  }
  REQUIRE(a.body.inertia(0, 0) == a.body.inertia(1, 1));
  REQUIRE(a.body.drag_yaw == 0);
  REQUIRE(!a.has_rotor_drag());
  REQUIRE(4 * T < mg);  // (Y)
  REQUIRE(T < mg / 4);  // (O)

  const HoverAfterFailureOptions o;
  const HoverAfterFailureReport r = hover_after_failure(a, failure_sets(8, 2), o);
  REQUIRE(r.cases.size() == 36);
  int counts[4] = {0, 0, 0, 0};
  for (const FailureCase& c : r.cases) {
    std::string label = "failed";
    for (int j : c.failed) label += " " + std::to_string(j + 1);
    INFO(label << ": " << c.verdict_reason);
    if (c.failed.size() == 1) {  // (S)
      ++counts[0];
      CHECK(c.verdict == Verdict::kControllable);
      CHECK(c.controllable.fault_tolerant);
      REQUIRE(c.still.margin);
      CHECK(*c.still.margin == Approx((6 * T - mg) / 8).margin(1e-9));
      continue;
    }
    const int j = c.failed[0], k = c.failed[1];
    switch (kind_of(a, j, k)) {
      case PairKind::kPointSymmetric:  // (P)
        ++counts[1];
        CHECK(c.verdict == Verdict::kControllable);
        CHECK(c.controllable.fault_tolerant);
        REQUIRE(c.still.margin);
        CHECK(*c.still.margin == Approx(T - mg / 6).margin(1e-9));
        break;
      case PairKind::kSameSpin:  // (Y)
        ++counts[2];
        CHECK(c.verdict == Verdict::kNone);
        CHECK(!c.still.exists);
        CHECK(!c.spinning.exists);
        if (c.spinning.ipopt.margin) CHECK(*c.spinning.ipopt.margin <= T - mg / 4 + 1e-9);
        if (c.spinning.nlopt.margin) CHECK(*c.spinning.nlopt.margin <= T - mg / 4 + 1e-9);
        break;
      case PairKind::kOther: {  // (O)
        ++counts[3];
        CHECK(c.verdict == Verdict::kSpinning);
        CHECK(!c.still.exists);
        REQUIRE(c.spinning.margin);
        const double lower = equal_thrust_spinning_margin(a, j, k, o.max_rate);
        INFO("equal-thrust spinning hover at the cap: margin " << lower << " N");
        CHECK(lower > 0);
        CHECK(*c.spinning.margin >= lower - 1e-9);
        CHECK(*c.spinning.margin <= T - mg / 6 + 1e-9);
        CHECK(c.spinning.solvers_agree);
        break;
      }
    }
  }
  CHECK(counts[0] == 8);
  CHECK(counts[1] == 4);
  CHECK(counts[2] == 12);
  CHECK(counts[3] == 12);
}
