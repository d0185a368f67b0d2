// Worst-case torque effort f (Fig. 4, docs/papers.md H7) and its inner problem g(q).
#include "ftmr/analysis/worst_case_torque.hpp"

#include <Eigen/QR>
#include <catch2/catch.hpp>
#include <random>

#include "analysis_test_util.hpp"
#include "ftmr/analysis/fault_tolerance.hpp"

using namespace ftmr;
using namespace ftmr::analysis;
using namespace ftmr_test;

namespace {

AllocMap alloc_map(const Airframe& a, int j, bool with_thrust) {
  const WrenchMap W = effectiveness(a, j >= 0 ? rotor_bit(j) : 0u, FailedColumns::kRemoved);
  AllocMap M(with_thrust ? 4 : 3, W.cols());
  M.topRows(3) = W.topRows(3);
  if (with_thrust) M.row(3) = W.row(5);
  return M;
}

/// max over a 20k-point Fibonacci sphere of g(q_max s) (torque only), or empty if some point is infeasible.
std::optional<double> sampled_f(const AllocMap& M, double q_max, int N = 20000) {
  double best = 0;
  for (int k = 0; k < N; ++k) {
    const MinNormAllocation a = min_norm_nonnegative_allocation(M, AllocTarget(q_max * fibonacci(k, N)));
    if (!a.feasible) return std::nullopt;
    best = std::max(best, *a.norm);
  }
  return best;
}

}  // namespace

TEST_CASE("Example 1: A+ q, the minimum-norm u >= 0, and infeasibility after rotor 2 fails", "[analysis][wct]") {
  // l = k_f = k_t = 1, standard configuration (Sec. III-A matrix with exact zeros).
  const double h = std::sqrt(3.0) / 2;
  AllocMap A(3, 6);
  A << 0, h, h, 0, -h, -h, -1, -0.5, 0.5, 1, 0.5, -0.5, 1, -1, 1, -1, 1, -1;
  const Eigen::Vector3d q(h, -0.5, -1);
  const Eigen::MatrixXd Ad = A;
  const Eigen::VectorXd up = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(Ad).solve(Eigen::VectorXd(q));
  Eigen::VectorXd expect(6);
  expect << 0, 0.5, 0, 0, -0.5, 0;  // Example 1: A+ q
  CHECK((up - expect).norm() < 1e-14);
  const MinNormAllocation a = min_norm_nonnegative_allocation(A, AllocTarget(q));
  REQUIRE(a.feasible);
  Eigen::VectorXd u0(6);
  u0 << 0, 1, 0, 0, 0, 0;  // Example 1: u0 = A+ q + [0 1/2 0 0 1/2 0]
  CHECK((Eigen::VectorXd(a.u) - u0).norm() < 1e-12);
  CHECK(*a.norm == Approx(1.0));
  // Rotor 2 fails: (A~2)+ q = [0 0 0 -1 0] and no u >= 0 exists.
  AllocMap A2(3, 5);
  A2 << A.col(0), A.col(2), A.col(3), A.col(4), A.col(5);
  const Eigen::MatrixXd A2d = A2;
  const Eigen::VectorXd up2 = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(A2d).solve(Eigen::VectorXd(q));
  Eigen::VectorXd e2(5);
  e2 << 0, 0, 0, -1, 0;
  CHECK((up2 - e2).norm() < 1e-14);
  const MinNormAllocation b = min_norm_nonnegative_allocation(A2, AllocTarget(q));
  CHECK_FALSE(b.feasible);
  CHECK_FALSE(b.norm);
  CHECK_FALSE(brute_force_min_norm(A2d, q));  // independent: no support works
}

TEST_CASE("g(q): Lawson-Hanson LDP equals the support enumeration, and is homogeneous", "[analysis][wct]") {
  std::mt19937 rng(12345);
  std::normal_distribution<double> nd;
  for (const Airframe& base : {hexacopter_preset(), perturbed_hexacopter()})
    for (double deg : {60.0, 73.0, 85.0, 110.0})
      for (int j = -1; j < 6; ++j)
        for (bool thrust : {false, true}) {
          const AllocMap M = alloc_map(with_uniform_tilt(base, rad(deg)), j, thrust);
          for (int t = 0; t < 8; ++t) {
            AllocTarget b(M.rows());
            for (int i = 0; i < 3; ++i) b(i) = 0.01 * nd(rng);
            if (thrust) b(3) = 13.72 * (0.5 + 0.1 * t);
            const MinNormAllocation a = min_norm_nonnegative_allocation(M, b);
            const auto ref = brute_force_min_norm(Eigen::MatrixXd(M), Eigen::VectorXd(b));
            INFO("theta " << deg << " j " << j << " thrust " << thrust << " b " << b.transpose());
            REQUIRE(a.feasible == ref.has_value());
            if (!ref) continue;
            CHECK(*a.norm == Approx(*ref).epsilon(1e-8));
            CHECK(Eigen::VectorXd(a.u).minCoeff() >= 0);
            CHECK((M * a.u - b).norm() < 1e-9 * (1 + b.norm()));
            if (!thrust) {  // positive homogeneity g(lambda q) = lambda g(q)
              const MinNormAllocation s = min_norm_nonnegative_allocation(M, AllocTarget(3.5 * b));
              CHECK(*s.norm == Approx(3.5 * *a.norm).epsilon(1e-9));
            }
          }
        }
}

TEST_CASE("f at 73 deg: the optimiser matches a 20k-point sphere sampling", "[analysis][wct]") {
  WorstCaseTorqueOptions o;
  o.q_max = 0.01;  // Example 2
  for (const Airframe& a : {hexacopter(rad(73)), with_uniform_tilt(perturbed_hexacopter(), rad(73))})
    for (int j = 0; j < 6; ++j) {
      const WorstCaseTorqueReport r = worst_case_torque(a, j, o);
      INFO("rotor " << j << ": " << r.message);
      REQUIRE(r.status == WorstCaseStatus::kFinite);
      const auto s = sampled_f(alloc_map(a, j, false), o.q_max);
      REQUIRE(s);
      CHECK(*r.f >= *s * (1 - 1e-9));  // never below a sampled lower bound of the max
      CHECK(*r.f <= *s * 1.01);         // and within 1 % (the sampling's own resolution)
      REQUIRE(r.q_wc);
      CHECK(r.q_wc->norm() == Approx(1.0));
      CHECK(*r.f == Approx(Eigen::VectorXd(r.u_wc).norm()).epsilon(1e-9));
      CHECK(r.evaluations > 0);
    }
}

TEST_CASE("f matches the sphere sampling off 73 deg, also on a perturbed hexagon", "[analysis][wct]") {
  for (double deg : {35.0, 85.0, 125.0})
    for (const Airframe& base : {hexacopter_preset(), perturbed_hexacopter()})
      for (int j = 0; j < 6; ++j) {
        const Airframe a = with_uniform_tilt(base, rad(deg));
        const WorstCaseTorqueReport r = worst_case_torque(a, j);
        const auto s = sampled_f(alloc_map(a, j, false), 0.01);
        INFO(deg << " deg, rotor " << j << ": " << r.message);
        REQUIRE(s.has_value() == (r.status == WorstCaseStatus::kFinite));
        if (!s) continue;
        CHECK(*r.f >= *s * (1 - 1e-9));
        CHECK(*r.f <= *s * 1.01);
      }
}

TEST_CASE("f is symmetric over failed rotors and deterministic for a seed", "[analysis][wct]") {
  const Airframe a = hexacopter(rad(73));
  WorstCaseTorqueOptions o;
  const double f0 = *worst_case_torque(a, 0, o).f;
  for (int j = 1; j < 6; ++j) CHECK(*worst_case_torque(a, j, o).f == Approx(f0).epsilon(5e-3));
  o.global_method = GlobalMethod::kMlslLds;
  o.seed = 7;
  const WorstCaseTorqueReport m1 = worst_case_torque(a, 2, o), m2 = worst_case_torque(a, 2, o);
  CHECK(*m1.f == *m2.f);  // same seed, same result
  CHECK(*m1.f == Approx(f0).epsilon(1e-2));
}

TEST_CASE("f grows without bound toward 90 deg and is unbounded at 90 deg and at theta_s", "[analysis][wct]") {
  // Fig. 4: as theta -> pi/2 the effort for the worst-case torque blows up.
  WorstCaseTorqueOptions o;
  double prev = 0;
  for (double deg : {75.0, 80.0, 85.0, 88.0, 89.0, 89.5, 89.9}) {
    const WorstCaseTorqueReport r = worst_case_torque(hexacopter(rad(deg)), 1, o);
    INFO(deg << " deg: " << r.message);
    REQUIRE(r.status == WorstCaseStatus::kFinite);
    CHECK(*r.f > prev);
    prev = *r.f;
  }
  const WorstCaseTorqueReport v = worst_case_torque(hexacopter(kPi / 2), 1, o);
  INFO(v.message);
  CHECK(v.status == WorstCaseStatus::kUnbounded);
  CHECK_FALSE(v.f);
  REQUIRE(v.q_wc);  // an infeasible direction, checked independently:
  CHECK_FALSE(brute_force_min_norm(Eigen::MatrixXd(alloc_map(hexacopter(kPi / 2), 1, false)), *v.q_wc));
  const WorstCaseTorqueReport s = worst_case_torque(hexacopter(singular_angle(table1())), 1, o);
  CHECK(s.status == WorstCaseStatus::kUnbounded);
  // Consistent with the LP test (Theorem 1) at the same angles.
  CHECK_FALSE(positive_kernel_test(hexacopter(kPi / 2), 1).fault_tolerant());
}

TEST_CASE("torque-plus-thrust variant is labelled and bounded below by the torque-only one", "[analysis][wct]") {
  const Airframe a = hexacopter(rad(73));
  WorstCaseTorqueOptions o;
  o.variant = WorstCaseVariant::kTorqueAndThrust;
  o.thrust = a.weight();
  const WorstCaseTorqueReport r = worst_case_torque(a, 0, o);
  INFO(r.message);
  REQUIRE(r.status == WorstCaseStatus::kFinite);
  CHECK(r.variant == WorstCaseVariant::kTorqueAndThrust);
  CHECK(std::string(to_string(r.variant)) == "torque_and_thrust");
  // Extra equality constraint: g_T(q) >= g(q) for every q, so f_T >= f.
  const WorstCaseTorqueReport t = worst_case_torque(a, 0, WorstCaseTorqueOptions{});
  CHECK(*r.f >= *t.f);
  // Sampling cross-check on the 4-row problem.
  const AllocMap M = alloc_map(a, 0, true);
  double best = 0;
  for (int k = 0; k < 5000; ++k) {
    AllocTarget b(4);
    b << 0.01 * fibonacci(k, 5000), a.weight();
    best = std::max(best, *min_norm_nonnegative_allocation(M, b).norm);
  }
  CHECK(*r.f >= best * (1 - 1e-9));
  CHECK(*r.f <= best * 1.01);
}

TEST_CASE("worst-case torque: bad options are rejected by name", "[analysis][wct]") {
  WorstCaseTorqueOptions o;
  o.q_max = 0;
  CHECK_THROWS_WITH(worst_case_torque(hexacopter(1.2), 0, o), Catch::Contains("q_max"));
  o = {};
  o.variant = WorstCaseVariant::kTorqueAndThrust;
  CHECK_THROWS_WITH(worst_case_torque(hexacopter(1.2), 0, o), Catch::Contains("thrust"));
  o = {};
  o.global_evaluations = 1;
  CHECK_THROWS_WITH(worst_case_torque(hexacopter(1.2), 0, o), Catch::Contains("global_evaluations"));
  CHECK_THROWS_WITH(worst_case_torque(hexacopter(1.2), 6, WorstCaseTorqueOptions{}), Catch::Contains("failed_rotor"));
}
