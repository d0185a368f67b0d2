// Minimum vertical thrust, eqs. (6)-(11), Lemmas 3-4, Remark 1, thrust loss (docs/papers.md H8).
#include "ftmr/analysis/min_thrust.hpp"

#include <Eigen/QR>
#include <catch2/catch.hpp>

#include "analysis_test_util.hpp"
#include "ftmr/analysis/symmetric_hexagon.hpp"

using namespace ftmr;
using namespace ftmr::analysis;
using namespace ftmr_test;

namespace {

/// Independent v_min from eq. (11) with the pseudo-inverse by complete orthogonal decomposition.
double v_min_cod(const Airframe& a, int j, double q_max) {
  const WrenchMap W = effectiveness(a, j >= 0 ? rotor_bit(j) : 0u, FailedColumns::kRemoved);
  Eigen::MatrixXd B(4, W.cols());
  B.topRows(3) = W.topRows(3);
  B.row(3) = W.row(5);
  const Eigen::MatrixXd P = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(B).pseudoInverse();
  double v = 0;
  for (int i = 0; i < P.rows(); ++i) v = std::max(v, q_max * P.row(i).head(3).norm() / P(i, 3));
  return v;
}

}  // namespace

TEST_CASE("Lemma 3 closed form equals the numeric nominal minimum thrust", "[analysis][thrust]") {
  MinThrustOptions o;
  o.q_max = 0.01;  // Example 2
  for (double deg : {10.0, 30.0, 47.0, 60.0, 73.0, 85.0, 89.0, 95.0, 120.0, 160.0}) {
    const double th = rad(deg);
    const MinThrustReport r = min_vertical_thrust(hexacopter(th), std::nullopt, o);
    INFO("theta = " << deg << " deg: " << r.message);
    REQUIRE(r.status == MinThrustStatus::kFinite);
    CHECK(*r.min_thrust == Approx(lemma3_min_thrust(table1(), th, 0.01)).epsilon(1e-9));
    // Sec. III-D: N = 1/(6 k_f s) 1 since 1 in N(A), and ||m_i|| = ||c_i|| of Remark 1.
    for (int i = 0; i < 6; ++i) {
      CHECK(r.n(i) == Approx(1.0 / (6 * 0.0667 * std::sin(th))).epsilon(1e-9));
      CHECK(r.m_row_norms(i) == Approx(remark1_row_norm(table1(), th)).epsilon(1e-9));
    }
    CHECK(*r.min_thrust == Approx(v_min_cod(hexacopter(th), -1, 0.01)).epsilon(1e-9));
  }
}

TEST_CASE("Lemma 4: numeric N equals the printed N for a failure of rotor 1", "[analysis][thrust]") {
  // The printed N (proof of Lemma 4) lists the healthy rotors 2..6 in order. With the tilt
  // convention of docs/papers.md H1 it matches entry by entry (no mirroring needed).
  for (double deg : {20.0, 35.0, 55.0, 60.0, 73.0, 80.0, 88.0, 100.0, 125.0}) {
    const double th = rad(deg);
    const MinThrustReport r = min_vertical_thrust(hexacopter(th), 0, MinThrustOptions{});
    const Eigen::Matrix<double, 5, 1> N = lemma4_N(table1(), th);
    INFO("theta = " << deg << " numeric n = " << r.n.transpose() << " printed N = " << N.transpose());
    CHECK(r.n(0) == 0.0);  // failed rotor's entry
    for (int i = 0; i < 5; ++i) CHECK(r.n(i + 1) == Approx(N(i)).epsilon(1e-9));
    // v_min = q_max max ||m_i|| / n_i against an independent pseudo-inverse.
    REQUIRE(r.status == MinThrustStatus::kFinite);
    CHECK(*r.min_thrust == Approx(v_min_cod(hexacopter(th), 0, 0.01)).epsilon(1e-9));
  }
}

TEST_CASE("Lemma 4 symmetry, perturbed hexagon, and the non-negativity it guarantees", "[analysis][thrust]") {
  const Airframe a = hexacopter(rad(73));
  const MinThrustReport r0 = min_vertical_thrust(a, 0);
  REQUIRE(r0.status == MinThrustStatus::kFinite);
  for (int j = 1; j < 6; ++j) CHECK(*min_vertical_thrust(a, j).min_thrust == Approx(*r0.min_thrust).epsilon(1e-9));
  // Definition check (eq. (10)): at v = v_min every ||q|| <= q_max gives u0 = B~+[q; v] >= 0, and
  // the worst direction q = -q_max m_k/||m_k|| of the limiting rotor k makes u0_k = 0.
  const Airframe p = with_uniform_tilt(perturbed_hexacopter(), rad(73));
  for (int j = 0; j < 6; ++j) {
    const MinThrustReport r = min_vertical_thrust(p, j);
    REQUIRE(r.status == MinThrustStatus::kFinite);
    CHECK(*r.min_thrust == Approx(v_min_cod(p, j, 0.01)).epsilon(1e-9));
    const WrenchMap W = effectiveness(p, rotor_bit(j), FailedColumns::kRemoved);
    Eigen::MatrixXd B(4, 5);
    B.topRows(3) = W.topRows(3);
    B.row(3) = W.row(5);
    const Eigen::MatrixXd P = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(B).pseudoInverse();
    const int k = r.limiting_rotor < j ? r.limiting_rotor : r.limiting_rotor - 1;
    const Eigen::Vector3d q = -0.01 * P.row(k).head(3).transpose().normalized();
    Eigen::Vector4d qv;
    qv << q, *r.min_thrust;
    const Eigen::VectorXd u0 = P * qv;
    CHECK(u0.minCoeff() > -1e-12);
    CHECK(std::abs(u0(k)) < 1e-12);
    // Sanity: a few % perturbation changes v_min but keeps its order of magnitude.
    CHECK(*r.min_thrust > 0.5 * *r0.min_thrust);
    CHECK(*r.min_thrust < 2.0 * *r0.min_thrust);
  }
}

TEST_CASE("theta = 90 deg and the singular angle give kUnbounded, never NaN", "[analysis][thrust]") {
  // Lemma 4 proof / docs/papers.md H6: n of the opposite rotor vanishes at 90 deg, n of the
  // neighbours at |tan theta| = k_t / (sqrt3 l k_f).
  const MinThrustReport v = min_vertical_thrust(hexacopter(kPi / 2), 0);
  INFO(v.message);
  CHECK(v.status == MinThrustStatus::kUnbounded);
  CHECK_FALSE(v.min_thrust);
  CHECK(v.limiting_rotor == 3);  // opposite of rotor 0
  const double ts = singular_angle(table1());
  for (double th : {ts, kPi - ts}) {
    const MinThrustReport s = min_vertical_thrust(hexacopter(th), 0);
    INFO(s.message);
    CHECK(s.status == MinThrustStatus::kUnbounded);
    CHECK_FALSE(s.min_thrust);
    CHECK((s.limiting_rotor == 1 || s.limiting_rotor == 5));
  }
  // Nominal (Lemma 3) stays finite at 90 deg: N = 1/(6 k_f) 1.
  CHECK(min_vertical_thrust(hexacopter(kPi / 2), std::nullopt).status == MinThrustStatus::kFinite);
  // Approaching 90 deg the failure-case thrust grows without bound (Fig. 5).
  double prev = 0;
  for (double deg : {80.0, 85.0, 88.0, 89.0, 89.9, 89.99}) {
    const MinThrustReport r = min_vertical_thrust(hexacopter(rad(deg)), 0);
    REQUIRE(r.status == MinThrustStatus::kFinite);
    CHECK(*r.min_thrust > prev);
    prev = *r.min_thrust;
  }
  CHECK(prev > 100 * *min_vertical_thrust(hexacopter(rad(80)), 0).min_thrust);
}

TEST_CASE("thrust loss and hover command check", "[analysis][thrust]") {
  // docs/papers.md H8: 1 - sin(73 deg) = 1 - 0.9563048 = 0.0436952 (Fig. 6 "about 5 %").
  CHECK(thrust_loss(rad(73)) == Approx(0.0436952).margin(1e-7));
  CHECK(thrust_loss(kPi / 2) == 0.0);
  // Hover at m g = 13.72 N, theta = 73 deg, failure of rotor 0, q_max = 0.01: the worst-case
  // command is n_i m g + q_max ||m_i|| (hand: eq. (9)); compare with a direct evaluation over
  // many torque directions.
  const Airframe a = hexacopter(rad(73));
  const HoverCheckReport h = hover_command_check(a, 0);
  INFO(h.message);
  REQUIRE(h.max_command);
  CHECK(h.weight == Approx(1.4 * 9.8));
  const MinThrustReport r = min_vertical_thrust(a, 0);
  const WrenchMap W = effectiveness(a, rotor_bit(0), FailedColumns::kRemoved);
  Eigen::MatrixXd B(4, 5);
  B.topRows(3) = W.topRows(3);
  B.row(3) = W.row(5);
  const Eigen::MatrixXd P = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(B).pseudoInverse();
  double umax = -1e9, umin = 1e9;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Vector4d qv;
    qv << 0.01 * fibonacci(k, 20000), 1.4 * 9.8;
    const Eigen::VectorXd u = P * qv;
    umax = std::max(umax, u.maxCoeff());
    umin = std::min(umin, u.minCoeff());
  }
  CHECK(*h.max_command >= umax - 1e-9);
  CHECK(*h.max_command == Approx(umax).epsilon(1e-3));
  CHECK(*h.min_command == Approx(umin).epsilon(1e-3));
  // v_min << m g here, so the commands stay non-negative; 100 % PWM is not reached at hover.
  CHECK(*r.min_thrust < h.weight);
  CHECK(h.status == HoverStatus::kWithinLimits);
  // A low command_max is reported as exceeded.
  Airframe low = a;
  for (Rotor& rot : low.rotors) rot.command_max = 0.5 * *h.max_command;
  CHECK(hover_command_check(low, 0).status == HoverStatus::kExceedsCommandMax);
}

TEST_CASE("min thrust: invalid options and indices are rejected by name", "[analysis][thrust]") {
  MinThrustOptions o;
  o.q_max = 0;
  CHECK_THROWS_WITH(min_vertical_thrust(hexacopter(1.2), 0, o), Catch::Contains("q_max"));
  o.q_max = -1;
  CHECK_THROWS_WITH(min_vertical_thrust(hexacopter(1.2), 0, o), Catch::Contains("q_max"));
  o.q_max = std::nan("");
  CHECK_THROWS_WITH(min_vertical_thrust(hexacopter(1.2), 0, o), Catch::Contains("q_max"));
  CHECK_THROWS_WITH(min_vertical_thrust(hexacopter(1.2), 6), Catch::Contains("failed_rotor"));
  CHECK_THROWS_WITH(min_vertical_thrust(hexacopter(1.2), -3), Catch::Contains("failed_rotor"));
  CHECK_THROWS_WITH(min_vertical_thrust(effectiveness(hexacopter(1.2)), 7), Catch::Contains("failed_rotor"));
  o = {};
  o.n_tolerance = 2;
  CHECK_THROWS_WITH(min_vertical_thrust(hexacopter(1.2), 0, o), Catch::Contains("n_tolerance"));
}
