// NdiFtc::compute is a real-time step (brief: noexcept, no heap allocation, no virtual dispatch):
// checked at compile time (noexcept, not polymorphic) and at run time by counting every
// malloc / operator new of the test executable (Eigen allocates through malloc; the executable
// is linked with -Wl,--wrap=malloc, tests/support/alloc_counter.hpp).
#include <catch2/catch.hpp>

#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/airframe_io.hpp"


using namespace ftmr;

static_assert(noexcept(std::declval<NdiFtc&>().compute(std::declval<const State&>(),
                                                       std::declval<const AttitudeReference&>(), 1e-3)),
              "NdiFtc::compute must be noexcept");
static_assert(!std::is_polymorphic<NdiFtc>::value, "NdiFtc must not use virtual dispatch");
static_assert(noexcept(ndi_terms(std::declval<const QuadFaultModel&>(), std::declval<const PaperFrameState&>())),
              "ndi_terms must be noexcept");

TEST_CASE("NdiFtc::compute does not allocate (PD, SMC, BSC, ok, singular and invalid paths)", "[control][alloc]") {
  const Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  for (int failed : {3, 0}) {  // yaw_offset 0 (copy path) and a rotated paper frame
    const QuadFaultModel q = quad_fault_model(a, failed).model;
    for (VirtualControl law : {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC}) {
      NdiFtcOptions o;
      o.law = law;
      NdiFtc ftc(q, o);  // construction may allocate (validation messages); the step must not
      State x = State::Zero();
      x[kZ] = 3;
      x[kPhi] = 0.3;
      x[kR] = 4.0;
      State singular = x;
      singular[kPhi] = 1.5707963267948966;
      State invalid = x;
      invalid[kTheta] = std::numeric_limits<double>::quiet_NaN();
      AttitudeReference ref;
      ref.phi = 0.35;
      ref.z = 3.1;
      const long before = ftmr::test::allocation_count();
      double sink = 0;
      int ok = 0;
      for (int k = 0; k < 100; ++k) {
        x[kPhi] += 1e-4;
        const NdiOutput out = ftc.compute(x, ref, 1e-3);
        ok += out.status == NdiStatus::kOk;
        sink += out.u[0];
        sink += ftc.compute(singular, ref, 1e-3).u[0];
        sink += ftc.compute(invalid, ref, 1e-3).u[0];
      }
      const long after = ftmr::test::allocation_count();  // before INFO (its message allocates)
      INFO(to_string(law) << ", failed rotor " << failed);
      CHECK(after == before);
      CHECK(ok == 100);
      CHECK(sink > 0);
    }
  }
  // The counter itself can fail: a std::vector and a heap Eigen matrix are counted.
  const long b0 = ftmr::test::allocation_count();
  std::vector<double> v(1000, 1.0);
  asm volatile("" : : "g"(v.data()) : "memory");
  const long b1 = ftmr::test::allocation_count();
  Eigen::MatrixXd heap = Eigen::MatrixXd::Ones(40, 40);
  asm volatile("" : : "g"(heap.data()) : "memory");
  CHECK(b1 > b0);
  CHECK(ftmr::test::allocation_count() > b1);
}
