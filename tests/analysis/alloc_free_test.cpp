// The hot paths documented as allocation-free really do not allocate (global operator new counted).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <Eigen/Core>
#include <vector>
#include <new>

#include "analysis_test_util.hpp"
#include "ftmr/analysis/min_thrust.hpp"
#include "ftmr/analysis/worst_case_torque.hpp"

namespace {
long g_allocations = 0;
}

// Eigen allocates through std::malloc (aligned_malloc), not operator new: the test executable is
// linked with -Wl,--wrap=malloc (tests/analysis/CMakeLists.txt), which routes every malloc call
// of the statically linked ftmr libraries through this counter.
extern "C" void* __real_malloc(std::size_t n);
extern "C" void* __wrap_malloc(std::size_t n) {
  ++g_allocations;
  return __real_malloc(n);
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = __real_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace ftmr;
using namespace ftmr::analysis;

TEST_CASE("min_vertical_thrust(W, j) and min_norm_nonnegative_allocation do not allocate", "[analysis][alloc]") {
  const WrenchMap W = effectiveness(ftmr_test::hexacopter(ftmr_test::rad(73)));
  AllocMap M = W.topRows<3>().rightCols(5);
  const AllocTarget q = Vec3(0.003, -0.007, 0.005);
  const MinThrustOptions o;
  const long before = g_allocations;
  double sink = 0;
  for (int k = 0; k < 10; ++k) {
    const MinThrustReport r = min_vertical_thrust(W, 1, o);  // finite case: message "ok" (SSO)
    sink += *r.min_thrust;
    const MinNormAllocation a = min_norm_nonnegative_allocation(M, q);
    sink += *a.norm;
  }
  CHECK(g_allocations == before);
  CHECK(sink > 0);
  // The counter itself works: a std::vector and a heap Eigen matrix are counted.
  const long b2 = g_allocations;
  std::vector<double> big(1000, 1.0);
  const long b3 = g_allocations;
  CHECK(big.size() == 1000);
  CHECK(b3 > b2);
  const long b4 = g_allocations;
  Eigen::MatrixXd heap = Eigen::MatrixXd::Ones(40, 40);
  asm volatile("" : : "g"(heap.data()) : "memory");  // keep the allocation observable
  const long b5 = g_allocations;
  CHECK(heap.sum() == 1600.0);
  CHECK(b5 > b4);
}
