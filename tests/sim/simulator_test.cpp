// Tests of sim/simulator.hpp: hover equilibria, failure injection, clipping and excess
// bookkeeping, option validation, no allocation per step.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <limits>

#include "alloc_counter.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/sim/simulator.hpp"
#include "sim_test_airframes.hpp"

using namespace ftmr;

namespace {

RotorVec constant(int n, double value) { return RotorVec::Constant(n, value); }

State hover_state(double z) {
  State s = State::Zero();
  s(kZ) = z;
  return s;
}

}  // namespace

TEST_CASE("SimOptions validation", "[sim][simulator]") {
  std::string why;
  CHECK(SimOptions{}.IsValid(&why));
  CHECK(SimOptions{}.dt == 1e-3);
  for (double dt : {0.0, -1e-3, std::nan(""), std::numeric_limits<double>::infinity()}) {
    SimOptions o;
    o.dt = dt;
    CHECK_FALSE(o.IsValid(&why));
    CHECK_THAT(why, Catch::Contains("dt") && Catch::Contains("expected"));
    CHECK_FALSE(o.IsValid(nullptr));
    CHECK_THROWS_AS(Simulator(test::paper_quadrotor(), o), std::invalid_argument);
  }
  Airframe bad = test::paper_quadrotor();
  bad.body.mass = -1;
  CHECK_THROWS_WITH(Simulator(bad), Catch::Contains("mass"));
}

TEST_CASE("quadrotor hover with every rotor at m g / 4 stays put", "[sim][simulator]") {
  // Eq. (4): F_i = m g/4 gives u_f = m g, u_p = l(F2 - F4) = 0, u_q = l(F3 - F1) = 0,
  // u_r = b(F1 - F2 + F3 - F4) = 0, so eq. (3) has x_dot = 0 at the level state at rest.
  const Airframe a = test::paper_quadrotor();
  Simulator sim(a);
  sim.reset(hover_state(3.0));
  const RotorVec u = constant(4, a.weight() / 4);
  for (int k = 0; k < 10000; ++k) REQUIRE(sim.step(u));
  CHECK(sim.time() == Approx(10.0).epsilon(1e-15));
  CHECK((sim.state() - hover_state(3.0)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(sim.last_wrench()(5) == Approx(a.weight()).epsilon(1e-15));
  CHECK(sim.last_excess() == 0.0);
  CHECK(sim.saturation_time() == 0.0);
}

TEST_CASE("hexacopter hover with equal commands stays put", "[sim][simulator]") {
  // Six vertical rotors at 60 i deg with alternating spin: sum of p_i x e_z = 0 (positions sum to
  // zero) and sum of s_i c k e_z = 0, so equal commands m g/(6 k_f) give a pure vertical force m g.
  const Airframe a = test::paper_hexacopter();
  Simulator sim(a);
  sim.reset(hover_state(5.0));
  const RotorVec u = constant(6, a.weight() / (6 * 0.0667));
  for (int k = 0; k < 10000; ++k) REQUIRE(sim.step(u));
  CHECK((sim.state() - hover_state(5.0)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(sim.last_excess() == 0.0);
}

TEST_CASE("quadrotor preset file equals the Table 1 factory and hovers", "[sim][simulator]") {
  const std::string path = std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml";
  INFO("shipped preset " << path);
  REQUIRE(std::filesystem::exists(path));
  const Airframe a = load_airframe(path);
  const Airframe f = test::paper_quadrotor();
  Simulator sa(a), sf(f);
  // Same plant and effectiveness as Table 1 (factory).
  CHECK((sa.effectiveness() - sf.effectiveness()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(sa.plant().mass() == f.body.mass);
  CHECK((sa.plant().inertia() - f.body.inertia).norm() < 1e-15);
  CHECK(sa.plant().drag_translational() == f.body.drag_translational);
  CHECK(sa.plant().drag_yaw() == f.body.drag_yaw);
  // command_max = F-bar = m g (docs/authors-code.md A2; the file stores 12.57642 N).
  CHECK(sa.command_max()(0) == Approx(f.weight()).epsilon(1e-9));
  // Hover as in the factory case (eq. (4): F_i = m g/4 cancels every torque).
  sa.reset(hover_state(3.0));
  const RotorVec u = constant(4, a.weight() / 4);
  for (int k = 0; k < 5000; ++k) REQUIRE(sa.step(u));
  CHECK((sa.state() - hover_state(3.0)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("hexacopter preset, upright and uniformly tilted, hovers with equal commands", "[sim][simulator]") {
  // Rotor i at l d_i (d_i at 60 i deg), axis a_i = -cos(th) d_i + sin(th) z (conventions.hpp).
  // Equal thrusts T: sum a_i = 6 sin(th) z (sum d_i = 0); sum p_i x a_i = l sin(th) (sum d_i) x z = 0;
  // reaction torques sum_i s_i c T a_i = -c T cos(th) sum_i s_i d_i + c T sin(th) (sum_i s_i) z = 0
  // (alternating s_i: d_0 + d_120 + d_240 = d_60 + d_180 + d_300 = 0). So u = m g/(6 k_f sin th) hovers.
  const std::string path = std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml";
  INFO("shipped preset " << path);
  REQUIRE(std::filesystem::exists(path));
  const Airframe upright = load_airframe(path);
  for (double th : {M_PI / 2, 73.0 * M_PI / 180.0}) {
    const Airframe a = with_uniform_tilt(upright, th);
    Simulator sim(a);
    sim.reset(hover_state(5.0));
    const RotorVec u = constant(6, a.weight() / (6 * a.rotors[0].thrust_coefficient * std::sin(th)));
    for (int k = 0; k < 5000; ++k) REQUIRE(sim.step(u));
    INFO("theta = " << th);
    CHECK((sim.state() - hover_state(5.0)).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(sim.last_excess() == 0.0);
  }
}

TEST_CASE("failure injection: rotor applies 0 from t_fail on, not before", "[sim][simulator]") {
  const Airframe a = test::paper_quadrotor();
  Simulator sim(a);
  sim.reset(hover_state(3.0));
  const double F = a.weight() / 4;
  const RotorVec u = constant(4, F);
  sim.inject_failure(rotor_bit(3), 0.5);  // R4 (index 3)
  CHECK(sim.failed() == 0u);
  CHECK(sim.failed_at(0.5) == rotor_bit(3));
  for (int k = 0; k < 500; ++k) REQUIRE(sim.step(u));
  // Steps starting at t = 0 ... 0.499 s: healthy, state still exactly at hover.
  CHECK(sim.last_applied()(3) == F);
  CHECK((sim.state() - hover_state(3.0)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(sim.failed() == rotor_bit(3));  // time() = 0.5 (500 * 1e-3, round-off tolerated)
  REQUIRE(sim.step(u));
  CHECK(sim.last_commanded()(3) == F);
  CHECK(sim.last_applied()(3) == 0.0);
  CHECK(sim.last_applied().head<3>() == u.head<3>());
  // Eq. (4) with F4 = 0: u_f = 3F, u_p = l(F2 - F4) = l F, u_q = l(F3 - F1) = 0,
  // u_r = b(F1 - F2 + F3 - F4) = b F.
  const double l = 0.1, b = 6.6e-3;
  const Vec6& w = sim.last_wrench();
  CHECK(w(0) == Approx(l * F).epsilon(1e-14));
  CHECK(std::abs(w(1)) < 1e-15);
  CHECK(w(2) == Approx(b * F).epsilon(1e-14));
  CHECK(w(5) == Approx(3 * F).epsilon(1e-14));
  CHECK(w.segment<2>(3).norm() == 0.0);
  // Consequence over one step (eq. (3)): p grows (~ u_p dt / I_x), the vehicle sinks.
  CHECK(sim.state()(kP) > 0);
  CHECK(sim.state()(kVz) < 0);
  // A failed rotor's command does not count toward the excess.
  RotorVec big = u;
  big(3) = 1e3;
  REQUIRE(sim.step(big));
  CHECK(sim.last_excess() == 0.0);
  CHECK(sim.last_applied()(3) == 0.0);

  // Earlier failure time wins; clear_failures restores the rotor.
  sim.inject_failure(rotor_bit(3), 10.0);
  CHECK(sim.failed() == rotor_bit(3));
  sim.clear_failures();
  CHECK(sim.failed() == 0u);
  REQUIRE(sim.step(u));
  CHECK(sim.last_applied()(3) == F);

  CHECK_THROWS_WITH(sim.inject_failure(rotor_bit(4), 1.0), Catch::Contains("rotors"));
  CHECK_THROWS_WITH(sim.inject_failure(rotor_bit(0), std::nan("")), Catch::Contains("t_fail"));
}

TEST_CASE("failure between step times takes effect at the next step start", "[sim][simulator]") {
  // Rule (simulator.hpp): failed during a step starting at t iff t >= t_fail (- 1e-9 dt).
  const Airframe a = test::paper_quadrotor();
  Simulator sim(a);
  sim.inject_failure(rotor_bit(1), 0.0104);
  const RotorVec u = constant(4, 1.0);
  for (int k = 0; k < 11; ++k) REQUIRE(sim.step(u));  // steps starting at 0 ... 0.010 s
  CHECK(sim.last_applied()(1) == 1.0);
  REQUIRE(sim.step(u));  // starts at 0.011 s > 0.0104 s
  CHECK(sim.last_applied()(1) == 0.0);
}

TEST_CASE("three-rotor level spin converges to the stored r_PE at phi_PE = 0", "[sim][simulator]") {
  // R4 failed, F1 = F3 = m g/2, F2 = 0: eq. (4) gives u_f = m g, u_p = l F2 = 0,
  // u_q = l(F3 - F1) = 0, u_r = b(F1 - F2 + F3) = b m g. Eq. (3) from rest: level hover with
  // r(t) = (b m g/k_r)(1 - e^{-k_r t/I_z}). The authors' stored PE yaw rate for phi_PE = 0 is
  // 4.1502 rad/s (docs/authors-code.md A18), = b m g / k_r.
  const Airframe a = test::paper_quadrotor();
  Simulator sim(a);
  sim.reset(hover_state(3.0));
  sim.inject_failure(rotor_bit(3), 0.0);
  RotorVec u(4);
  u << a.weight() / 2, 0.0, a.weight() / 2, a.weight() / 2;  // rotor 4 command ignored (failed)
  for (int k = 0; k < 10000; ++k) REQUIRE(sim.step(u));
  const double b = 6.6e-3, kr = a.body.drag_yaw, Iz = a.body.inertia(2, 2);
  const double r_closed = (b * a.weight() / kr) * (1 - std::exp(-kr * 10.0 / Iz));
  CHECK(sim.state()(kR) == Approx(r_closed).epsilon(1e-10));
  CHECK(sim.state()(kR) == Approx(4.1502).margin(1e-4));
  CHECK(sim.state().head<6>().norm() == Approx(3.0).epsilon(1e-12));  // z = 3, everything else 0
  CHECK(sim.state().segment<2>(kPhi).norm() < 1e-12);
  CHECK(sim.state().segment<2>(kP).norm() < 1e-12);
  CHECK(sim.last_excess() == 0.0);
}

TEST_CASE("clipping and saturation excess bookkeeping", "[sim][simulator]") {
  const Airframe a = test::paper_quadrotor();
  const double Fmax = a.weight();  // command_max = m g (factory)
  Simulator sim(a);
  RotorVec u(4);
  u << -1.0, Fmax + 2.0, 5.0, Fmax + 0.5;
  REQUIRE(sim.step(u));
  // applied = clamp(u, 0, Fmax); excess = max(0 - (-1), (Fmax + 2) - Fmax, 0, 0.5) = 2 (hand).
  CHECK(sim.last_commanded() == u);
  CHECK(sim.last_applied()(0) == 0.0);
  CHECK(sim.last_applied()(1) == Fmax);
  CHECK(sim.last_applied()(2) == 5.0);
  CHECK(sim.last_applied()(3) == Fmax);
  CHECK(sim.last_excess() == Approx(2.0).epsilon(1e-14));
  // Wrench from the clipped values (effectiveness columns, eq. (4)): u_f = 0 + Fmax + 5 + Fmax.
  CHECK(sim.last_wrench()(5) == Approx(2 * Fmax + 5.0).epsilon(1e-14));
  u << -3.0, 1.0, 1.0, 1.0;
  REQUIRE(sim.step(u));
  CHECK(sim.last_excess() == Approx(3.0).epsilon(1e-14));
  u << 1.0, 1.0, 1.0, 1.0;
  REQUIRE(sim.step(u));
  CHECK(sim.last_excess() == 0.0);
  // Two saturated steps of 1 ms; largest excess 3.
  CHECK(sim.saturation_time() == Approx(2e-3).epsilon(1e-14));
  CHECK(sim.max_excess() == Approx(3.0).epsilon(1e-14));

  // Rejected commands change nothing.
  const State before = sim.state();
  const double t_before = sim.time();
  CHECK_FALSE(sim.step(RotorVec::Constant(3, 1.0)));
  RotorVec nan_cmd = RotorVec::Constant(4, 1.0);
  nan_cmd(2) = std::nan("");
  CHECK_FALSE(sim.step(nan_cmd));
  CHECK(sim.state() == before);
  CHECK(sim.time() == t_before);
  CHECK(sim.last_excess() == 0.0);

  sim.reset(State::Zero(), 2.0);
  CHECK(sim.time() == 2.0);
  CHECK(sim.saturation_time() == 0.0);
  CHECK(sim.max_excess() == 0.0);
}

TEST_CASE("a step whose result would not be finite is refused and changes nothing", "[sim][simulator]") {
  // Eq. (2): psi_dot = (q sin(phi) + r cos(phi)) / cos(theta). At theta = pi/2 (cos = 6.1e-17 in
  // double) with r = 1e300 this is 1e300 / 6.1e-17 = inf > DBL_MAX, so x + dt k1 is not finite.
  const Airframe a = test::paper_quadrotor();
  Simulator sim(a);
  const RotorVec u = constant(4, a.weight() / 4);
  REQUIRE(sim.step(u));  // one valid step first: its records must survive the refusal
  State x = sim.state();
  x(kTheta) = M_PI / 2;
  x(kR) = 1e300;
  sim.set_state(x);
  const double t_before = sim.time();
  const Vec6 wrench_before = sim.last_wrench();
  // A different command: if accepted it would change every record and count an excess of
  // 5 N (rotor 0 at -5 N below command_min = 0; the others at command_max = m g, no excess).
  RotorVec other = constant(4, a.weight());
  other(0) = -5.0;
  CHECK_FALSE(sim.step(other));
  CHECK(sim.state() == x);
  CHECK(sim.time() == t_before);
  CHECK(sim.last_commanded() == u);
  CHECK(sim.last_wrench() == wrench_before);
  CHECK(sim.last_excess() == 0.0);
  CHECK(sim.max_excess() == 0.0);
  CHECK(sim.saturation_time() == 0.0);
  // A finite state steps again.
  x(kTheta) = 0.1;
  x(kR) = 1.0;
  sim.set_state(x);
  CHECK(sim.step(other));
  CHECK(sim.last_excess() == Approx(5.0).epsilon(1e-14));  // 0 - (-5) (simulator.hpp excess)
}

TEST_CASE("Simulator::step does not allocate", "[sim][simulator]") {
  Simulator sim(test::paper_hexacopter());
  sim.inject_failure(rotor_bit(2), 0.01);
  const RotorVec u = RotorVec::Constant(6, 150.0);  // saturating
  const long before = test::allocation_count();
  for (int k = 0; k < 100; ++k) (void)sim.step(u);
  CHECK(test::allocation_count() == before);
  CHECK(sim.last_applied()(2) == 0.0);
  CHECK(sim.last_excess() == Approx(50.0).epsilon(1e-14));
}
