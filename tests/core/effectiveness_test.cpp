// Effectiveness matrices (core/effectiveness.hpp) against matrices written out by hand from the
// papers' equations. Row order of ftmr: [tau_x, tau_y, tau_z, f_x, f_y, f_z].
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/report.hpp"

using namespace ftmr;

namespace {

Airframe preset(const char* file) { return load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + file); }

double max_abs_diff(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  REQUIRE(A.rows() == B.rows());
  REQUIRE(A.cols() == B.cols());
  return (A - B).cwiseAbs().maxCoeff();
}

double deg(double d) { return d * M_PI / 180.0; }

/// A(theta) of Giribet et al. eq. (2), transcribed entry by entry (k_t factored out as printed).
Eigen::Matrix<double, 3, 6> giribet_eq2(double th, double l, double kf, double kt) {
  const double c = std::cos(th), s = std::sin(th), r3 = std::sqrt(3.0);
  const double g = r3 * l * kf * s / kt;  // sqrt(3) l k_f s(theta) / k_t
  const double h = l * kf * s / kt;       // l k_f s(theta) / k_t
  Eigen::Matrix<double, 3, 6> A;
  A << -c, 0.5 * (c + g), 0.5 * (c + g), -c, 0.5 * (c - g), 0.5 * (c - g),
      -h, 0.5 * (r3 * c - h), 0.5 * (h - r3 * c), h, 0.5 * (r3 * c + h), 0.5 * (-r3 * c - h),
      s, -s, s, -s, s, -s;
  return kt * A;
}

}  // namespace

TEST_CASE("quadrotor preset reproduces Nam et al. eq. (4)", "[effectiveness][paper]") {
  const Airframe a = preset("quadrotor_paper.toml");
  const double l = 0.1, b = 6.6e-3;  // Table 1
  // eq. (4): [u_f; u_p; u_q; u_r] = M [F1..F4], with u_p, u_q, u_r = our tau_x, tau_y, tau_z.
  Eigen::Matrix<double, 4, 4> eq4;
  eq4 << 1, 1, 1, 1,   // u_f
      0, l, 0, -l,     // u_p
      -l, 0, l, 0,     // u_q
      b, -b, b, -b;    // u_r
  const WrenchMap W = effectiveness(a);
  REQUIRE(W.cols() == 4);
  Eigen::Matrix<double, 6, 4> expected = Eigen::Matrix<double, 6, 4>::Zero();
  expected.row(0) = eq4.row(1);
  expected.row(1) = eq4.row(2);
  expected.row(2) = eq4.row(3);
  expected.row(5) = eq4.row(0);  // f_x = f_y = 0: vertical rotors
  CHECK(max_abs_diff(W, expected) < 1e-15);
}

TEST_CASE("quadrotor with R4 failed: eq. (5) and yaw relation (6)", "[effectiveness][paper]") {
  const Airframe a = preset("quadrotor_paper.toml");
  const double l = 0.1, b = 6.6e-3;
  const WrenchMap W = effectiveness(a, rotor_bit(3), FailedColumns::kRemoved);
  REQUIRE(W.cols() == 3);
  // eq. (5): [u_f; u_p; u_q] = [[1 1 1]; [0 l 0]; [-l 0 l]] [F1 F2 F3].
  Eigen::Matrix3d eq5;
  eq5 << 1, 1, 1, 0, l, 0, -l, 0, l;
  Eigen::Matrix3d ours;
  ours.row(0) = W.row(5);
  ours.row(1) = W.row(0);
  ours.row(2) = W.row(1);
  CHECK(max_abs_diff(ours, eq5) < 1e-15);
  // eq. (6), hand derivation: with F4 = 0, u_r = b(F1 - F2 + F3) (yaw row of (4)),
  // u_f = F1 + F2 + F3 and u_p = l F2, so b(u_f - 2 u_p / l) = b(F1 + F2 + F3 - 2 F2) = u_r.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> F(0.0, 12.57642);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d u(F(rng), F(rng), F(rng));
    const Vec6 w = W * u;
    const double u_f = w[5], u_p = w[0], u_r = w[2];
    CHECK(u_r == Approx(b * (u_f - 2.0 * u_p / l)).margin(1e-15));
  }
}

TEST_CASE("failed columns: zeroed keeps n columns, removed drops them", "[effectiveness]") {
  const Airframe a = preset("hexacopter_paper.toml");
  const WrenchMap full = effectiveness(a);
  const RotorMask failed = rotor_bit(1) | rotor_bit(4);
  const WrenchMap Z = effectiveness(a, failed, FailedColumns::kZeroed);
  const WrenchMap R = effectiveness(a, failed, FailedColumns::kRemoved);
  REQUIRE(Z.cols() == 6);
  REQUIRE(R.cols() == 4);
  CHECK(Z.col(1).isZero(0));
  CHECK(Z.col(4).isZero(0));
  const int healthy[] = {0, 2, 3, 5};
  for (int k = 0; k < 4; ++k) {
    CHECK(R.col(k) == full.col(healthy[k]));
    CHECK(Z.col(healthy[k]) == full.col(healthy[k]));
  }
  // Same wrench for any command: the zeroed columns contribute nothing.
  Eigen::Matrix<double, 6, 1> u;
  u << 10, 20, 30, 40, 50, 60;
  Eigen::Vector4d uh(10, 30, 40, 60);
  CHECK(((Z * u) - (R * uh)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("tilted hexacopter reproduces Giribet et al. eq. (2)", "[effectiveness][paper]") {
  const Airframe base = preset("hexacopter_paper.toml");
  const double l = 0.275, kf = 0.0667, kt = 0.0346;  // Table I
  for (const double th_deg : {60.0, 73.0, 89.0, 90.0, 110.0}) {
    INFO("theta = " << th_deg << " deg");
    const double th = deg(th_deg);
    const WrenchMap W = effectiveness(with_uniform_tilt(base, th));
    // Torque rows = A(theta) of eq. (2) (commands u in % PWM: A = k_t E J + k_f H).
    CHECK(max_abs_diff(torque_rows(W), giribet_eq2(th, l, kf, kt)) < 1e-15);
    // Force rows, f = k_f E u: f_z = k_f sin(theta); lateral force eq. (12) with the missing k_f
    // restored (docs/papers.md H4): [f_x; f_y] = -cos(theta) k_f M u.
    const double c = std::cos(th), s = std::sin(th), c3 = std::cos(M_PI / 3), s3 = std::sin(M_PI / 3);
    Eigen::Matrix<double, 2, 6> M;
    M << 1, c3, -c3, -1, -c3, c3, 0, s3, s3, 0, -s3, -s3;
    CHECK(max_abs_diff(W.middleRows<2>(3), -c * kf * M) < 1e-15);
    CHECK(max_abs_diff(W.row(5), Eigen::Matrix<double, 1, 6>::Constant(kf * s)) < 1e-15);
  }
}

TEST_CASE("standard hexagon (theta = 90 deg): Sec. III-A matrix and kernels", "[effectiveness][paper]") {
  const Airframe a = preset("hexacopter_paper.toml");
  const double l = 0.275, kf = 0.0667, kt = 0.0346;
  const double q = kf * l * std::sqrt(3.0) / 2, p = kf * l / 2;
  // Sec. III-A, the matrix printed after d_i, e_i, h_i.
  Eigen::Matrix<double, 3, 6> A_std;
  A_std << 0, q, q, 0, -q, -q,
      -kf * l, -p, p, kf * l, p, -p,
      kt, -kt, kt, -kt, kt, -kt;
  const TorqueMap A = torque_rows(effectiveness(a));
  CHECK(max_abs_diff(A, A_std) < 1e-15);
  CHECK(numerical_rank(A, 1e-9) == 3);  // "A has full rank"
  // N(A) = span{[1 0 0 1 0 0], [0 1 0 0 1 0], [0 0 1 0 0 1]}: rank 3 of 6 -> kernel dim 3,
  // and the three (independent) vectors lie in it.
  Eigen::Matrix<double, 6, 3> N;
  N << 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  CHECK((A * N).cwiseAbs().maxCoeff() < 1e-15);
  // A_2 tilde (rotor 2 removed): N = span{[1 0 1 0 0], [0 1 0 0 1]}, rank 3 of 5 -> dim 2.
  const TorqueMap A2 = torque_rows(effectiveness(a, rotor_bit(1), FailedColumns::kRemoved));
  CHECK(numerical_rank(A2, 1e-9) == 3);
  Eigen::Matrix<double, 5, 2> N2;
  N2 << 1, 0, 0, 1, 1, 0, 0, 0, 0, 1;
  CHECK((A2 * N2).cwiseAbs().maxCoeff() < 1e-15);
  // Hence every w in N(A_2) has w_4 = 0 (rotor 5, opposite the failed one): check on an
  // independently computed kernel basis (SVD, last 2 right singular vectors).
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(A2), Eigen::ComputeFullV);
  const Eigen::MatrixXd K = svd.matrixV().rightCols(2);
  CHECK(K.row(3).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((A2 * K).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("quad-X written out by hand", "[effectiveness]") {
  // Rotors at (+-d, +-d, 0), vertical, thrust coefficient k, moment ratio c.
  // Column i: tau = k p_i x z + s_i c k z = k (y_i, -x_i, s_i c), f = (0, 0, k).
  const double d = 0.1, k = 2.0, c = 0.05;
  Airframe a;
  a.name = "quad_x";
  const double xy[4][2] = {{d, -d}, {-d, d}, {d, d}, {-d, -d}};
  const Spin sp[4] = {Spin::kCCW, Spin::kCCW, Spin::kCW, Spin::kCW};
  for (int i = 0; i < 4; ++i) {
    Rotor r;
    r.position_B = Vec3(xy[i][0], xy[i][1], 0);
    r.spin = sp[i];
    r.thrust_coefficient = k;
    r.moment_ratio = c;
    a.rotors.push_back(r);
  }
  Eigen::Matrix<double, 6, 4> expected;
  expected << -k * d, k * d, k * d, -k * d,   // tau_x = k y
      -k * d, k * d, -k * d, k * d,            // tau_y = -k x
      -k * c, -k * c, k * c, k * c,            // tau_z = s c k
      0, 0, 0, 0,
      0, 0, 0, 0,
      k, k, k, k;
  CHECK(max_abs_diff(effectiveness(a), expected) < 1e-15);
}

TEST_CASE("quadrotor_paper_x preset: quad-X by hand and the 45 deg rotation of eq. (4)", "[effectiveness][paper]") {
  const WrenchMap X = effectiveness(preset("quadrotor_paper_x.toml"));
  const WrenchMap P = effectiveness(preset("quadrotor_paper.toml"));
  REQUIRE(X.cols() == 4);
  // Hand derivation: rotor i at (x_i, y_i, 0) = l (cos a_i, sin a_i, 0), a_i = 45, 135, 225, 315 deg,
  // vertical, k = 1 N/N: tau = p_i x e_z + s_i b e_z = (y_i, -x_i, s_i b), f = e_z; c = l / sqrt 2.
  // Spins R1, R3 cw (+b), R2, R4 ccw (-b), as the yaw row of eq. (4). Table 1: l = 0.1, b = 6.6e-3.
  const double c = 0.1 / std::sqrt(2.0), b = 6.6e-3;
  Eigen::Matrix<double, 6, 4> expected;
  expected << c, c, -c, -c,  // tau_x = y
      -c, c, c, -c,          // tau_y = -x
      b, -b, b, -b,          // tau_z = s b
      0, 0, 0, 0,            //
      0, 0, 0, 0,            //
      1, 1, 1, 1;            // f_z
  CHECK(max_abs_diff(X, expected) < 1e-15);
  // Independent relation: every position is Rz(45 deg) of the "+" preset's, and p x e_z rotates
  // with p about z, so tau_X = Rz(45 deg) tau_+ column by column, forces equal.
  const Mat3 Rz = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  CHECK(max_abs_diff(X.topRows<3>(), Rz * P.topRows<3>()) < 1e-15);
  CHECK(max_abs_diff(X.bottomRows<3>(), P.bottomRows<3>()) < 1e-15);
}

TEST_CASE("perturbed geometry: continuous change and reported rank", "[effectiveness][report]") {
  // PX4 lesson (PX4 PR #28589: an allocation fine for the ideal symmetric geometry can be
  // near-singular for a slightly asymmetric real one): a slightly asymmetric geometry must change the matrix and its
  // singular values continuously, and conditioning must be reported. Degenerate start: all four
  // rotors on the body x axis -> tau_x row is zero -> the 4 x 4 hover map has rank 3.
  Airframe a;
  a.name = "inline";
  const double xs[4] = {0.1, 0.2, -0.1, -0.2};
  for (int i = 0; i < 4; ++i) {
    Rotor r;
    r.position_B = Vec3(xs[i], 0, 0);
    r.spin = i % 2 ? Spin::kCCW : Spin::kCW;
    r.moment_ratio = 0.02;
    r.command_max = 10;
    a.rotors.push_back(r);
  }
  const AirframeReport r0 = analyse_airframe(a);
  CHECK(r0.rank_hover_map == 3);
  CHECK_FALSE(r0.condition_number_defined);
  const Eigen::MatrixXd B0 = hover_map(r0.effectiveness);
  for (const double eps : {1e-2, 1e-4, 1e-6}) {
    INFO("eps = " << eps);
    Airframe b = a;
    b.rotors[0].position_B.y() += eps;
    const AirframeReport r1 = analyse_airframe(b);
    const Eigen::MatrixXd B1 = hover_map(r1.effectiveness);
    // Only column 0 changes, tau_x by k*eps (k = 1): |dW|_max = eps exactly.
    CHECK(max_abs_diff(r1.effectiveness, r0.effectiveness) == Approx(eps).epsilon(1e-9));
    // Weyl's inequality: |sigma_i(B1) - sigma_i(B0)| <= ||B1 - B0||_2 (= eps, a single entry).
    const double dnorm = Eigen::JacobiSVD<Eigen::MatrixXd>(B1 - B0).singularValues()[0];
    CHECK(dnorm == Approx(eps).epsilon(1e-9));
    CHECK((r1.singular_values - r0.singular_values).cwiseAbs().maxCoeff() <= dnorm * (1 + 1e-9));
    // Now rank 4, but sigma_min <= eps (Weyl again, sigma_min(B0) = 0): near-singular, and the
    // reported condition number is >= sigma_max / eps.
    CHECK(r1.rank_hover_map == 4);
    REQUIRE(r1.condition_number_defined);
    CHECK(r1.singular_values[3] <= eps * (1 + 1e-9));
    CHECK(r1.condition_number >= r1.singular_values[0] / eps * (1 - 1e-9));
  }
}

TEST_CASE("arm_direction and with_uniform_tilt", "[effectiveness]") {
  Rotor r;
  r.position_B = Vec3(0, 0, 0.1);
  CHECK_THROWS_AS(arm_direction(r), std::invalid_argument);
  r.position_B = Vec3(0.3, 0.4, 0.2);
  CHECK((arm_direction(r) - Vec3(0.6, 0.8, 0)).norm() < 1e-15);
  // theta < pi/2 leans the axis top toward the body z axis, i.e. -d (conventions.hpp).
  Airframe a = preset("hexacopter_paper.toml");
  const Airframe t = with_uniform_tilt(a, deg(73));
  CHECK(t.rotors[0].axis_B.x() == Approx(-std::cos(deg(73))));
  CHECK(t.rotors[0].axis_B.z() == Approx(std::sin(deg(73))));
}
