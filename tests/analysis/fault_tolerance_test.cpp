// Positive-kernel test (Theorems 1-2), eq. (2), eq. (3), eqs. (4)-(5), Lemma 1, Sec. III-A.
#include "ftmr/analysis/fault_tolerance.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <stdexcept>

#include "analysis_test_util.hpp"
#include "ftmr/analysis/symmetric_hexagon.hpp"

using namespace ftmr;
using namespace ftmr::analysis;
using namespace ftmr_test;

namespace {

/// Independent LP optimum for a kernel of dimension 2 (m = 5, rank 3), Eigen only:
/// w = Z c with 1^T Z c = 1 is a line w(s) = a + s b; t(s) = min_i (a_i + s b_i) is concave
/// piecewise linear, its maximum lies at an intersection of two pieces (or at s = 0 if all b_i = 0).
double margin_by_enumeration(const TorqueMap& A) {
  Eigen::MatrixXd Ad = A;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ad.transpose(), Eigen::ComputeFullU);
  const Eigen::MatrixXd Z = svd.matrixU().rightCols(Ad.cols() - 3);
  REQUIRE(Z.cols() == 2);
  const Eigen::Vector2d s1 = Z.transpose() * Eigen::VectorXd::Ones(Ad.cols());
  REQUIRE(s1.norm() > 1e-12);
  const Eigen::VectorXd a = Z * (s1 / s1.squaredNorm());
  const Eigen::VectorXd b = Z * Eigen::Vector2d(-s1.y(), s1.x());
  auto t_at = [&](double s) { return (a + s * b).minCoeff(); };
  double best = t_at(0.0);
  for (int i = 0; i < a.size(); ++i)
    for (int k = i + 1; k < a.size(); ++k)
      if (std::abs(b(i) - b(k)) > 1e-14) best = std::max(best, t_at((a(k) - a(i)) / (b(i) - b(k))));
  return best;
}

}  // namespace

TEST_CASE("eq. (2): effectiveness of the tilted preset equals the printed A(theta)", "[analysis][kernel]") {
  // Source: Giribet et al. eq. (2), tilt convention of docs/papers.md H1 (conventions.hpp).
  for (double deg : {30.0, 60.0, 73.0, 85.0, 100.0, 130.0}) {
    const Airframe a = hexacopter(rad(deg));
    const TorqueMap A = torque_map(a, -1);
    const Eigen::Matrix<double, 3, 6> P = eq2_torque_map(table1(), rad(deg));
    INFO("theta = " << deg << " deg\n" << A << "\nvs\n" << P);
    CHECK((A - P).cwiseAbs().maxCoeff() < 1e-14);
    // The closed-form factory builds the same airframe as the TOML preset.
    CHECK((torque_map(make_symmetric_hexagon(table1(), rad(deg)), -1) - A).cwiseAbs().maxCoeff() < 1e-14);
  }
  // Sec. III-A standard configuration, written out by hand (theta = 90 deg, cos = 0):
  // A = [0 kfl*r3/2 kfl*r3/2 0 -kfl*r3/2 -kfl*r3/2; -kfl -kfl/2 kfl/2 kfl kfl/2 -kfl/2; kt -kt kt -kt kt -kt].
  const double kfl = 0.0667 * 0.275, kt = 0.0346, h = kfl * std::sqrt(3.0) / 2;
  Eigen::Matrix<double, 3, 6> S;
  S << 0, h, h, 0, -h, -h, -kfl, -kfl / 2, kfl / 2, kfl, kfl / 2, -kfl / 2, kt, -kt, kt, -kt, kt, -kt;
  CHECK((torque_map(hexacopter(kPi / 2), -1) - S).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("eq. (3): det(A~2 A~2^T) closed form equals the numeric determinant", "[analysis][kernel]") {
  for (double deg : {20.0, 47.0, 60.0, 73.0, 80.0, 89.0, 95.0, 120.0}) {
    const TorqueMap A2 = torque_map(hexacopter(rad(deg)), 1);  // rotor 2 removed (0-based 1)
    const double num = Eigen::Matrix3d(A2 * A2.transpose()).determinant();
    const double cf = eq3_determinant(table1(), rad(deg));
    INFO("theta = " << deg << " deg");
    CHECK(num == Approx(cf).epsilon(1e-10));
    CHECK(cf > 0);  // eq. (3): nonzero for 0 <= |theta - pi/2| < pi/2
  }
}

TEST_CASE("eqs. (4)-(5) and Lemma 1: the printed kernel vector is in N(A~2) and positive", "[analysis][kernel]") {
  for (double deg : {50.0, 60.0, 73.0, 85.0, 89.0, 110.0}) {
    const double th = rad(deg), al = eq5_alpha(table1(), th);
    REQUIRE(std::abs(al) > 0);
    REQUIRE(std::abs(al) < 1);  // Lemma 1 hypothesis |tan theta| > k_t / (sqrt3 l k_f)
    const double w4 = 0.5 * std::abs(2 * al / (1 + al));  // inside Lemma 1's interval
    const Eigen::Matrix<double, 5, 1> w = eq45_kernel_vector(table1(), th, w4);
    const TorqueMap A2 = torque_map(hexacopter(th), 1);
    INFO("theta = " << deg << " alpha = " << al << " w = " << w.transpose());
    CHECK((A2 * w).norm() < 1e-13 * A2.norm() * w.norm());  // eqs. (4)-(5): A~2 w = 0
    CHECK(w.minCoeff() > 0);                                 // Lemma 1
    // Hence the LP must find a positive margin as well (Theorem 2).
    CHECK(positive_kernel_test(A2).fault_tolerant());
  }
}

TEST_CASE("Sec. III-A: the standard configuration fails the LP test for every failed rotor", "[analysis][kernel]") {
  // Exact standard matrix (cos 90 deg = 0 exactly): N(A~2) = span{[1 0 1 0 0], [0 1 0 0 1]}
  // (Sec. III-A), so w_4 = 0 for every kernel vector: exact margin t* = 0.
  const double kfl = 0.0667 * 0.275, kt = 0.0346, h = kfl * std::sqrt(3.0) / 2;
  TorqueMap S(3, 6);
  S << 0, h, h, 0, -h, -h, -kfl, -kfl / 2, kfl / 2, kfl, kfl / 2, -kfl / 2, kt, -kt, kt, -kt, kt, -kt;
  const PositiveKernelReport nominal = positive_kernel_test(S);
  CHECK(nominal.fault_tolerant());  // Theorem 1: w = 1 in N(A), rank 3
  CHECK(*nominal.margin == Approx(1.0 / 6));  // w = 1/6 * 1 is optimal: t* <= 1/m
  for (int j = 0; j < 6; ++j) {
    TorqueMap Sj(3, 5);
    for (int i = 0, k = 0; i < 6; ++i)
      if (i != j) Sj.col(k++) = S.col(i);
    const PositiveKernelReport r = positive_kernel_test(Sj);
    INFO("failed rotor " << j << ": " << r.message);
    CHECK(r.status == KernelStatus::kNoPositiveKernel);
    REQUIRE(r.margin);
    CHECK(*r.margin == 0.0);  // exact arithmetic: the opposite rotor's weight is forced to 0
    CHECK(r.rank == 3);
    CHECK(r.kernel_vector.size() == 5);
    CHECK(std::abs(r.kernel_vector(((j + 3) % 6) > j ? (j + 3) % 6 - 1 : (j + 3) % 6)) < 1e-15);
  }
  // The same through the airframe path at theta = pi/2 in double (cos = 6e-17): labelled status.
  const FaultToleranceReport rep = single_failure_analysis(hexacopter(kPi / 2));
  CHECK(rep.nominal.fault_tolerant());
  CHECK_FALSE(rep.all_fault_tolerant);
  for (const auto& r : rep.single_failure) {
    CHECK(r.status == KernelStatus::kNoPositiveKernel);
    CHECK(r.margin);
    CHECK(std::abs(*r.margin) < 1e-12);
  }
}

TEST_CASE("theta = 73 deg passes for every failed rotor with equal margins (symmetry)", "[analysis][kernel]") {
  const FaultToleranceReport rep = single_failure_analysis(hexacopter(rad(73)));
  REQUIRE(rep.all_fault_tolerant);
  REQUIRE(rep.worst_margin);
  const double m0 = *rep.single_failure[0].margin;
  CHECK(m0 > 1e-3);
  for (int j = 0; j < 6; ++j) {
    const PositiveKernelReport& r = rep.single_failure[static_cast<size_t>(j)];
    INFO("rotor " << j << ": " << r.message);
    CHECK(r.failed_rotor == j);
    CHECK(r.rank == 3);
    REQUIRE(r.condition_number);
    CHECK(std::isfinite(*r.condition_number));
    CHECK(*r.margin == Approx(m0).epsilon(1e-9));  // hexagonal symmetry
    // kernel vector: sum 1, >= t*, in the kernel (LP constraints, checked independently)
    CHECK(r.kernel_vector.sum() == Approx(1.0).epsilon(1e-12));
    CHECK(r.kernel_vector.minCoeff() >= *r.margin - 1e-12);
    CHECK((torque_map(hexacopter(rad(73)), j) * r.kernel_vector).norm() < 1e-14);
    CHECK(r.column_rotor.size() == 5);
    // Independent formulation of the same LP (Eigen enumeration over the 2-D kernel).
    CHECK(*r.margin == Approx(margin_by_enumeration(torque_map(hexacopter(rad(73)), j))).epsilon(1e-9));
  }
  CHECK(rep.nominal.fault_tolerant());
  CHECK(*rep.nominal.margin == Approx(1.0 / 6).epsilon(1e-12));  // 1 in N(A(theta)) (Sec. III-B)
}

TEST_CASE("single_failure_analysis names the worst rotor of a perturbed hexagon", "[analysis][kernel]") {
  const Airframe a = with_uniform_tilt(perturbed_hexacopter(), rad(73));
  const FaultToleranceReport rep = single_failure_analysis(a);
  REQUIRE(rep.worst_margin);
  int w = 0;
  for (int j = 1; j < 6; ++j)  // argmin recomputed from the individual reports
    if (*rep.single_failure[static_cast<size_t>(j)].margin < *rep.single_failure[static_cast<size_t>(w)].margin) w = j;
  CHECK(rep.worst_rotor == w);
  CHECK(*rep.worst_margin == *rep.single_failure[static_cast<size_t>(w)].margin);
  CHECK(rep.all_fault_tolerant);
}

TEST_CASE("LP margin equals the enumeration across angles and on a perturbed hexagon", "[analysis][kernel]") {
  for (double deg : {35.0, 47.0, 55.0, 65.0, 80.0, 88.0, 100.0, 125.0}) {
    for (const Airframe& a : {hexacopter(rad(deg)), with_uniform_tilt(perturbed_hexacopter(), rad(deg))})
      for (int j = 0; j < 6; ++j) {
        const TorqueMap A = torque_map(a, j);
        const PositiveKernelReport r = positive_kernel_test(A);
        INFO("theta " << deg << " rotor " << j << " " << r.message);
        REQUIRE(r.margin);
        CHECK(*r.margin == Approx(margin_by_enumeration(A)).margin(1e-12));
        CHECK(r.fault_tolerant() == (*r.margin > 1e-9));
      }
  }
}

TEST_CASE("at the singular angle the positive kernel is lost (|alpha| = 1)", "[analysis][kernel]") {
  // Sec. III-B: alpha = 1 gives w_1 = 0 for every kernel vector of A~2.
  const double ts = singular_angle(table1());
  CHECK(eq5_alpha(table1(), ts) == Approx(1.0).epsilon(1e-14));
  const PositiveKernelReport r = positive_kernel_test(hexacopter(ts), 1);
  INFO(r.message);
  CHECK(r.status == KernelStatus::kNoPositiveKernel);
  CHECK(std::abs(*r.margin) < 1e-9);
  // Just off the singular angle the margin is positive again on both sides.
  CHECK(positive_kernel_test(hexacopter(ts - 0.05), 1).fault_tolerant());
  CHECK(positive_kernel_test(hexacopter(ts + 0.05), 1).fault_tolerant());
}

TEST_CASE("kernel test: rank deficiency, no kernel, bad input", "[analysis][kernel]") {
  // Hand example: two columns only -> rank 2 < 3.
  TorqueMap A(3, 2);
  A << 1, -1, 0, 0, 0, 0;
  const PositiveKernelReport r = positive_kernel_test(A);
  CHECK(r.status == KernelStatus::kRankDeficient);
  CHECK_FALSE(r.condition_number);
  // 3 independent columns: N(A) = {0}, LP infeasible.
  const PositiveKernelReport r3 = positive_kernel_test(TorqueMap(Eigen::Matrix3d::Identity()));
  CHECK(r3.status == KernelStatus::kNoKernel);
  CHECK_FALSE(r3.margin);
  CHECK(r3.kernel_vector.size() == 0);
  // Quadrotor "+" preset (Nam et al. Table 1) with one rotor failed: 3 columns of rank 3.
  const Airframe quad = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  CHECK(positive_kernel_test(quad, 3).status == KernelStatus::kNoKernel);
  CHECK(positive_kernel_test(quad, std::nullopt).fault_tolerant());  // +-pairs: w = 1 (hand: rows sum to 0)
  CHECK_THROWS_WITH(positive_kernel_test(hexacopter(1.2), 6), Catch::Contains("failed_rotor"));
  CHECK_THROWS_WITH(positive_kernel_test(hexacopter(1.2), -1), Catch::Contains("failed_rotor"));
  PositiveKernelOptions bad;
  bad.rank_tolerance = 0;
  CHECK_THROWS_WITH(positive_kernel_test(A, bad), Catch::Contains("rank_tolerance"));
  bad = {};
  bad.margin_tolerance = -1;
  CHECK_THROWS_WITH(positive_kernel_test(A, bad), Catch::Contains("margin_tolerance"));
  TorqueMap nan(3, 6);
  nan.setConstant(std::nan(""));
  CHECK_THROWS_AS(positive_kernel_test(nan), std::invalid_argument);
}

TEST_CASE("positive kernel with reversible rotors: their weights are free (u = u+ - u-)", "[analysis][kernel][reversible]") {
  // A = [e1, e2, e3, -(e1 + e2)]: A w = 0 forces w1 = w2 = w4 and w3 = 0 (hand elimination).
  TorqueMap A(3, 4);
  A << 1, 0, 0, -1,  //
      0, 1, 0, -1,   //
      0, 0, 1, 0;
  // All fixed-sign: w3 = 0 caps t* at 0 -> no positive kernel (e3 points one way only).
  const PositiveKernelReport fixed = positive_kernel_test(A);
  CHECK(fixed.status == KernelStatus::kNoPositiveKernel);
  REQUIRE(fixed.margin);
  CHECK(*fixed.margin == Approx(0.0).margin(1e-15));
  // Column 3 reversible: w3 free; the fixed-sign weights w1 = w2 = w4 sum to 1 -> t* = 1/3.
  const PositiveKernelReport rev = positive_kernel_test(A, {}, rotor_bit(2));
  CHECK(rev.status == KernelStatus::kFaultTolerant);
  REQUIRE(rev.margin);
  CHECK(*rev.margin == Approx(1.0 / 3.0).epsilon(1e-12));
  // Every column reversible: span(A) = R^3 decides (rank 3), no LP margin.
  const PositiveKernelReport all = positive_kernel_test(A, {}, 0xF);
  CHECK(all.status == KernelStatus::kFaultTolerant);
  CHECK_FALSE(all.margin);
  TorqueMap flat(3, 2);
  flat << 1, 0, 0, 1, 0, 0;  // rank 2
  CHECK(positive_kernel_test(flat, {}, 0x3).status == KernelStatus::kRankDeficient);
}

TEST_CASE("reversible_columns: the k-th healthy rotor's bit", "[analysis][kernel][reversible]") {
  Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper_x.toml");
  a.rotors[2].command_min = -a.rotors[2].command_max;  // rotor 2 (0-based) reversible
  CHECK(reversible_columns(a, 0) == rotor_bit(2));
  // Rotor 1 failed: healthy rotors 0, 2, 3 -> rotor 2 is column 1.
  CHECK(reversible_columns(a, rotor_bit(1)) == rotor_bit(1));
  // Rotor 3 failed: rotor 2 is still column 2.
  CHECK(reversible_columns(a, rotor_bit(3)) == rotor_bit(2));
  // The airframe overload passes them on: column_rotor is unchanged (one column per healthy rotor).
  const PositiveKernelReport r = positive_kernel_test(a, 1);
  CHECK(r.columns == 3);
  CHECK(r.column_rotor == std::vector<int>{0, 2, 3});
}
