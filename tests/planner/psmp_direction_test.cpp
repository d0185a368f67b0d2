// PSMP mean-velocity direction (F.7) vs the realised one, and the planner's route-following
// options (lookahead_distance, switch_on_closest_approach) in closed loop with NdiFtc.
#include <catch2/catch.hpp>
#include <cmath>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/planner/inverse_dynamics.hpp"
#include "ftmr/planner/planner.hpp"
#include "ftmr/planner/psmp.hpp"
#include "ftmr/sim/simulator.hpp"
#include "test_fixtures.hpp"

using namespace ftmr;

namespace {
constexpr double kDeg = M_PI / 180.0;

/// One PSMP leg in the paper model: phi, theta follow the reference exactly (NDI reference
/// inversion, planner/inverse_dynamics.hpp), r integrated from r_dot (lag I_z/k_r) or set to
/// the quasi-steady r_PE(phi_d) (the (F.1)/r_PSMP model). Horizontal dynamics (F.2):
/// v' = -(k_t/m) v + g tan(phi) (sin psi, -cos psi). Starts on the PE orbit (30 s at phi_PE),
/// psi(t_p) = heading + pi/2. Returns the direction (rad, relative to heading) of the mean
/// horizontal force g tan(phi) (sin psi, -cos psi) over PSMP period k (0-based); the mean
/// velocity is that force / (k_t/m) once the drag transient has decayed.
double force_direction_error(bool yaw_lag, int k) {
  const QuadFaultModel q = test::table1_model();
  const PeriodicEquilibrium pe = periodic_equilibrium(q, 40 * kDeg);
  const double heading = 0.3;
  const PsmpPlan p = design_psmp(q, pe, 0, 0, 0, heading + M_PI / 2, 100 * std::cos(heading),
                                 100 * std::sin(heading), 0, 0, 0.8);
  REQUIRE(p);
  const double T = 2 * M_PI / std::abs(p.omega), dt = 1e-4;
  double r = pe.r, psi = heading + M_PI / 2 - pe.psi_dot * 30.0, fx = 0, fy = 0;
  for (double t = -30.0; t < (k + 1) * T; t += dt) {
    AttitudeReference ref = p.reference(t, 0);
    if (t < 0) ref = AttitudeReference{}, ref.phi = pe.phi;
    const double rr = yaw_lag ? r : pe_yaw_rate(q, ref.phi);
    const ReferenceInverse inv = reference_inverse_dynamics(q, ref, rr);
    REQUIRE(inv);
    if (t >= k * T) {
      fx += std::tan(ref.phi) * std::sin(psi) * dt;
      fy += -std::tan(ref.phi) * std::cos(psi) * dt;
    }
    psi += (inv.q * std::sin(ref.phi) + rr * std::cos(ref.phi)) * dt;  // eq. (2), theta = 0
    if (yaw_lag) r += inv.r_dot * dt;
  }
  return std::remainder(std::atan2(fy, fx) - heading, 2 * M_PI);
}

struct RouteRun {
  bool crashed = false;
  double t_arrive = -1, max_dev = 0, rms_dev = 0;
};

/// Distance from (x, y) to the polyline route.
double route_distance(double x, double y, const Waypoint* r, int n) {
  double best = 1e300;
  for (int i = 0; i + 1 < n; ++i) {
    const double dx = r[i + 1].x - r[i].x, dy = r[i + 1].y - r[i].y, L2 = dx * dx + dy * dy;
    const double s = std::min(1.0, std::max(0.0, ((x - r[i].x) * dx + (y - r[i].y) * dy) / L2));
    best = std::min(best, std::hypot(x - r[i].x - s * dx, y - r[i].y - s * dy));
  }
  return best;
}

/// Scenario-III-like route (the authors' first four waypoints, docs/authors-code.md A14)
/// flown with the PD NDI FTC, fault at t = 0 from hover at (0, 0, 3). Deviation measured from
/// the first PSMP step until arrival.
RouteRun fly_route(double lookahead, bool closest) {
  const Airframe a = test::paper_quadrotor();
  const QuadFaultModelResult qm = quad_fault_model(a, 3);
  REQUIRE(qm);
  const Waypoint route[] = {{0, 0}, {2.95, 9.56}, {2.59, 24.14}, {15.81, 27.95}, {29.88, 27.92}};
  PlannerOptions opt;
  opt.asmp_horizon = std::nullopt;  // minimal certified, as scenario III
  opt.num_waypoints = 4;
  for (int i = 0; i < 4; ++i) opt.waypoints[static_cast<size_t>(i)] = route[i + 1];
  opt.lookahead_distance = lookahead;
  opt.switch_on_closest_approach = closest;
  Planner planner(qm.model, opt);
  SimOptions so;
  so.dt = 5e-3;
  Simulator sim(a, so);
  sim.inject_failure(rotor_bit(3), 0.0);
  State x0 = State::Zero();
  x0(kZ) = 3;
  sim.reset(x0, 0.0);
  NdiFtc ftc(qm.model);
  RouteRun res;
  bool psmp = false;
  double sum2 = 0;
  int n = 0;
  while (sim.time() < 120) {
    const State& x = sim.state();
    if (std::abs(x(kPhi)) > M_PI / 2 || x(kZ) < 0) {
      res.crashed = true;
      break;
    }
    const PlannerOutput o = planner.step(sim.time(), x);
    if (o.phase == PlannerPhase::kPsmp) psmp = true;
    if (o.phase == PlannerPhase::kArrived) {
      res.t_arrive = sim.time();
      break;
    }
    if (psmp) {
      const double d = route_distance(x(kX), x(kY), route, 5);
      res.max_dev = std::max(res.max_dev, d);
      sum2 += d * d;
      ++n;
    }
    const NdiOutput u = ftc.compute(x, o.ref, so.dt);
    REQUIRE(u);
    REQUIRE(sim.step(u.thrust_airframe));
  }
  res.rms_dev = n > 0 ? std::sqrt(sum2 / n) : 0;
  return res;
}
}  // namespace

TEST_CASE("PSMP mean force direction: the yaw-rate lag turns it right in the first period",
          "[planner][psmp]") {
  // Source: simulation of the paper model (above), Table 1, phi_PE = 40 deg, a = 0.8 a_max.
  // (F.7) predicts 0. With the quasi-steady yaw rate (the (F.1)/r_PSMP assumption) the first
  // period's mean force is turned LEFT (simulated +2.2 deg); with the yaw-rate lag (time
  // constant I_z/k_r = 0.44 s vs T_PSMP = 1.14 s) it is turned RIGHT (simulated -4.0 deg),
  // matching the ~4 deg right bias seen in scenario III, where every leg is re-designed after
  // one period. Second period (lag): +3.7 deg (mean yaw rate != omega_p, second order in a).
  const double quasi0 = force_direction_error(false, 0), lag0 = force_direction_error(true, 0);
  const double lag1 = force_direction_error(true, 1);
  WARN("first-period force direction error: quasi-steady " << quasi0 / kDeg << " deg, lag " << lag0 / kDeg
                                                           << " deg; second period (lag) " << lag1 / kDeg << " deg");
  CHECK(quasi0 > 0);
  CHECK(quasi0 < 5 * kDeg);
  CHECK(lag0 < -2 * kDeg);
  CHECK(lag0 > -8 * kDeg);
  CHECK(lag0 - quasi0 < -4 * kDeg);
}

TEST_CASE("Planner look-ahead and closest-approach switching keep the route tighter",
          "[planner][route]") {
  // Source: closed-loop simulation (PD NDI FTC, 5 ms), route = the authors' scenario III
  // waypoints 1-4. Both runs must arrive; with lookahead 2.5 m + closest-approach switching the
  // RMS deviation from the route must be lower than with eq. (34) aimed at the waypoints
  // (measured in scenario III: 0.85 -> 0.61 m for PD), and the max deviation stays below the
  // 1.6 m route clearance of scenario III plus the PE orbit radius at phi_PE = 40 deg (route
  // clearance from simulate-scenario; radius eq. (19) with the heading rate psi_dot_PE = 0.2016 m,
  // periodic_equilibrium_test.cpp).
  const RouteRun base = fly_route(0.0, false), la = fly_route(2.5, true);
  const PeriodicEquilibrium pe40 = periodic_equilibrium(test::table1_model(), 40 * kDeg);
  REQUIRE(pe40);
  WARN("route deviation: waypoint aim max " << base.max_dev << " m rms " << base.rms_dev << " m arrival "
                                            << base.t_arrive << " s; look-ahead max " << la.max_dev << " m rms "
                                            << la.rms_dev << " m arrival " << la.t_arrive << " s");
  REQUIRE_FALSE(base.crashed);
  REQUIRE_FALSE(la.crashed);
  CHECK(base.t_arrive > 0);
  CHECK(la.t_arrive > 0);
  CHECK(la.rms_dev < base.rms_dev);
  CHECK(la.max_dev < 1.6 + pe40.radius);
}

TEST_CASE("PlannerOptions.lookahead_distance is validated", "[planner][options]") {
  PlannerOptions o;
  o.lookahead_distance = -1;
  CHECK_THROWS_WITH(Planner(test::table1_model(), o), Catch::Contains("lookahead_distance"));
}
