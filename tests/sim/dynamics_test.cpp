// Tests of sim/dynamics.hpp against eq. (1)-(3) of Nam et al., closed-form solutions and
// conservation laws.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "ftmr/sim/dynamics.hpp"
#include "sim_test_airframes.hpp"

using namespace ftmr;

namespace {

Vec6 wrench(double up, double uq, double ur, double uf) {
  Vec6 w;
  w << up, uq, ur, 0.0, 0.0, uf;
  return w;
}

/// Eq. (3) of Nam et al. written out term by term (z up, diagonal inertia).
State paper_eq3(double m, double g, double Ix, double Iy, double Iz, double kt, double kr, const State& s,
                double up, double uq, double ur, double uf) {
  const double vx = s(kVx), vy = s(kVy), vz = s(kVz);
  const double phi = s(kPhi), th = s(kTheta), psi = s(kPsi);
  const double p = s(kP), q = s(kQ), r = s(kR);
  using std::cos;
  using std::sin;
  using std::tan;
  State d;
  d(kX) = vx;
  d(kY) = vy;
  d(kZ) = vz;
  d(kVx) = (-kt * vx + (cos(phi) * sin(th) * cos(psi) + sin(phi) * sin(psi)) * uf) / m;
  d(kVy) = (-kt * vy + (cos(phi) * sin(th) * sin(psi) - sin(phi) * cos(psi)) * uf) / m;
  d(kVz) = (-kt * vz - m * g + (cos(phi) * cos(th)) * uf) / m;
  d(kPhi) = p + q * sin(phi) * tan(th) + r * cos(phi) * tan(th);
  d(kTheta) = q * cos(phi) - r * sin(phi);
  d(kPsi) = (q * sin(phi) + r * cos(phi)) / cos(th);
  d(kP) = (-(Iz - Iy) * q * r + up) / Ix;
  d(kQ) = (-(Ix - Iz) * p * r + uq) / Iy;
  d(kR) = (-kr * r + ur) / Iz;
  return d;
}

State random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-5, 5), vel(-3, 3), ang(-1.2, 1.2), yaw(-3.1, 3.1), rate(-4, 4);
  State s;
  s << pos(rng), pos(rng), pos(rng), vel(rng), vel(rng), vel(rng), ang(rng), ang(rng), yaw(rng), rate(rng), rate(rng),
      rate(rng);
  return s;
}

Body nondiagonal_body() {
  Body b;
  b.mass = 1.5;
  // Symmetric positive definite (eigenvalues ~0.0098, 0.0122, 0.0201), clearly non-diagonal.
  b.inertia << 0.010, 0.001, -0.0005,  //
      0.001, 0.012, 0.0008,            //
      -0.0005, 0.0008, 0.020;
  b.gravity = 9.81;
  return b;
}

}  // namespace

TEST_CASE("rotation_WB equals eq. (1) and Rz(psi) Ry(theta) Rx(phi)", "[sim][dynamics]") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> ang(-3, 3);
  for (int k = 0; k < 50; ++k) {
    const double phi = ang(rng), th = ang(rng), psi = ang(rng);
    const Mat3 R = rotation_WB(phi, th, psi);
    // Independent: Eigen's AngleAxis composition, ZYX convention of conventions.hpp.
    const Mat3 Rref = (Eigen::AngleAxisd(psi, Vec3::UnitZ()) * Eigen::AngleAxisd(th, Vec3::UnitY()) *
                       Eigen::AngleAxisd(phi, Vec3::UnitX()))
                          .toRotationMatrix();
    CHECK((R - Rref).cwiseAbs().maxCoeff() < 1e-14);
    // Third column of eq. (1): the thrust direction used in the v-dot rows of eq. (3).
    CHECK(R(0, 2) == Approx(std::cos(phi) * std::sin(th) * std::cos(psi) + std::sin(phi) * std::sin(psi)).margin(1e-15));
    CHECK(R(2, 2) == Approx(std::cos(phi) * std::cos(th)).margin(1e-15));
  }
}

TEST_CASE("euler_rate_matrix (eq. (2)) is consistent with dR/dt = R [w]x", "[sim][dynamics]") {
  // Hand derivation: the body rate w_WB_B satisfies dR_WB/dt = R_WB [w]x. With
  // eta_dot = E(eta) w (eq. (2)), a central difference of rotation_WB along eta_dot must match.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-1.3, 1.3), rate(-2, 2);
  for (int k = 0; k < 50; ++k) {
    const Vec3 eta(ang(rng), ang(rng), ang(rng));
    const Vec3 w(rate(rng), rate(rng), rate(rng));
    const Vec3 eta_dot = euler_rate_matrix(eta(0), eta(1)) * w;
    const double h = 1e-6;
    const Vec3 ep = eta + h * eta_dot, em = eta - h * eta_dot;
    const Mat3 Rdot = (rotation_WB(ep(0), ep(1), ep(2)) - rotation_WB(em(0), em(1), em(2))) / (2 * h);
    Mat3 wx;
    wx << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    const Mat3 expected = rotation_WB(eta(0), eta(1), eta(2)) * wx;
    CHECK((Rdot - expected).cwiseAbs().maxCoeff() < 1e-7 * (1 + eta_dot.norm()));
  }
}

TEST_CASE("derivative equals eq. (3) term by term for diagonal inertia with I_x = I_y", "[sim][dynamics]") {
  const Airframe a = test::paper_quadrotor();
  const PlantParams plant(a.body);
  const double m = a.body.mass, g = a.body.gravity, kt = a.body.drag_translational, kr = a.body.drag_yaw;
  const double Ix = a.body.inertia(0, 0), Iy = a.body.inertia(1, 1), Iz = a.body.inertia(2, 2);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> torque(-0.5, 0.5), thrust(0, 40);
  for (int k = 0; k < 200; ++k) {
    const State s = random_state(rng);
    const double up = torque(rng), uq = torque(rng), ur = torque(rng), uf = thrust(rng);
    const State d = derivative(plant, s, wrench(up, uq, ur, uf));
    const State e = paper_eq3(m, g, Ix, Iy, Iz, kt, kr, s, up, uq, ur, uf);
    for (int i = 0; i < 12; ++i) CHECK(d(i) == Approx(e(i)).epsilon(1e-12).margin(1e-10));
  }
}

TEST_CASE("derivative with I_x != I_y adds exactly Euler's -(I_y - I_x) p q / I_z to r-dot", "[sim][dynamics]") {
  // Euler's equation, z row: I_z r_dot = u_r - k_r r - (I_y - I_x) p q. Eq. (3) drops the pq term
  // because it assumes I_x = I_y; all other rows are unchanged (dynamics.hpp).
  Body b = test::paper_quadrotor().body;
  b.inertia = Vec3(4.0e-3, 6.0e-3, 9.0e-3).asDiagonal();
  const PlantParams plant(b);
  std::mt19937 rng(99);
  for (int k = 0; k < 100; ++k) {
    const State s = random_state(rng);
    const State d = derivative(plant, s, wrench(0.1, -0.2, 0.05, 12.0));
    const State e = paper_eq3(b.mass, b.gravity, 4.0e-3, 6.0e-3, 9.0e-3, b.drag_translational, b.drag_yaw, s, 0.1, -0.2,
                              0.05, 12.0);
    for (int i = 0; i < 11; ++i) CHECK(d(i) == Approx(e(i)).epsilon(1e-12).margin(1e-10));
    CHECK(d(kR) == Approx(e(kR) - (6.0e-3 - 4.0e-3) * s(kP) * s(kQ) / 9.0e-3).epsilon(1e-12).margin(1e-10));
  }
}

TEST_CASE("derivative rotates a general body force with R_WB", "[sim][dynamics]") {
  // m v_dot = R_WB f_B - m g e_z - k_t v (dynamics.hpp); R_WB from Eigen's AngleAxis (independent).
  const Body b = nondiagonal_body();
  const PlantParams plant(b);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> f(-10, 10);
  for (int k = 0; k < 50; ++k) {
    const State s = random_state(rng);
    Vec6 w;
    w << 0, 0, 0, f(rng), f(rng), f(rng);
    const Mat3 R = (Eigen::AngleAxisd(s(kPsi), Vec3::UnitZ()) * Eigen::AngleAxisd(s(kTheta), Vec3::UnitY()) *
                    Eigen::AngleAxisd(s(kPhi), Vec3::UnitX()))
                       .toRotationMatrix();
    const Vec3 a_expected = R * w.tail<3>() / b.mass - Vec3(0, 0, b.gravity);  // no drag in this body
    CHECK((derivative(plant, s, w).segment<3>(kVx) - a_expected).norm() < 1e-12);
  }
}

TEST_CASE("free fall under translational drag matches the closed form", "[sim][dynamics]") {
  // m v_dot = -m g - k_t v, v(0) = 0  =>  v(t) = -(m g/k_t)(1 - e^{-k_t t/m}),
  // z(t) = z0 - (m g/k_t) t + (m^2 g/k_t^2)(1 - e^{-k_t t/m})   (integral of v).
  const Airframe a = test::paper_quadrotor();
  const PlantParams plant(a.body);
  const double m = a.body.mass, g = a.body.gravity, kt = a.body.drag_translational;
  State s = State::Zero();
  s(kZ) = 100.0;
  const double dt = 1e-3;
  for (int k = 1; k <= 3000; ++k) {
    s = rk4_step(plant, s, Vec6::Zero(), dt);
    if (k % 500 == 0) {
      const double t = k * dt;
      const double vz = -(m * g / kt) * (1 - std::exp(-kt * t / m));
      const double z = 100.0 - (m * g / kt) * t + (m * m * g / (kt * kt)) * (1 - std::exp(-kt * t / m));
      CHECK(s(kVz) == Approx(vz).epsilon(1e-11));
      CHECK(s(kZ) == Approx(z).epsilon(1e-11));
    }
  }
  CHECK(s.segment<2>(kX).norm() == 0.0);
  CHECK(s.segment<6>(kPhi).norm() == 0.0);
}

TEST_CASE("yaw spin-up under constant yaw torque matches the closed form", "[sim][dynamics]") {
  // I_z r_dot = u_r - k_r r, r(0) = 0 (eq. (3), p = q = 0)  =>  r(t) = (u_r/k_r)(1 - e^{-k_r t/I_z}),
  // psi(t) = (u_r/k_r)(t - (I_z/k_r)(1 - e^{-k_r t/I_z}))   (eq. (2) with phi = theta = 0: psi_dot = r).
  const Airframe a = test::paper_quadrotor();
  const PlantParams plant(a.body);
  const double Iz = a.body.inertia(2, 2), kr = a.body.drag_yaw, ur = 0.0264;
  State s = State::Zero();
  const double dt = 1e-3;
  for (int k = 1; k <= 3000; ++k) {
    s = rk4_step(plant, s, wrench(0, 0, ur, a.weight()), dt);
    if (k % 500 == 0) {
      const double t = k * dt, tau = Iz / kr;
      CHECK(s(kR) == Approx((ur / kr) * (1 - std::exp(-t / tau))).epsilon(1e-11));
      CHECK(s(kPsi) == Approx((ur / kr) * (t - tau * (1 - std::exp(-t / tau)))).epsilon(1e-11));
    }
  }
  // Hover thrust m g with level attitude: no translation (eq. (3)).
  CHECK(s.head<6>().norm() < 1e-12);
}

TEST_CASE("RK4 converges with order 4 on a rotating trajectory", "[sim][dynamics]") {
  // Global error of classical RK4 is O(dt^4): halving dt divides the error by ~16. Reference:
  // the same integrator at dt = 1e-4 (its error is ~(1e-4/5e-3)^4 ~ 1e-7 of the coarsest error).
  const PlantParams plant(nondiagonal_body());
  State x0 = State::Zero();
  x0(kZ) = 2;
  x0(kVx) = 1;
  x0(kP) = 0.5;
  x0(kQ) = -0.3;
  x0(kR) = 2.0;
  Vec6 w;
  w << 0.004, -0.003, 0.002, 0.3, -0.2, 16.0;
  const double T = 1.0;
  auto run = [&](double dt) {
    State s = x0;
    const int n = static_cast<int>(std::lround(T / dt));
    for (int k = 0; k < n; ++k) s = rk4_step(plant, s, w, dt);
    return s;
  };
  const State ref = run(1e-4);
  REQUIRE(std::abs(ref(kTheta)) < 1.0);  // far from gimbal lock
  REQUIRE((ref - x0).segment<3>(kPhi).norm() > 0.5);  // nontrivial rotation
  const double e1 = (run(0.04) - ref).norm();
  const double e2 = (run(0.02) - ref).norm();
  const double e3 = (run(0.01) - ref).norm();
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3 << ", orders " << order12 << " " << order23);
  CHECK(e3 > 1e-11);  // still above round-off, so the ratio is meaningful
  CHECK(order12 == Approx(4.0).margin(0.3));
  CHECK(order23 == Approx(4.0).margin(0.3));
}

TEST_CASE("torque-free rotation with non-diagonal inertia conserves angular momentum in W", "[sim][dynamics]") {
  // Without torque and drag, d/dt (R_WB I w) = R_WB (I w_dot + w x I w) = 0 (Euler's equation),
  // and kinetic energy w^T I w / 2 is constant. Without the gyroscopic term w x I w, h_W would not
  // be conserved; the body-frame momentum I w must change (checked below) for the test to bite.
  const Body b = nondiagonal_body();
  const PlantParams plant(b);
  State s = State::Zero();
  s(kP) = 0.3;
  s(kQ) = -0.2;
  s(kR) = 3.0;
  const Vec6 zero = Vec6::Zero();
  auto h_W = [&](const State& x) {
    return Vec3(rotation_WB(x(kPhi), x(kTheta), x(kPsi)) * b.inertia * x.segment<3>(kP));
  };
  auto energy = [&](const State& x) { return 0.5 * x.segment<3>(kP).dot(b.inertia * x.segment<3>(kP)); };
  const Vec3 h0 = h_W(s);
  const Vec3 hB0 = b.inertia * s.segment<3>(kP);
  const double E0 = energy(s);
  double max_theta = 0, max_hB_change = 0;
  for (int k = 0; k < 3000; ++k) {
    s = rk4_step(plant, s, zero, 1e-3);
    max_theta = std::max(max_theta, std::abs(s(kTheta)));
    max_hB_change = std::max(max_hB_change, (b.inertia * s.segment<3>(kP) - hB0).norm());
  }
  REQUIRE(max_theta < 1.2);
  CHECK(max_hB_change > 1e-2 * h0.norm());  // gyroscopic coupling is active
  CHECK((h_W(s) - h0).norm() < 1e-9 * h0.norm());
  CHECK(h_W(s).norm() == Approx(h0.norm()).epsilon(1e-10));
  CHECK(energy(s) == Approx(E0).epsilon(1e-10));
}

TEST_CASE("Euler-angle model agrees with an independent quaternion integrator", "[sim][dynamics]") {
  // Independent model: q_dot = q (0, w/2) (unit quaternion of R_WB), I w_dot = tau - w x I w,
  // m v_dot = R(q) f_B - m g e_z - k_t v, integrated by its own RK4 at a fine step. The Euler
  // model (eq. (1)-(3) generalised) must give the same R_WB, position and rates.
  Body b = nondiagonal_body();
  b.drag_translational = 0.3;
  const PlantParams plant(b);
  Vec6 wr;
  wr << 0.003, -0.002, 0.001, 0.4, -0.6, 15.5;
  State x0 = State::Zero();
  x0(kPhi) = 0.2;
  x0(kTheta) = -0.1;
  x0(kPsi) = 0.5;
  x0(kP) = 0.4;
  x0(kQ) = 0.2;
  x0(kR) = 1.5;
  using Q = Eigen::Quaterniond;
  struct Y {
    Q q;
    Vec3 p, v, w;
  };
  auto f = [&](const Y& y) {
    Y d;
    const Q wq(0, 0.5 * y.w.x(), 0.5 * y.w.y(), 0.5 * y.w.z());
    d.q.coeffs() = (y.q * wq).coeffs();
    d.p = y.v;
    d.v = (y.q.normalized().toRotationMatrix() * wr.tail<3>() - b.drag_translational * y.v) / b.mass -
          Vec3(0, 0, b.gravity);
    d.w = b.inertia.inverse() * (wr.head<3>() - y.w.cross(b.inertia * y.w));
    return d;
  };
  auto axpy = [](const Y& y, double h, const Y& d) {
    Y o;
    o.q.coeffs() = y.q.coeffs() + h * d.q.coeffs();
    o.p = y.p + h * d.p;
    o.v = y.v + h * d.v;
    o.w = y.w + h * d.w;
    return o;
  };
  Y y;
  y.q = Q(rotation_WB(x0(kPhi), x0(kTheta), x0(kPsi)));
  y.p = x0.segment<3>(kX);
  y.v = x0.segment<3>(kVx);
  y.w = x0.segment<3>(kP);
  const double h = 1e-4;
  for (int k = 0; k < 15000; ++k) {
    const Y k1 = f(y), k2 = f(axpy(y, h / 2, k1)), k3 = f(axpy(y, h / 2, k2)), k4 = f(axpy(y, h, k3));
    y.q.coeffs() += (h / 6) * (k1.q.coeffs() + 2 * k2.q.coeffs() + 2 * k3.q.coeffs() + k4.q.coeffs());
    y.q.normalize();
    y.p += (h / 6) * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
    y.v += (h / 6) * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    y.w += (h / 6) * (k1.w + 2 * k2.w + 2 * k3.w + k4.w);
  }
  State x = x0;
  for (int k = 0; k < 1500; ++k) x = rk4_step(plant, x, wr, 1e-3);
  REQUIRE(std::abs(x(kTheta)) < 1.2);
  const Mat3 R = rotation_WB(x(kPhi), x(kTheta), x(kPsi));
  CHECK((R - y.q.toRotationMatrix()).cwiseAbs().maxCoeff() < 1e-8);
  CHECK((x.segment<3>(kX) - y.p).norm() < 1e-8);
  CHECK((x.segment<3>(kVx) - y.v).norm() < 1e-8);
  CHECK((x.segment<3>(kP) - y.w).norm() < 1e-8);
  CHECK((y.q.toRotationMatrix() - rotation_WB(x0(kPhi), x0(kTheta), x0(kPsi))).norm() > 0.5);  // it rotated
}

TEST_CASE("PlantParams validates the body", "[sim][dynamics]") {
  Body b = test::paper_quadrotor().body;
  const PlantParams p(b);
  CHECK((p.inertia_inverse() * p.inertia() - Mat3::Identity()).norm() < 1e-12);
  Body bad = b;
  bad.mass = 0;
  CHECK_THROWS_AS(PlantParams(bad), std::invalid_argument);
  bad = b;
  bad.inertia(0, 0) = -1;
  CHECK_THROWS_WITH(PlantParams(bad), Catch::Contains("inertia"));
  bad = b;
  bad.drag_yaw = std::nan("");
  CHECK_THROWS_WITH(PlantParams(bad), Catch::Contains("drag_yaw"));
}
