// Real-time Planner (Algorithm 1) in closed loop with ftmr::sim and ftmr::control's NDI FTC
// (eq. (12)-(13), PD virtual control with the Table 2 gains). The scenario module's tests
// (tests/scenario) run the same scenarios through its runner with PD, SMC and BSC; here the
// planner's own behaviour is checked (phases, waypoint switching, stop at the goal).
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/planner/planner.hpp"
#include "ftmr/sim/simulator.hpp"
#include "test_fixtures.hpp"

using namespace ftmr;

namespace {
constexpr double kDeg = M_PI / 180.0;

struct RunResult {
  bool crashed = false;
  double t_arrive = -1, max_excess = 0, final_dist = 0, max_dist_after = 0;
  int replans = 0;
  int last_waypoint = 0;      ///< index of the waypoint flown to at the end
  bool phases_in_order = true;  ///< kAsmp/kPeHold before the first kPsmp, kArrived last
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
  NdiFtc ftc(qm.model);  // PD, Table 2 gains
  RunResult res;
  bool seen_psmp = false, seen_arrived = false;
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
    if (o.phase == PlannerPhase::kPsmp) seen_psmp = true;
    if (o.phase == PlannerPhase::kArrived) seen_arrived = true;
    if (seen_arrived && o.phase != PlannerPhase::kArrived) res.phases_in_order = false;
    if (!seen_psmp && opt.num_waypoints > 0 && o.phase == PlannerPhase::kArrived &&
        std::hypot(x(kX) - g.x, x(kY) - g.y) > opt.safe_zone_radius)
      res.phases_in_order = false;
    const double d = std::hypot(x(kX) - g.x, x(kY) - g.y);
    if (res.t_arrive >= 0) res.max_dist_after = std::max(res.max_dist_after, d);
    const NdiOutput u = ftc.compute(x, o.ref, so.dt);
    REQUIRE(u);
    REQUIRE(sim.step(u.thrust_airframe));  // thrust_coefficient 1: command = thrust
    res.max_excess = std::max(res.max_excess, sim.last_excess());
  }
  const State& x = sim.state();
  res.final_dist = std::hypot(x(kX) - g.x, x(kY) - g.y);
  res.replans = planner.replan_count();
  res.last_waypoint = planner.waypoint();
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
  o = PlannerOptions{};
  o.psmp_fixed_amplitude = -0.02;
  CHECK_THROWS_WITH(Planner(q, o), Catch::Contains("psmp_fixed_amplitude"));
  o = PlannerOptions{};
  o.psmp_frequency_factor = 0.4;  // outside [0.5, 2]
  CHECK_THROWS_WITH(Planner(q, o), Catch::Contains("psmp_frequency_factor"));
  o.psmp_frequency_factor = 1.0004;  // the authors' (docs/authors-code.md A1)
  o.psmp_fixed_amplitude = 0.02;
  CHECK_NOTHROW(Planner(q, o));
}

TEST_CASE("Planner with the authors' PSMP: constant a = 0.02 rad, omega_p = 1.0004 psi_dot_PSMP",
          "[planner][psmp]") {
  // docs/authors-code.md A1; the leg the planner designs is design_psmp's with those two values.
  const QuadFaultModel q = test::table1_model();
  PlannerOptions opt;
  opt.phi_pe = 40 * kDeg;
  opt.waypoints[0] = {25, -10};
  opt.num_waypoints = 1;
  opt.psmp_fixed_amplitude = 0.02;
  opt.psmp_frequency_factor = 1.0004;
  Planner planner(q, opt);
  State x = State::Zero();
  x(kZ) = 3;
  const PlanReport rep = planner.replan(0.0, x);
  REQUIRE(rep.psmp);
  CHECK(rep.psmp.a == 0.02);
  const double psi_dot = pe_yaw_rate(q, 40 * kDeg - 0.02) / std::cos(40 * kDeg - 0.02);  // eqs. (20), (21)
  CHECK(rep.psmp.omega == Approx(1.0004 * psi_dot).epsilon(1e-14));
  // The default options design a by (34)-(35): 0.8 x bound (35) for the fastest leg, not 0.02.
  Planner paper(q, [&] {
    PlannerOptions o = opt;
    o.psmp_fixed_amplitude = 0;
    o.psmp_frequency_factor = 1;
    return o;
  }());
  const PlanReport p2 = paper.replan(0.0, x);
  REQUIRE(p2.psmp);
  CHECK(p2.psmp.a == Approx(0.8 * p2.psmp.a_max).epsilon(1e-3));
  CHECK(p2.psmp.omega == Approx(p2.psmp.psi_dot_psmp).epsilon(1e-15));
}

TEST_CASE("Closed loop: ASMP -> PE hold -> PSMP reaches the safe zone of scenario II and stays",
          "[planner][closed_loop]") {
  // Scenario II of Nam et al. (goal (25, -10)), fault at rest at z = 10 m, phi0 = 10 deg.
  PlannerOptions opt;
  opt.phi_pe = 40 * kDeg;
  opt.asmp_horizon = std::nullopt;  // minimal certified (29)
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
  CHECK(r.phases_in_order);
  // Arrival needs real flight: the goal is 26.9 m away and the planner starts after the ASMP
  // and a 1 s hold, at most at the (F.7) speed of the amplitude bound (35).
  CHECK(r.t_arrive > 2.0);
  // Propositions 2 and 4: a certified ASMP (29) and PSMP amplitudes within the corrected (35)
  // keep the tracked inputs in U = [0, F_max] (the simulator's pre-clip excess stays 0).
  CHECK(r.max_excess < 1e-9);
  // After arrival the vehicle orbits the PE circle (R ~ 0.2 m) near where it stopped.
  CHECK(r.max_dist_after <= opt.safe_zone_radius + 0.5);  // PE orbit R ~ 0.2 m + coast
  CHECK(r.final_dist < opt.safe_zone_radius);
}

TEST_CASE("Closed loop: waypoint list (scenario III path of the authors)", "[planner][closed_loop]") {
  // docs/authors-code.md A14: the authors' RRT* waypoints for scenario III.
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
  CHECK(r.phases_in_order);
  // Waypoints are switched in order (within switching_radius): the planner ends on the last one.
  CHECK(r.last_waypoint == 5);
  CHECK(r.final_dist < opt.safe_zone_radius);
}
