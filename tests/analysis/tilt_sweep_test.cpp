// Tilt sweep and recommendations (Example 2, Figs. 4-6, docs/papers.md H8, H10-H12).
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
  // Fig. 6 / docs/papers.md H8: thrust loss there about 4-5 %.
  const double loss = thrust_loss(r.min_failure_thrust.theta);
  CHECK(loss > 0.04);
  CHECK(loss < 0.05);
  // f minimiser close to but not equal to the thrust minimiser (docs/papers.md H10).
  REQUIRE(r.min_worst_case_torque.found);
  CHECK(r.min_worst_case_torque.theta == Approx(rad(72.5)).margin(rad(3)));  // Fig. 4: minimum near 73 deg
  CHECK(r.min_worst_case_torque.theta < kPi / 2);
  CHECK(r.min_worst_case_torque.note.find("torque_only") != std::string::npos);
  for (const TiltSample& s : r.samples)  // refined value no worse than any grid value
    if (s.worst_f) CHECK(*r.min_worst_case_torque.value <= *s.worst_f * (1 + 1e-9));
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

TEST_CASE("sweep through the singular angle: two branches below 90 deg, the degenerate one is not chosen",
          "[analysis][sweep]") {
  TiltSweepOptions o;
  o.theta_min = rad(5);
  o.theta_max = rad(120);
  o.theta_step = rad(1);
  o.compute_worst_case_torque = false;
  const TiltSweepReport r = tilt_sweep(hexacopter_preset(), o);
  INFO(r.message);
  check_no_nan(r);
  CHECK_FALSE(r.min_worst_case_torque.found);
  // Remark 2 (docs/papers.md H9): theta_s = atan(k_t / (sqrt3 l k_f)) = 47.44 deg. The numeric
  // detection (golden section on the LP margin) must agree with the closed form.
  REQUIRE(r.singular_angles.size() == 2);
  CHECK(r.singular_angles[0] == Approx(singular_angle(table1())).margin(1e-6));
  CHECK(r.singular_angles[1] == Approx(kPi / 2).margin(1e-6));
  REQUIRE(r.branches.size() == 3);
  CHECK_FALSE(r.branches[0].adjacent_to_vertical);  // (5, 47.4) deg: degenerate branch
  CHECK(r.branches[1].adjacent_to_vertical);        // (47.4, 90) deg
  CHECK(r.branches[2].adjacent_to_vertical);        // (90, 120) deg
  CHECK(r.branches[0].label.find("degenerate") != std::string::npos);
  // docs/papers.md H11: below theta_s the bound keeps falling toward flat rotors, lower than the
  // interior optimum; the recommendation must still come from the branch next to vertical.
  double low = 1e300;
  for (const TiltSample& s : r.samples)
    if (s.theta < r.singular_angles[0] && s.worst_min_thrust) low = std::min(low, *s.worst_min_thrust);
  REQUIRE(r.min_failure_thrust.found);
  CHECK(low < *r.min_failure_thrust.value);
  CHECK(r.min_failure_thrust.theta > r.singular_angles[0]);
  CHECK(r.min_failure_thrust.theta == Approx(1.27).margin(0.02));  // Example 2
  // The refined optimum is no worse than any grid sample on its branch.
  for (const TiltSample& s : r.samples)
    if (s.theta > r.branches[1].lower && s.theta < r.branches[1].upper && s.worst_min_thrust)
      CHECK(*r.min_failure_thrust.value <= *s.worst_min_thrust * (1 + 1e-12));
}

TEST_CASE("realistic torque/thrust ratio: no angle works (docs/papers.md H12)", "[analysis][sweep]") {
  // Same hexagon with a typical propeller ratio c = 0.016 m (RotorS firefly, data/airframes/rotors_firefly.toml) and
  // q_max = 0.05 N m over practical tilts 10..170 deg: the failure-case v_min exceeds m g everywhere.
  Airframe a = hexacopter_preset();
  for (Rotor& rot : a.rotors) rot.moment_ratio = 0.016;
  TiltSweepOptions o;
  o.theta_min = rad(10);
  o.theta_max = rad(170);
  o.theta_step = rad(1);
  o.q_max = 0.05;
  o.compute_worst_case_torque = false;
  const TiltSweepReport r = tilt_sweep(a, o);
  INFO(r.message);
  CHECK(r.status == SweepStatus::kNoAngleWorks);
  CHECK_FALSE(r.design.found);
  CHECK(r.message.find("no angle works") != std::string::npos);
  CHECK(r.message.find("m g") != std::string::npos);
  for (const TiltSample& s : r.samples)
    if (s.worst_min_thrust) CHECK(*s.worst_min_thrust > r.weight);
  // The least-bad angle is still reported, but flagged as lying at the edge of the range.
  REQUIRE(r.min_failure_thrust.found);
  CHECK(*r.min_failure_thrust.value > r.weight);
  CHECK(r.min_failure_thrust.note.find("edge") != std::string::npos);
  // The headline message says so too: the least-bad angle at the sweep edge is not a design.
  CHECK(r.message.find("edge of the swept range") != std::string::npos);
}

TEST_CASE("quadrotor: rank-deficient after any failure, labelled, no singular angles", "[analysis][sweep]") {
  // Nam et al. Table 1 "+" quadrotor. Hand derivation: after one failure 3 columns remain, so
  // rank(B~) <= 3 < 4 (Lemma 4 needs [q; v] reachable) and the 3 x 3 torque map A~ is invertible
  // (rank 3 for every theta in the sweep), so u = A~^-1 q; u >= 0 for q and for -q would need
  // A~^-1 q = 0: g is infinite in some direction (f unbounded) and N(A~) = {0} (no positive kernel).
  const Airframe quad = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  TiltSweepOptions o;
  o.theta_step = rad(2);
  const TiltSweepReport r = tilt_sweep(quad, o);
  INFO(r.message);
  check_no_nan(r);
  CHECK(r.status == SweepStatus::kNoAngleWorks);
  CHECK_FALSE(r.design.found);
  CHECK_FALSE(r.min_failure_thrust.found);
  CHECK_FALSE(r.min_worst_case_torque.found);
  CHECK(r.branches.empty());
  // Not fault tolerant anywhere: the sweep edges are not reported as singular angles.
  CHECK(r.singular_angles.empty());
  CHECK(r.message.find("rank(B~) < 4") != std::string::npos);
  for (const TiltSample& s : r.samples) {
    CHECK_FALSE(s.all_fault_tolerant);
    CHECK_FALSE(s.worst_min_thrust);
    CHECK(s.worst_min_thrust_status == MinThrustStatus::kRankDeficient);
    REQUIRE(s.worst_f_status);
    CHECK(*s.worst_f_status == WorstCaseStatus::kUnbounded);
    for (const FailureSample& f : s.failures) CHECK(f.kernel_status == KernelStatus::kNoKernel);
  }
}

TEST_CASE("per-sample statuses say why v_min and f are missing", "[analysis][sweep]") {
  // 89..91 deg in 1 deg steps: at 90 deg (standard configuration) the Lemma-4 bound and f are
  // unbounded (Lemma 4 proof: n_4 = 0 at 90 deg; Sec. III-A: no u >= 0 for some q), finite at 89/91.
  TiltSweepOptions o;
  o.theta_min = rad(89);
  o.theta_max = rad(91);
  o.theta_step = rad(1);
  const TiltSweepReport r = tilt_sweep(hexacopter_preset(), o);
  REQUIRE(r.samples.size() == 3);
  for (size_t k : {size_t{0}, size_t{2}}) {
    CHECK(r.samples[k].worst_min_thrust);
    CHECK(r.samples[k].worst_min_thrust_status == MinThrustStatus::kFinite);
    REQUIRE(r.samples[k].worst_f_status);
    CHECK(*r.samples[k].worst_f_status == WorstCaseStatus::kFinite);
  }
  CHECK(r.samples[1].worst_min_thrust_status == MinThrustStatus::kUnbounded);
  REQUIRE(r.samples[1].worst_f_status);
  CHECK(*r.samples[1].worst_f_status == WorstCaseStatus::kUnbounded);
  o.compute_worst_case_torque = false;
  CHECK_FALSE(tilt_sweep(hexacopter_preset(), o).samples[0].worst_f_status);
}

TEST_CASE("sweep of a perturbed hexagon and of one failed rotor", "[analysis][sweep]") {
  TiltSweepOptions o;
  o.theta_step = rad(1);
  const TiltSweepReport r = tilt_sweep(perturbed_hexacopter(), o);
  INFO(r.message);
  check_no_nan(r);
  CHECK_FALSE(r.symmetric_hexagon);
  CHECK_FALSE(r.closed_form_singular_angle);
  REQUIRE(r.min_failure_thrust.found);
  // Near the symmetric optimum (17 deg from vertical) or its mirror: the perturbation breaks the
  // symmetry about 90 deg, so either side may win.
  CHECK(std::abs(r.min_failure_thrust.theta - kPi / 2) == Approx(rad(17)).margin(rad(6)));
  REQUIRE(r.min_failure_thrust.branch);
  CHECK(r.min_failure_thrust.branch->adjacent_to_vertical);
  // Off symmetry, Lemma 4's equivalence (n_i > 0 iff fault tolerant) no longer holds: there are
  // angles where the LP test passes but the pseudo-inverse bound is unbounded (n_i <= 0).
  bool ft_but_unbounded = false;
  for (const TiltSample& s : r.samples) ft_but_unbounded = ft_but_unbounded || (s.all_fault_tolerant && !s.worst_min_thrust);
  CHECK(ft_but_unbounded);
  // Asymmetry is visible: the margins differ between failed rotors at 73 deg.
  const TiltSample& s73 = r.samples[13];
  CHECK(s73.theta == Approx(rad(73)));
  double mn = 1, mx = 0;
  for (const FailureSample& f : s73.failures) {
    REQUIRE(f.kernel_margin);
    mn = std::min(mn, *f.kernel_margin);
    mx = std::max(mx, *f.kernel_margin);
  }
  CHECK(mx - mn > 1e-4);
  // One rotor only.
  o.failed_rotor = 2;
  const TiltSweepReport one = tilt_sweep(hexacopter_preset(), o);
  REQUIRE(one.samples.size() == 61);
  CHECK(one.samples[0].failures.size() == 1);
  CHECK(one.samples[0].failures[0].failed_rotor == 2);
}

TEST_CASE("sweep with the torque-plus-thrust variant is labelled and uses m g", "[analysis][sweep]") {
  TiltSweepOptions o;
  o.theta_min = rad(65);
  o.theta_max = rad(85);
  o.theta_step = rad(2);
  o.failed_rotor = 0;
  o.worst_case.variant = WorstCaseVariant::kTorqueAndThrust;  // thrust 0 -> m g
  const TiltSweepReport r = tilt_sweep(hexacopter_preset(), o);
  REQUIRE(r.min_worst_case_torque.found);
  CHECK(r.min_worst_case_torque.note.find("torque_and_thrust") != std::string::npos);
  // Same number as a direct call with T = m g (independent path through worst_case_torque).
  WorstCaseTorqueOptions w;
  w.variant = WorstCaseVariant::kTorqueAndThrust;
  w.thrust = r.weight;
  const WorstCaseTorqueReport d = worst_case_torque(hexacopter(r.samples[3].theta), 0, w);
  CHECK(*r.samples[3].failures[0].worst_case_f == Approx(*d.f).epsilon(1e-12));
}

TEST_CASE("sweep options are validated by name", "[analysis][sweep]") {
  const Airframe a = hexacopter_preset();
  auto throws_with = [&](const TiltSweepOptions& o, const std::string& key) {
    CHECK_THROWS_WITH(tilt_sweep(a, o), Catch::Contains(key));
  };
  TiltSweepOptions o;
  o.q_max = 0;
  throws_with(o, "q_max");
  o = {};
  o.q_max = -0.01;
  throws_with(o, "q_max");
  o = {};
  o.theta_max = o.theta_min;  // empty range
  throws_with(o, "theta_max");
  o = {};
  o.theta_min = rad(100);
  o.theta_max = rad(80);  // reversed range
  throws_with(o, "theta_max");
  o = {};
  o.theta_step = 0;
  throws_with(o, "theta_step");
  o = {};
  o.theta_step = rad(90);  // larger than the range
  throws_with(o, "theta_step");
  o = {};
  o.theta_min = std::nan("");
  throws_with(o, "theta_min");
  o = {};
  o.theta_max = kPi;
  throws_with(o, "theta_max");
  o = {};
  o.failed_rotor = 6;
  throws_with(o, "failed_rotor");
  o = {};
  o.failed_rotor = -1;
  throws_with(o, "failed_rotor");
  o = {};
  o.worst_case.global_evaluations = 0;
  throws_with(o, "global_evaluations");
}
