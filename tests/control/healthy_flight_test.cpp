// Healthy cascaded pre-failure flight (control/healthy_flight.hpp) on the Table 1 quadrotor
// (data/airframes/quadrotor_paper.toml). Expected values name their source.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "ftmr/control/healthy_flight.hpp"
#include "ftmr/core/airframe_io.hpp"

using namespace ftmr;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Airframe paper_quad() { return load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml"); }

State at_rest(double x, double y, double z) {
  State s = State::Zero();
  s(kX) = x;
  s(kY) = y;
  s(kZ) = z;
  return s;
}

/// Independent reduced model of the flight toward (x_g, 0) from rest at yaw 0 (hand derivation):
/// by symmetry phi = psi = 0, y = 0 and theta_dot = q; the exact inversion of the inner loop gives
/// theta_ddot = K_P (theta_d - theta) - K_D theta_dot, held over each step with the torque (body
/// rate q_dot = tau_y / I_y constant), and the thrust f = m g / cos(theta_k) held over the step:
///   x_ddot = (g / cos theta_k) sin theta - (k_t / m) x_dot   (drag k_t, sim/dynamics.hpp),
///   theta_d = clamp(K (x_g - x), -lim, lim).
/// The altitude deviation within a step is neglected (the test bounds it separately).
/// Integrated per control step by RK4 with 10 sub-steps. Returns {theta, x, x_dot} at `duration`.
struct Longitudinal {
  double theta, x, v;
};
Longitudinal reduced_model(const HealthyFlightOptions& o, double m, double g, double kt) {
  double th = 0, thd = 0, x = 0, v = 0;
  const long n = std::lround(o.duration / o.dt);
  for (long k = 0; k < n; ++k) {
    const double th_cmd = std::clamp(o.position_gain * (o.goal.x - x), -o.tilt_limit, o.tilt_limit);
    const double acc = o.kp_attitude * (th_cmd - th) - o.kd_attitude * thd;  // held over the step
    const double f_over_m = g / std::cos(th);
    const int sub = 10;
    const double h = o.dt / sub;
    for (int i = 0; i < sub; ++i) {
      // y = [th, thd, x, v]
      auto d = [&](double a, double b, double c, double e, double* o1, double* o2, double* o3, double* o4) {
        (void)c;
        *o1 = b;
        *o2 = acc;
        *o3 = e;
        *o4 = f_over_m * std::sin(a) - kt / m * e;
      };
      double k1[4], k2[4], k3[4], k4[4];
      d(th, thd, x, v, &k1[0], &k1[1], &k1[2], &k1[3]);
      d(th + h / 2 * k1[0], thd + h / 2 * k1[1], x + h / 2 * k1[2], v + h / 2 * k1[3], &k2[0], &k2[1], &k2[2], &k2[3]);
      d(th + h / 2 * k2[0], thd + h / 2 * k2[1], x + h / 2 * k2[2], v + h / 2 * k2[3], &k3[0], &k3[1], &k3[2], &k3[3]);
      d(th + h * k3[0], thd + h * k3[1], x + h * k3[2], v + h * k3[3], &k4[0], &k4[1], &k4[2], &k4[3]);
      th += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      thd += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
      x += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
      v += h / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
    }
  }
  return {th, x, v};
}

}  // namespace

TEST_CASE("healthy flight toward (10, 0): the state at the failure (t = 5 s) matches a reduced model",
          "[control][healthy_flight]") {
  // Scenario II's pre-failure flight (docs/authors-code.md A10): toward (10, 0), commands within
  // +-10 deg, the failure at 5 s; ftmr's outer law K = 0.1 rad/m (A9), Table 2 PD (A6).
  const Airframe a = paper_quad();
  const HealthyFlightOptions o;  // the defaults are the A10 set-up
  CHECK(o.duration == 5.0);
  CHECK(o.goal.x == 10.0);
  CHECK(o.tilt_limit == Approx(10 * kDeg));
  const HealthyFlightReport r = fly_healthy(a, at_rest(0, 0, 3), o);
  REQUIRE(r.status == HealthyFlightStatus::kCompleted);
  CHECK(r.t_end_s == Approx(5.0));
  CHECK(r.steps == 5000);
  const State& x = r.final_state;
  const Longitudinal ref = reduced_model(o, a.body.mass, a.body.gravity, a.body.drag_translational);
  WARN("at the failure: x = " << x(kX) << " m, v_x = " << x(kVx) << " m/s, pitch " << x(kTheta) / kDeg
                              << " deg, roll " << x(kPhi) / kDeg << " deg, z = " << x(kZ) << " m; reduced model: x = "
                              << ref.x << ", v_x = " << ref.v << ", pitch " << ref.theta / kDeg << " deg");
  // Symmetry: no lateral motion, no roll or yaw.
  CHECK(std::abs(x(kY)) < 1e-9);
  CHECK(std::abs(x(kPhi)) < 1e-9);
  CHECK(std::abs(x(kPsi)) < 1e-9);
  // The altitude loop holds z (the reduced model neglects its deviation).
  CHECK(std::abs(x(kZ) - 3.0) < 0.01);
  CHECK(x(kTheta) == Approx(ref.theta).margin(0.005 * kDeg));
  CHECK(x(kVx) == Approx(ref.v).margin(0.001));
  CHECK(x(kX) == Approx(ref.x).margin(0.001));
  // The commands never exceed the limit; the pitch is close to the authors' ~10 deg (A10).
  CHECK(r.max_tilt_command_rad <= o.tilt_limit + 1e-15);
  CHECK(x(kTheta) == Approx(10 * kDeg).margin(0.5 * kDeg));
  // Hand bound: the speed stays below the terminal speed at the limit tilt, m g tan(10 deg) / k_t
  // = 1.282 * 9.81 * 0.17633 / 0.5 = 4.435 m/s (sim/dynamics.hpp drag).
  CHECK(x(kVx) > 0);
  CHECK(x(kVx) < a.body.mass * a.body.gravity * std::tan(o.tilt_limit) / a.body.drag_translational);
  // Four healthy rotors far from their limits (hover 3.14 N each, F_max = 12.58 N).
  CHECK(r.sat_time_s == 0.0);
}

TEST_CASE("healthy flight: a vehicle at the goal stays in hover, yawed goal directions are followed",
          "[control][healthy_flight]") {
  const Airframe a = paper_quad();
  HealthyFlightOptions o;
  o.goal = {2.0, -1.0};
  // At the goal at rest: the equilibrium of the law (zero command, f = m g).
  const HealthyFlightReport h = fly_healthy(a, at_rest(2.0, -1.0, 5.0), o);
  REQUIRE(h);
  CHECK((h.final_state - at_rest(2.0, -1.0, 5.0)).cwiseAbs().maxCoeff() < 1e-9);
  // Goal along -y with the vehicle yawed by 90 deg: the heading-frame law (A9 form) moves it
  // toward the goal and keeps its yaw.
  State s = at_rest(0, 0, 3);
  s(kPsi) = 90 * kDeg;
  o.goal = {0.0, -10.0};
  const HealthyFlightReport y = fly_healthy(a, s, o);
  REQUIRE(y);
  CHECK(y.final_state(kY) < -1.0);
  CHECK(std::abs(y.final_state(kX)) < 1e-6);
  CHECK(y.final_state(kPsi) == Approx(90 * kDeg).margin(1e-6));
}

TEST_CASE("HealthyFlightOptions: bad values name the key", "[control][healthy_flight]") {
  struct Case {
    void (*set)(HealthyFlightOptions&);
    const char* key;
  };
  const Case cases[] = {
      {[](HealthyFlightOptions& o) { o.duration = 0; }, "duration: expected finite and > 0"},
      {[](HealthyFlightOptions& o) { o.dt = 10; }, "dt: expected finite, > 0 and <= duration"},
      {[](HealthyFlightOptions& o) { o.goal.x = NAN; }, "goal: expected finite"},
      {[](HealthyFlightOptions& o) { o.position_gain = -1; }, "position_gain: expected finite and > 0"},
      {[](HealthyFlightOptions& o) { o.velocity_gain = -0.1; }, "velocity_gain: expected finite and >= 0"},
      {[](HealthyFlightOptions& o) { o.tilt_limit = 2.0; }, "tilt_limit: expected in (0, pi/2)"},
      {[](HealthyFlightOptions& o) { o.kd_attitude = 0; }, "kd_attitude: expected finite and > 0"},
      {[](HealthyFlightOptions& o) { o.z_ref = INFINITY; }, "z_ref: expected finite"},
  };
  for (const Case& c : cases) {
    HealthyFlightOptions o;
    c.set(o);
    std::string why;
    CHECK_FALSE(o.IsValid(&why));
    CHECK_THAT(why, Catch::StartsWith(c.key));
    CHECK_THROWS_WITH(fly_healthy(paper_quad(), at_rest(0, 0, 3), o), Catch::Contains(c.key));
  }
  State bad = at_rest(0, 0, 3);
  bad(kVx) = NAN;
  CHECK_THROWS_WITH(fly_healthy(paper_quad(), bad, HealthyFlightOptions{}), Catch::Contains("x0: expected a finite"));
}
