// The hot paths documented as allocation-free really do not allocate (operator new and malloc
// counted, tests/support/alloc_counter.hpp).
#include <catch2/catch.hpp>

#include "alloc_counter.hpp"
#include <cstdlib>
#include <Eigen/Core>
#include <vector>
#include <new>

#include "analysis_test_util.hpp"
#include "ftmr/analysis/min_thrust.hpp"
#include "ftmr/analysis/worst_case_torque.hpp"

using namespace ftmr;
using namespace ftmr::analysis;

TEST_CASE("min_vertical_thrust(W, j) and min_norm_nonnegative_allocation do not allocate", "[analysis][alloc]") {
  const WrenchMap W = effectiveness(ftmr_test::hexacopter(ftmr_test::rad(73)));
  AllocMap M = W.topRows<3>().rightCols(5);
  const AllocTarget q = Vec3(0.003, -0.007, 0.005);
  const MinThrustOptions o;
  const long before = ftmr::test::allocation_count();
  double sink = 0;
  for (int k = 0; k < 10; ++k) {
    const MinThrustReport r = min_vertical_thrust(W, 1, o);  // finite case: message "ok" (SSO)
    sink += *r.min_thrust;
    const MinNormAllocation a = min_norm_nonnegative_allocation(M, q);
    sink += *a.norm;
  }
  CHECK(ftmr::test::allocation_count() == before);
  CHECK(sink > 0);
  // The counter itself works: a std::vector and a heap Eigen matrix are counted.
  const long b2 = ftmr::test::allocation_count();
  std::vector<double> big(1000, 1.0);
  const long b3 = ftmr::test::allocation_count();
  CHECK(big.size() == 1000);
  CHECK(b3 > b2);
  const long b4 = ftmr::test::allocation_count();
  Eigen::MatrixXd heap = Eigen::MatrixXd::Ones(40, 40);
  asm volatile("" : : "g"(heap.data()) : "memory");  // keep the allocation observable
  const long b5 = ftmr::test::allocation_count();
  CHECK(heap.sum() == 1600.0);
  CHECK(b5 > b4);
}
