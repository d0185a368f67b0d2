// Tests of sim/rotor_drag.hpp and the simulator's use of it (docs/rotor-drag.md). Expected values
// are hand derivations of D = -c_d omega v_perp at the hub and M = -c_roll omega v_perp.
#include <catch2/catch.hpp>
#include <cmath>

#include "alloc_counter.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "ftmr/sim/rotor_drag.hpp"
#include "ftmr/sim/simulator.hpp"
#include "sim_test_airframes.hpp"

using namespace ftmr;

namespace {

constexpr double kCd = 1e-3, kCroll = 1e-5, kKw = 1e-5;

/// The paper quadrotor with rotor drag on every rotor and no body drag.
Airframe drag_quad() {
  Airframe a = test::paper_quadrotor();
  a.body.drag_translational = 0;
  a.body.drag_yaw = 0;
  for (Rotor& r : a.rotors) {
    r.drag_coefficient = kCd;
    r.rolling_moment_coefficient = kCroll;
    r.motor_constant = kKw;
  }
  return a;
}

}  // namespace

TEST_CASE("rotor drag wrench of single motions, by hand", "[sim][rotor_drag]") {
  const Airframe a = drag_quad();
  const RotorDragModel m = make_rotor_drag_model(a);
  REQUIRE(m.any);
  // Rotor speeds: F = 4 N on every rotor -> omega = sqrt(4 / 1e-5) = 632.456 rad/s.
  RotorVec u = RotorVec::Constant(4, 4.0);
  const RotorSpeeds w = rotor_speeds_from_commands(m, u);
  const double omega = std::sqrt(4.0 / kKw);
  for (int i = 0; i < 4; ++i) CHECK(w[static_cast<size_t>(i)] == Approx(omega).epsilon(1e-14));

  SECTION("translation along x in the rotor plane") {
    // v_perp = v = (1, 0, 0) at every hub: D_i = -c_d omega (1,0,0); the hubs lie in the CoM's
    // plane, so sum p_i x D_i = -c_d omega (sum p_i) x e_x = 0; M = -4 c_roll omega e_x.
    const Vec6 wr = rotor_drag_wrench(m, w, Vec3(1, 0, 0), Vec3::Zero());
    CHECK(wr[3] == Approx(-4 * kCd * omega).epsilon(1e-12));
    CHECK(std::abs(wr[4]) < 1e-15);
    CHECK(std::abs(wr[5]) < 1e-15);
    CHECK(wr[0] == Approx(-4 * kCroll * omega).epsilon(1e-12));
    CHECK(std::abs(wr[1]) < 1e-15);
    CHECK(std::abs(wr[2]) < 1e-15);
  }
  SECTION("climb along the axes: no perpendicular velocity, no drag") {
    const Vec6 wr = rotor_drag_wrench(m, w, Vec3(0, 0, 3), Vec3::Zero());
    CHECK(wr.cwiseAbs().maxCoeff() < 1e-15);
  }
  SECTION("yaw rate r: tangential hub speed r l, yaw torque -4 c_d omega l^2 r") {
    const double r = 2.0, l = 0.1;
    const Vec6 wr = rotor_drag_wrench(m, w, Vec3::Zero(), Vec3(0, 0, r));
    CHECK(wr[2] == Approx(-4 * kCd * omega * l * l * r).epsilon(1e-12));
    // The tangential hub forces cancel in pairs; the rolling moments too (opposite tangents).
    CHECK(wr.tail<3>().cwiseAbs().maxCoeff() < 1e-15);
    CHECK(std::abs(wr[0]) < 1e-15);
    CHECK(std::abs(wr[1]) < 1e-15);
  }
  SECTION("a failed (stopped) rotor has no drag") {
    RotorVec u3 = u;
    u3[0] = 0;
    const RotorSpeeds w3 = rotor_speeds_from_commands(m, u3);
    CHECK(w3[0] == 0.0);
    const Vec6 wr = rotor_drag_wrench(m, w3, Vec3(1, 0, 0), Vec3::Zero());
    CHECK(wr[3] == Approx(-3 * kCd * omega).epsilon(1e-12));
  }
}

TEST_CASE("simulator with rotor drag: yaw spin and drift decay at the hand-derived rates", "[sim][rotor_drag]") {
  // Level hover, every rotor at m g / 4: the thrusts balance, the reaction torques cancel, and the
  // rotor drag is the only damping. Yaw: I_z r_dot = -4 c_d omega l^2 r, so
  // r(t) = r0 exp(-t / tau_r), tau_r = I_z / (4 c_d omega l^2). Translation in the rotor plane:
  // m v_dot = -4 c_d omega v, tau_v = m / (4 c_d omega); the rolling moments of a translation sum to
  // -4 c_roll omega v about the velocity's axis and tilt the body, so the drift is checked over a
  // time short against the tilt's effect (0.05 s) and the yaw over 1 s (no rolling moment at pure yaw).
  const Airframe a = drag_quad();
  const double F = a.weight() / 4, omega = std::sqrt(F / kKw), l = 0.1;
  SimOptions so;
  so.dt = 1e-4;
  Simulator sim(a, so);
  const RotorVec u = RotorVec::Constant(4, F);
  {
    State x = State::Zero();
    x(kZ) = 10;
    const double r0 = 3.0;
    x(kR) = r0;
    sim.reset(x);
    for (int k = 0; k < 10000; ++k) REQUIRE(sim.step(u));
    const double tau = a.body.inertia(2, 2) / (4 * kCd * omega * l * l);
    CHECK(sim.state()(kR) == Approx(r0 * std::exp(-1.0 / tau)).epsilon(1e-8));
    CHECK(std::abs(sim.state()(kZ) - 10) < 1e-9);
  }
  {
    State x = State::Zero();
    x(kZ) = 10;
    x(kVx) = 1.0;
    sim.reset(x);
    for (int k = 0; k < 500; ++k) REQUIRE(sim.step(u));
    const double tau = a.body.mass / (4 * kCd * omega);
    // Over 0.05 s the roll angle from the rolling moment stays below 1e-4 rad; its effect on v_x is
    // second order: 1e-6 relative.
    CHECK(sim.state()(kVx) == Approx(std::exp(-0.05 / tau)).epsilon(1e-5));
  }
}

TEST_CASE("simulator without rotor drag is unchanged, with drag it does not allocate", "[sim][rotor_drag]") {
  // Drag-free airframes take the drag-free RK4 step: the same state bit for bit.
  const Airframe a = test::paper_quadrotor();
  Simulator sim(a);
  REQUIRE_FALSE(sim.drag().any);
  State x = State::Zero();
  x(kVx) = 0.3;
  x(kR) = 1.0;
  sim.reset(x);
  const RotorVec u = RotorVec::Constant(4, 3.0);
  REQUIRE(sim.step(u));
  const Vec6 wrench = sim.effectiveness() * u;
  CHECK(sim.state() == rk4_step(sim.plant(), x, wrench, sim.options().dt));

  Simulator dsim(drag_quad());
  dsim.reset(x);
  const long before = test::allocation_count();
  for (int k = 0; k < 100; ++k) REQUIRE(dsim.step(u));
  CHECK(test::allocation_count() == before);
}
