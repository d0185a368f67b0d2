// Real-time Planner (Algorithm 1) in closed loop with ftmr::sim. The NDI law (12)-(13) with PD
// gains (Table 2: K_P = K_D = 10 attitude, 10 / 1 altitude) is written here as a TEST ORACLE
// only (ftmr::control is developed concurrently); the Jacobian terms of (11) are obtained by
// central differences of (phi_dot, theta_dot, z_dot)(x) along the exact plant derivative, which
// is affine in u = [u_f u_p u_q].
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "ftmr/planner/planner.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "ftmr/sim/simulator.hpp"
#include "test_fixtures.hpp"

using namespace ftmr;

namespace {
constexpr double kDeg = M_PI / 180.0;

Vec3 outputs_rate(const State& x) {  // (phi_dot, theta_dot, z_dot), eqs. (2)/(10)
  const Vec3 e = euler_rate_matrix(x(kPhi), x(kTheta)) * x.segment<3>(kP);
  return Vec3(e(0), e(1), x(kVz));
}

Vec6 wrench_of(const QuadFaultModel& q, const Vec3& u) {  // eqs. (5), (6), paper frame = B
  Vec6 w;
  w << u(1), u(2), q.b * (u(0) - 2 * u(1) / q.l), 0, 0, u(0);
  return w;
}

Vec3 second_derivs(const PlantParams& pl, const QuadFaultModel& q, const State& x, const Vec3& u) {
  const State xd = derivative(pl, x, wrench_of(q, u));
  const double h = 1e-6;
  return (outputs_rate(x + h * xd) - outputs_rate(x - h * xd)) / (2 * h);
}

/// NDI-PD: [phi'' theta'' z''] = nu, solved for u; returns rotor thrusts F1..F4 (F4 = 0).
RotorVec ndi_pd(const PlantParams& pl, const QuadFaultModel& q, const State& x, const AttitudeReference& r) {
  const Vec3 y(x(kPhi), x(kTheta), x(kZ)), yd = outputs_rate(x);
  const Vec3 nu(r.phi_ddot + 10 * (r.phi_dot - yd(0)) + 10 * (r.phi - y(0)),
                r.theta_ddot + 10 * (r.theta_dot - yd(1)) + 10 * (r.theta - y(1)),
                r.z_ddot + 1 * (r.z_dot - yd(2)) + 10 * (r.z - y(2)));
  const Vec3 c = second_derivs(pl, q, x, Vec3::Zero());
  Mat3 M;
  for (int j = 0; j < 3; ++j) M.col(j) = second_derivs(pl, q, x, Vec3::Unit(j)) - c;
  const Vec3 u = M.partialPivLu().solve(nu - c);
  RotorVec F = RotorVec::Zero(4);
  F(1) = u(1) / q.l;
  F(0) = 0.5 * (u(0) - F(1) - u(2) / q.l);
  F(2) = 0.5 * (u(0) - F(1) + u(2) / q.l);
  return F;
}

struct RunResult {
  bool crashed = false;
  double t_arrive = -1, max_excess = 0, final_dist = 0, max_dist_after = 0;
  int replans = 0;
};

RunResult fly(const PlannerOptions& opt, const State& x0, double t_end) {
  const Airframe a = test::paper_quadrotor();
  const QuadFaultModelResult qm = quad_fault_model(a, 3);
  REQUIRE(qm);
  Planner planner(qm.model, opt);
  SimOptions so;
  so.dt = 2e-3;
  Simulator sim(a, so);
  sim.inject_failure(rotor_bit(3), 0.0);
  sim.reset(x0, 0.0);
  const PlantParams pl(a.body);
  RunResult res;
  const Waypoint g = opt.waypoints[static_cast<size_t>(opt.num_waypoints - 1)];
  while (sim.time() < t_end) {
    const State& x = sim.state();
    if (std::abs(x(kPhi)) > M_PI / 2 || std::abs(x(kTheta)) > M_PI / 2 || x(kZ) < 0) {
      res.crashed = true;
      break;
    }
    const PlannerOutput o = planner.step(sim.time(), x);
    REQUIRE(std::isfinite(o.ref.phi));
    REQUIRE(std::isfinite(o.ref.phi_ddot));
    if (o.phase == PlannerPhase::kArrived && res.t_arrive < 0) res.t_arrive = sim.time();
    const double d = std::hypot(x(kX) - g.x, x(kY) - g.y);
    if (res.t_arrive >= 0) res.max_dist_after = std::max(res.max_dist_after, d);
    REQUIRE(sim.step(ndi_pd(pl, qm.model, x, o.ref)));
    res.max_excess = std::max(res.max_excess, sim.last_excess());
  }
  const State& x = sim.state();
  res.final_dist = std::hypot(x(kX) - g.x, x(kY) - g.y);
  res.replans = planner.replan_count();
  return res;
}

}  // namespace

TEST_CASE("PlannerOptions validation names the field", "[planner][options]") {
  const QuadFaultModel q = test::table1_model();
  PlannerOptions o;
  o.safe_zone_radius = -1;
  CHECK_THROWS_WITH(Planner(q, o), Catch::Contains("safe_zone_radius"));
  o = PlannerOptions{};
  o.num_waypoints = 33;
  CHECK_THROWS_WITH(Planner(q, o), Catch::Contains("num_waypoints"));
  o = PlannerOptions{};
  o.phi_pe = 70 * kDeg;  // outside the exact range (F1 > F_max), periodic_equilibrium test
  CHECK_THROWS_WITH(Planner(q, o), Catch::Contains("phi_pe"));
  o = PlannerOptions{};
  o.amplitude_fraction = 0;
  CHECK_THROWS_AS(Planner(q, o), std::invalid_argument);
}

TEST_CASE("Closed loop: ASMP -> PE hold -> PSMP reaches the safe zone of scenario II and stays",
          "[planner][closed_loop]") {
  // Scenario II of Nam et al. (goal (25, -10)), fault at rest at z = 10 m, phi0 = 10 deg.
  PlannerOptions opt;
  opt.phi_pe = 40 * kDeg;
  opt.asmp_horizon = 0;  // minimal certified (29)
  opt.waypoints[0] = {25, -10};
  opt.num_waypoints = 1;
  opt.safe_zone_radius = 2.0;
  State x0 = State::Zero();
  x0(kZ) = 10;
  x0(kPhi) = 10 * kDeg;
  const RunResult r = fly(opt, x0, 60.0);
  WARN("scenario II: arrived at t = " << r.t_arrive << " s, final distance " << r.final_dist
                                      << " m, max distance after arrival " << r.max_dist_after
                                      << " m, re-plans " << r.replans << ", max thrust excess "
                                      << r.max_excess << " N");
  CHECK_FALSE(r.crashed);
  REQUIRE(r.t_arrive > 0);
  // After arrival the vehicle orbits the PE circle (R ~ 0.2 m) near where it stopped.
  CHECK(r.max_dist_after <= opt.safe_zone_radius + 0.5);  // PE orbit R ~ 0.2 m + coast
  CHECK(r.final_dist < opt.safe_zone_radius);
}

TEST_CASE("Closed loop: waypoint list (scenario III path of the authors)", "[planner][closed_loop]") {
  // reference-implementation.md: the authors' RRT* waypoints for scenario III.
  PlannerOptions opt;
  opt.phi_pe = 40 * kDeg;
  const double wp[6][2] = {{2.95, 9.56}, {2.59, 24.14}, {15.81, 27.95}, {29.88, 27.92}, {34, 36}, {40, 44}};
  for (int i = 0; i < 6; ++i) opt.waypoints[static_cast<size_t>(i)] = {wp[i][0], wp[i][1]};
  opt.num_waypoints = 6;
  opt.switching_radius = 1.5;
  State x0 = State::Zero();
  x0(kZ) = 10;
  const RunResult r = fly(opt, x0, 120.0);
  WARN("scenario III waypoints: arrived at t = " << r.t_arrive << " s, final distance " << r.final_dist
                                                 << " m, re-plans " << r.replans);
  CHECK_FALSE(r.crashed);
  REQUIRE(r.t_arrive > 0);
  CHECK(r.final_dist < opt.safe_zone_radius);
}
