// Recoverability after the loss of rotor R4 (equilibrium/recovery.hpp) on the test vehicles of
// the vehicle-derived defaults (tests/scenario/data/vehicles, docs/vehicle-defaults.md), from the phi0 = 39.38 deg draw of scenario I, seed 1.
// Cross-checks, independent of the module:
//   - its reduced dynamics equal the 12-state model of sim/dynamics.hpp (derivative()) driven by
//     the airframe's effectiveness matrix (core/effectiveness.hpp) with the failed rotor at 0;
//   - the thrust history it returns, re-simulated open loop with that 12-state model (RK4, 10
//     steps per collocation interval, thrusts linear between nodes), follows its nodes and stays
//     clear of the crash limits while it spins up. Open loop the state leaves the trajectory at
//     the rate the (unstable) attitude dynamics amplify the trapezoidal error, so the comparison
//     covers the first 0.3 s (micro_30g: 4.6 yaw time constants I_z / k_r) and the first 2 s
//     (heavy_3kg) with tolerances of 2 deg (a tenth of the roll travelled) and 5 cm (micro_30g) or a
//     tenth of the altitude loss (heavy_3kg).
//   - heavy_3kg's history, the best from 3 m, replayed from 20 m over its whole horizon stays above
//     the ground (z enters the dynamics nowhere else): a re-simulated recovery from 20 m.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/equilibrium/recovery.hpp"
#include "ftmr/sim/dynamics.hpp"

using namespace ftmr;
using namespace ftmr::equilibrium;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;
constexpr double kPhi0 = 39.37946204 * kDeg;  // seed-1 draw 7 of scenario I (docs/vehicle-defaults.md)

Airframe vehicle(const std::string& name) {
  return load_airframe(std::string(FTMR_TEST_DIR) + "/../scenario/data/vehicles/" + name + ".toml");
}

QuadFaultModel model_of(const Airframe& a) {
  const QuadFaultModelResult q = quad_fault_model(a, 3);
  REQUIRE(q);
  REQUIRE(q.model.yaw_offset == 0.0);  // rotor 4 on -y: paper frame = body frame
  return q.model;
}

/// Body wrench of paper thrusts F1..F3 (F4 = 0) through the airframe's effectiveness matrix.
Vec6 wrench_of(const Airframe& a, const QuadFaultModel& q, const Eigen::Vector3d& F) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(4);
  for (int k = 0; k < 3; ++k) u[q.airframe_rotor[static_cast<size_t>(k)]] = F[k];  // thrust_coefficient 1
  return effectiveness(a) * u;
}

/// Open-loop re-simulation of the report's thrust history up to t_end; largest deviations from
/// its nodes (rad for attitude, m for altitude) and the extreme states seen.
struct Replay {
  double attitude = 0, altitude = 0, min_z = 1e9, max_tilt = 0;
};
Replay replay(const Airframe& a, const QuadFaultModel& q, const RecoveryReport& r, double z0, double t_end) {
  // The optimiser's nodes start at its own z0; compare altitudes relative to the start.
  const double dz = z0 - r.y.front()(0);
  const PlantParams plant(a.body);
  State x = State::Zero();
  x(kZ) = z0;
  x(kPhi) = kPhi0;
  Replay out;
  const int sub = 10;
  for (size_t k = 0; k + 1 < r.t.size() && r.t[k] < t_end; ++k) {
    const double h = (r.t[k + 1] - r.t[k]) / sub;
    for (int i = 0; i < sub; ++i) {
      const double s = (i + 0.5) / sub;  // thrust at the step's midpoint (linear between nodes)
      x = rk4_step(plant, x, wrench_of(a, q, (1 - s) * r.F[k] + s * r.F[k + 1]), h);
      out.min_z = std::min(out.min_z, x(kZ));
      out.max_tilt = std::max({out.max_tilt, std::abs(x(kPhi)), std::abs(x(kTheta))});
    }
    const auto& y = r.y[k + 1];
    out.attitude = std::max({out.attitude, std::abs(x(kPhi) - y(2)), std::abs(x(kTheta) - y(3))});
    out.altitude = std::max(out.altitude, std::abs(x(kZ) - dz - y(0)));
  }
  return out;
}

}  // namespace

TEST_CASE("Recovery: reduced dynamics equal the 12-state model with the faulty wrench", "[equilibrium][recovery]") {
  const Airframe a = vehicle("heavy_3kg");
  const QuadFaultModel q = model_of(a);
  const PlantParams plant(a.body);
  // Arbitrary state and thrusts (no equilibrium), I_x = I_y here; the Euler term is exercised by micro_30g too.
  State x = State::Zero();
  x << 1, 2, 3, 0.4, -0.3, 0.7, 0.35, -0.2, 1.1, 0.6, -1.3, 4.2;
  const Eigen::Vector3d F(3.0, 9.5, 12.0);
  const State d = derivative(plant, x, wrench_of(a, q, F));
  Eigen::Matrix<double, 7, 1> y;
  y << x(kZ), x(kVz), x(kPhi), x(kTheta), x(kP), x(kQ), x(kR);
  const Eigen::Matrix<double, 7, 1> f = recovery_dynamics(q, y, F);
  const int idx[7] = {kZ, kVz, kPhi, kTheta, kP, kQ, kR};
  for (int i = 0; i < 7; ++i) CHECK(f[i] == Approx(d(idx[i])).margin(1e-12));
}

TEST_CASE("Recovery: micro_30g recovers from the 39.4 deg draw at 3 m, and its thrust history re-simulates",
          "[equilibrium][recovery]") {
  const Airframe a = vehicle("micro_30g");
  const QuadFaultModel q = model_of(a);
  RecoveryOptions o;
  o.phi0 = kPhi0;
  o.z0 = 3.0;
  const RecoveryReport r = analyse_recovery(q, o);
  INFO(r.message << " | " << r.solver);
  REQUIRE(r.status == RecoveryStatus::kRecoverable);
  CHECK(r.min_altitude > 0);
  CHECK(r.altitude_loss == Approx(o.z0 - r.min_altitude));
  CHECK(r.max_abs_tilt <= o.max_tilt + 1e-9);
  // The hover reached is a PE-like spin: yaw rate of the sign of b, roll inside the PE range.
  CHECK(r.r_final * q.b > 0);
  CHECK(std::abs(r.theta_final) < 5 * kDeg);
  for (const auto& F : r.F) CHECK(((F.array() >= -1e-9).all() && (F.array() <= q.Fmax + 1e-9).all()));
  const Replay p = replay(a, q, r, o.z0, 0.3);
  INFO("replay: attitude dev " << p.attitude << " rad, altitude dev " << p.altitude << " m");
  CHECK(p.attitude < 2 * kDeg);
  CHECK(p.altitude < 0.05);
  CHECK(p.min_z > 0);
  CHECK(p.max_tilt < 90 * kDeg);
}

TEST_CASE("Recovery: heavy_3kg cannot recover from the 39.4 deg draw at 3 m but can at 20 m",
          "[equilibrium][recovery]") {
  const Airframe a = vehicle("heavy_3kg");
  const QuadFaultModel q = model_of(a);
  RecoveryOptions o;
  o.phi0 = kPhi0;
  o.z0 = 3.0;
  o.intervals = 150;  // h = 0.097 s (derived T = 14.5 s); 300 and 600 intervals give 3.5625 and 3.5629 m
  const RecoveryReport r = analyse_recovery(q, o);
  INFO(r.message << " | " << r.solver);
  REQUIRE(r);
  CHECK(r.status == RecoveryStatus::kNotRecoverable);
  CHECK(r.altitude_loss > o.z0);
  CHECK(r.min_altitude < 0);
  // Measured (300 intervals, 2026-12-17): 3.5625 m; 600 intervals or T = 20 s: 3.563-3.564 m.
  CHECK(r.altitude_loss == Approx(3.56).margin(0.05));
  // z enters the dynamics nowhere else, so the same history started at 20 m is a recovery from
  // 20 m: replayed from there it stays above the ground (witness, re-simulated).
  const Replay p = replay(a, q, r, 20.0, r.horizon);
  const Replay early = replay(a, q, r, 20.0, 2.0);
  INFO("replay over 2 s: attitude dev " << early.attitude << " rad, altitude dev " << early.altitude << " m");
  CHECK(early.attitude < 2 * kDeg);
  CHECK(early.altitude < 0.1 * r.altitude_loss);
  CHECK(early.max_tilt < 90 * kDeg);
  INFO("whole horizon: lowest altitude " << p.min_z << " m");
  CHECK(p.min_z > 0);
}

TEST_CASE("Recovery: bad options are refused with the field named", "[equilibrium][recovery]") {
  const QuadFaultModel q = model_of(vehicle("micro_30g"));
  RecoveryOptions o;
  o.phi0 = 95 * kDeg;
  RecoveryReport r = analyse_recovery(q, o);
  CHECK(r.status == RecoveryStatus::kInvalidInput);
  CHECK(r.message.find("phi0") != std::string::npos);
  o = RecoveryOptions{};
  o.intervals = 5;
  r = analyse_recovery(q, o);
  CHECK(r.status == RecoveryStatus::kInvalidInput);
  CHECK(r.message.find("intervals") != std::string::npos);
}
