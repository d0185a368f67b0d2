// Tilt sweep and recommendations (Example 2, Figs. 4-6, paper-notes items 8, 10-12).
#include "ftmr/analysis/tilt_sweep.hpp"

#include <catch2/catch.hpp>

#include "analysis_test_util.hpp"
#include "ftmr/analysis/symmetric_hexagon.hpp"

using namespace ftmr;
using namespace ftmr::analysis;
using namespace ftmr_test;

namespace {

bool finite_or_empty(const std::optional<double>& v) { return !v || std::isfinite(*v); }

void check_no_nan(const TiltSweepReport& r) {
  for (const TiltSample& s : r.samples) {
    CHECK(std::isfinite(s.theta));
    CHECK(std::isfinite(s.thrust_loss));
    CHECK(finite_or_empty(s.nominal_min_thrust));
    CHECK(finite_or_empty(s.min_kernel_margin));
    CHECK(finite_or_empty(s.worst_min_thrust));
    CHECK(finite_or_empty(s.worst_f));
    for (const FailureSample& f : s.failures) {
      CHECK(finite_or_empty(f.kernel_margin));
      CHECK(finite_or_empty(f.min_thrust));
      CHECK(finite_or_empty(f.worst_case_f));
      CHECK(finite_or_empty(f.condition_number));
    }
  }
}

}  // namespace

TEST_CASE("default sweep of the paper hexacopter: Example 2", "[analysis][sweep]") {
  const Airframe a = hexacopter_preset();
  TiltSweepOptions o;  // 60..120 deg, 0.5 deg, every rotor, q_max = 0.01 N m (Example 2)
  const TiltSweepReport r = tilt_sweep(a, o);
  INFO(r.message);
  check_no_nan(r);
  CHECK(r.samples.size() == 121);
  CHECK(r.symmetric_hexagon);
  REQUIRE(r.closed_form_singular_angle);
  CHECK(*r.closed_form_singular_angle == Approx(singular_angle(table1())));
  // 90 deg is the only singular angle inside 60..120 (theta_s = 47.4 deg, mirror 132.6 deg).
  REQUIRE(r.singular_angles.size() == 1);
  CHECK(r.singular_angles[0] == Approx(kPi / 2).margin(1e-6));
  // Example 2: the failure-case minimum thrust is minimised at theta_m = 1.27 rad = 73 deg.
  REQUIRE(r.min_failure_thrust.found);
  CHECK(r.min_failure_thrust.theta == Approx(1.27).margin(0.02));
  REQUIRE(r.min_failure_thrust.branch);
  CHECK(r.min_failure_thrust.branch->adjacent_to_vertical);
  CHECK(r.min_failure_thrust.branch->upper == Approx(kPi / 2).margin(1e-6));
  CHECK(r.min_failure_thrust.theta < kPi / 2);  // tie with the mirror is broken toward < 90 deg
  // Fig. 6 / paper-notes item 8: thrust loss there about 4-5 %.
  const double loss = thrust_loss(r.min_failure_thrust.theta);
  CHECK(loss > 0.04);
  CHECK(loss < 0.05);
  // f minimiser close to but not equal to the thrust minimiser (paper-notes item 10).
  REQUIRE(r.min_worst_case_torque.found);
  CHECK(std::abs(r.min_worst_case_torque.theta - kPi / 2) > rad(5));
  // Design: closest to 90 deg with failure-case v_min <= m g.
  CHECK(r.status == SweepStatus::kOk);
  REQUIRE(r.design.found);
  REQUIRE(r.design.value);
  CHECK(*r.design.value <= r.weight);
  CHECK(*r.design.value > 0.99 * r.weight);  // refined to the boundary
  CHECK(std::abs(r.design.theta - kPi / 2) < std::abs(r.min_failure_thrust.theta - kPi / 2));
  REQUIRE(r.design_within_command_max);
  REQUIRE(r.design_max_command);
  CHECK(r.branches.size() == 2);
}
