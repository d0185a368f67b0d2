// Spinning hover with rotor drag (equilibrium/drag_hover.hpp, docs/rotor-drag.md).
//
// Where the expected values come from:
//   - drag-free limit: the relaxed-hover search of hover_after_failure.cpp (its own NLP with exact
//     derivatives, checked by recheck_test.cpp) on the same airframe;
//   - the balances: sim/dynamics.hpp's derivative() with the simulator's drag wrench
//     (sim/rotor_drag.hpp) at the equilibrium state must give w_dot = 0 and the centripetal
//     acceleration -Omega^2 d; and the open-loop simulator started there must stay on it;
//   - second method: the fixed-point LP (drag_hover_lp, vertex enumeration, no NLP) at the
//     reported (n, Omega) must reach the NLP's margin;
//   - the linearised special case (hand derivation, docs/rotor-drag.md): about a vertical spin a
//     hub at distance rho_i from the axis moves at Omega rho_i tangentially, so its drag
//     -c_d omega_i Omega rho_i gives the yaw torque -c_d omega_i rho_i^2 Omega: the body-damping
//     airframe with drag_yaw = sum_i c_d omega_i rho_i^2 and drag_translational = k_t + sum_i c_d
//     omega_i has the same spinning hover up to the terms that vanish with the tilt and the orbit.
#include <catch2/catch.hpp>

#include <cmath>

#include "equilibrium_test_util.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/equilibrium/drag_hover.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "ftmr/sim/simulator.hpp"

using namespace ftmr;
using namespace ftmr::equilibrium;

namespace {

Airframe drag_quad() {
  return load_airframe(std::string(FTMR_TEST_DIR) + "/data/quadrotor_rotor_drag.toml");
}

/// The shipped Gazebo x500 with the rotor drag of its SDF (data/vehicles/x500/models/x500/model.sdf motor plugins:
/// rotorDragCoefficient 8.06428e-05, rollingMomentCoefficient 1e-06, motorConstant 8.54858e-06).
Airframe x500_with_sdf_drag() {
  Airframe a = eq_test::preset("x500_gz");
  for (Rotor& r : a.rotors) {
    r.drag_coefficient = 8.06428e-05;
    r.rolling_moment_coefficient = 1e-06;
    r.motor_constant = 8.54858e-06;
  }
  return a;
}

/// Initial state on the reported spin: attitude from n (ZYX, psi = 0), w = Omega n, CoM velocity
/// R_WB (Omega n x d). Written out here, independent of the module.
State state_on(const SpinningHover& s, double z0) {
  const Vec3 n = s.up.normalized();
  const double theta = std::asin(-n.x()), phi = std::atan2(n.y(), n.z());
  const Mat3 R = rotation_WB(phi, theta, 0);
  State x = State::Zero();
  x(kZ) = z0;
  x.segment<3>(kVx) = R * (s.yaw_rate * n.cross(s.orbit_offset));
  x(kPhi) = phi;
  x(kTheta) = theta;
  x.segment<3>(kP) = s.yaw_rate * n;
  return x;
}

RotorVec commands(const Airframe& a, const Eigen::VectorXd& F) {
  RotorVec u = RotorVec::Zero(a.num_rotors());
  for (int i = 0; i < a.num_rotors(); ++i) u[i] = F[i] / a.rotors[static_cast<size_t>(i)].thrust_coefficient;
  return u;
}

HoverAfterFailureOptions options() {
  HoverAfterFailureOptions o;
  o.compare_theta_pe_zero = false;
  return o;
}

}  // namespace

TEST_CASE("drag formulation without drag reproduces the relaxed hover", "[drag_hover]") {
  // quadrotor_paper, R4 (index 3) lost: the drag NLP (variables n, Omega, sqrt-thrusts, orbit
  // offset) and the relaxed-hover NLP (n, Omega, thrusts; orbit eliminated) describe the same
  // family; their optima must agree.
  const Airframe a = eq_test::preset("quadrotor_paper");
  const HoverAfterFailureOptions o = options();
  const FailureCase ref = classify_failure(a, {3}, o);
  REQUIRE(ref.spinning.exists);
  const HoverModel m = make_hover_model(a, {3});
  const HoverDrag none = make_hover_drag(a, m);
  REQUIRE_FALSE(none.any);
  const SpinningHover s = solve_spinning_with_drag(m, none, o);
  REQUIRE(s.exists);
  CHECK(std::abs(*s.margin - *ref.spinning.margin) <= 1e-6);
  CHECK(std::abs(s.yaw_rate - ref.spinning.yaw_rate) <= 1e-4 * std::abs(ref.spinning.yaw_rate));
  CHECK(std::abs(s.orbit_radius - ref.spinning.orbit_radius) <= 1e-6);
  CHECK(s.solvers_agree);
}

TEST_CASE("rotor-drag spinning hovers satisfy the simulator's balances and are held open loop", "[drag_hover]") {
  const HoverAfterFailureOptions o = options();
  for (const Airframe& a : {drag_quad(), x500_with_sdf_drag()}) {
    for (int lost = 0; lost < 4; ++lost) {
      INFO(a.name << ", rotor " << lost + 1 << " lost");
      const FailureCase c = classify_failure(a, {lost}, o);
      const SpinningHover& s = c.spinning;
      REQUIRE(s.rotor_drag);
      REQUIRE(s.ipopt.margin);
      REQUIRE(s.nlopt.margin);
      INFO("margin " << (s.margin ? *s.margin : -1e9) << " N, Omega " << s.yaw_rate << " rad/s, radius "
                     << s.orbit_radius << " m, ipopt " << *s.ipopt.margin << ", nlopt " << *s.nlopt.margin);
      CHECK(s.solvers_agree);
      if (!s.exists) continue;
      // Balances through sim/dynamics.hpp: derivative() with the simulator's drag wrench.
      Simulator sim(a);
      sim.inject_failure(rotor_bit(lost), 0.0);
      const RotorVec u = commands(a, s.thrusts);
      RotorVec applied = u;
      applied[lost] = 0;
      const State x0 = state_on(s, 10.0);
      const Vec6 wrench = sim.effectiveness() * applied;
      const State dx = derivative(sim.plant(), x0, wrench, sim.drag(), rotor_speeds_from_commands(sim.drag(), applied));
      const Mat3 R = rotation_WB(x0(kPhi), x0(kTheta), 0);
      const Vec3 a_expected = R * (-s.yaw_rate * s.yaw_rate * s.orbit_offset);  // centripetal, W
      CHECK((dx.segment<3>(kP)).norm() <= 1e-9 * std::max(1.0, std::abs(s.yaw_rate)));
      CHECK((dx.segment<3>(kVx) - a_expected).norm() <= 1e-9 * a.body.gravity);
      // Open loop over three periods: the state stays on the spin (tolerances as recheck_test.cpp).
      sim.reset(x0);
      const double period = 2 * eq_test::kPi / std::abs(s.yaw_rate);
      const int steps = static_cast<int>(std::ceil(3 * period / sim.options().dt));
      const Vec3 centre = x0.head<3>() - R * s.orbit_offset;
      double drift_rate = 0, drift_alt = 0, drift_radius = 0;
      for (int k = 0; k < steps; ++k) {
        REQUIRE(sim.step(u));
        const State& x = sim.state();
        drift_rate = std::max(drift_rate, (x.segment<3>(kP) - x0.segment<3>(kP)).norm());
        drift_alt = std::max(drift_alt, std::abs(x(kZ) - x0(kZ)));
        drift_radius = std::max(drift_radius, std::abs((x.head<2>() - centre.head<2>()).norm() - s.orbit_radius));
      }
      INFO("drift: rate " << drift_rate << " rad/s, altitude " << drift_alt << " m, radius " << drift_radius << " m");
      CHECK(drift_rate <= 1e-6);
      CHECK(drift_alt <= 1e-6);
      CHECK(drift_radius <= 1e-6);
    }
  }
}

TEST_CASE("rotor drag: the fixed-point LP at the reported (n, Omega) reaches the NLP margin", "[drag_hover]") {
  // Second method: at fixed (n, Omega) the best thrusts are an exact LP (vertex enumeration) once
  // the rotor speeds have settled; the NLP optimum is a point of that LP, so the two margins agree.
  const HoverAfterFailureOptions o = options();
  for (const Airframe& a : {drag_quad(), x500_with_sdf_drag()}) {
    const FailureCase c = classify_failure(a, {0}, o);
    const SpinningHover& s = c.spinning;
    REQUIRE(s.ipopt.margin);
    const double nlp = std::max(*s.ipopt.margin, s.nlopt.margin ? *s.nlopt.margin : -1e300);
    const HoverModel m = make_hover_model(a, {0});
    const HoverDrag dr = make_hover_drag(a, m);
    Vec3 n = s.up;
    double Om = s.yaw_rate;
    if (!s.exists) {  // the reported point is cleared when the margin is negative: skip
      WARN(a.name << ": no spinning hover (margin " << nlp << " N); LP check at its point skipped");
      continue;
    }
    const DragLp lp = drag_hover_lp(m, dr, n, Om, 60);
    INFO(a.name << ": NLP " << nlp << " N, LP " << lp.margin << " N after " << lp.iterations << " passes");
    REQUIRE(lp.status == LpStatus::kOk);
    CHECK(lp.converged);
    CHECK(std::abs(lp.margin - nlp) <= 1e-6);
    CHECK((lp.d - s.orbit_offset).norm() <= 1e-6);
  }
}

TEST_CASE("rotor drag about an upright spin equals body yaw damping sum c_d omega rho^2", "[drag_hover]") {
  // The hexacopter of Giribet et al. (vertical rotors, hubs in the CoM plane) with rotor drag and
  // no body drag, rotor 1 lost, held upright (n = e_z) at fixed yaw rates. Every hub velocity
  // Omega e_z x (d + p_i) is then horizontal (v_perp = v) and the yaw torque of the drag is
  //   e_z . p_i x D_i = -c_d omega_i Omega p_i . (p_i + d) = -c_d omega_i Omega (rho_i^2 - d . (p_i + d)),
  // i.e. the body damping k_r = sum c_d omega_i rho_i^2 up to terms of relative order |d| / l.
  // The drag forces sum to -Omega e_z x sum c_d omega_i (d + p_i): a lateral force that only moves
  // the orbit (horizontal balance), not the thrusts. So the exact LPs at (e_z, Omega) agree to
  // O(|d| / l) of the yaw torque.
  Airframe a = eq_test::preset("hexacopter_paper");
  for (Rotor& r : a.rotors) {
    r.drag_coefficient = 2e-4;
    r.motor_constant = 1e-5;
  }
  const HoverModel m = make_hover_model(a, {0});
  const HoverDrag dr = make_hover_drag(a, m);
  for (double Om : {-8.0, -4.0, -2.0, 2.0, 4.0, 8.0}) {
    const DragLp lp = drag_hover_lp(m, dr, Vec3::UnitZ(), Om, 60);
    REQUIRE(lp.status == LpStatus::kOk);
    REQUIRE(lp.converged);
    double kr = 0, torque_bound = 0;
    for (int i = 0; i < m.m(); ++i) {
      const double omega = dr.speed(i, lp.F[i]);
      const Vec3 rho = (lp.d + dr.p.col(i)) - Vec3::UnitZ() * (lp.d + dr.p.col(i)).z();
      kr += dr.c_d[i] * omega * rho.squaredNorm();
      torque_bound += dr.c_d[i] * omega * std::abs(Om) * std::abs(lp.d.dot(dr.p.col(i) + lp.d));
    }
    HoverModel mb = m;
    mb.k_r = kr;
    const MarginLp body = relaxed_hover_lp(mb, Vec3::UnitZ(), Om);
    REQUIRE(body.status == LpStatus::kOk);
    INFO("Omega " << Om << ": rotor drag margin " << lp.margin << " N, |d| = " << lp.d.norm() << " m; body k_r = " << kr
                  << " N m s/rad: margin " << body.margin << " N; neglected yaw torque <= " << torque_bound << " N m");
    CHECK(lp.d.norm() < 0.01 * m.arm);
    // A yaw torque error delta moves the optimal thrusts by at most delta / min |yaw column| of the
    // five rotors (each gives c k_f = 0.5187 N m per N): the margin by at most that.
    CHECK(std::abs(lp.margin - body.margin) <= torque_bound / 0.5187406296851574 + 1e-9);
  }
}

TEST_CASE("DragHoverNlp: the Hessian of the Lagrangian matches differences of its Jacobian", "[drag_hover]") {
  const Airframe a = x500_with_sdf_drag();
  const HoverModel m = make_hover_model(a, {0});
  const HoverDrag dr = make_hover_drag(a, m);
  const DragHoverNlp nlp(m, dr, 0.0, 50.0, 1.0);
  Eigen::VectorXd F(3);
  F << 5.0, 1.0, 6.0;
  const Eigen::VectorXd x = nlp.pack(Vec3(0.1, -0.2, 0.97), 12.0, F, Vec3(0.01, 0.02, 0.0), 0.5);
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(nlp.num_constraints(), -1.0, 2.0);
  Eigen::MatrixXd H, Jp, Jm;
  nlp.hessian(x, lambda, H);
  const double eps = 1e-5;
  for (int j = 0; j < nlp.num_variables(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += eps;
    xm[j] -= eps;
    nlp.jacobian(xp, Jp);
    nlp.jacobian(xm, Jm);
    const Eigen::VectorXd col = (Jp - Jm).transpose() * lambda / (2 * eps);
    INFO("column " << j);
    CHECK((H.col(j) - col).cwiseAbs().maxCoeff() <= 1e-4 * std::max(1.0, H.cwiseAbs().maxCoeff()));
  }
}
