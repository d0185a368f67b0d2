// Tests of the scenario module (Nam et al. Section 5 scenarios on top of control + planner + sim).
// Every expected value names its source. Airframe: data/airframes/quadrotor_paper.toml (Table 1).
#include <catch2/catch.hpp>
#include "paper_vehicle.hpp"
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/scenario/scenario.hpp"
#include "ftmr/scenario/scenario_file.hpp"
#include "ftmr/sim/recorder.hpp"

using namespace ftmr;

namespace {

constexpr double kDeg = kScenarioDeg;

using ftmr::test::paper_airframe;
using ftmr::test::paper_model;

/// A shipped scenario file (data/scenarios/<name>.toml).
ScenarioSpec shipped(const std::string& name) {
  return load_scenario_file(std::string(FTMR_DATA_DIR) + "/scenarios/" + name + ".toml");
}

ScenarioHooks threads(int n) {
  ScenarioHooks h;
  h.threads = n;
  return h;
}

/// The route of a spec (PlannerOptions::waypoints).
std::vector<Waypoint> route_of(const ScenarioSpec& s) {
  return {s.planner.waypoints.begin(), s.planner.waypoints.begin() + s.planner.num_waypoints};
}

/// The authors' grids, shipped in the repository (provenance and layout: data/reference/README.md).
std::string upstream_path() { return std::string(FTMR_DATA_DIR) + "/reference/upstream_grid.json"; }

bool same(const RunFigures& a, const RunFigures& b) {
  return a.rmse_attitude_rad == b.rmse_attitude_rad && a.rmse_target_rad == b.rmse_target_rad &&
         a.max_attitude_error_rad == b.max_attitude_error_rad && a.alt_err_signed_m == b.alt_err_signed_m &&
         a.sat_excess_max_N == b.sat_excess_max_N && a.sat_time_s == b.sat_time_s &&
         a.crash_time_s == b.crash_time_s;
}

}  // namespace

// ------------------------------------------------------------------------- building blocks

TEST_CASE("fault_state: Euler angles in the paper frame, also for an X airframe", "[scenario][run]") {
  // Paper airframe, rotor R4 lost: P = B (quad_fault_model yaw_offset 0), so the state holds
  // (phi0, theta0, 0) exactly.
  const QuadFaultModel q = paper_model();
  REQUIRE(q.yaw_offset == 0.0);
  const State x = fault_state(q, 0.3, -0.2, 3.0);
  CHECK(x(kPhi) == 0.3);
  CHECK(x(kTheta) == -0.2);
  CHECK(x(kPsi) == 0.0);
  CHECK(x(kZ) == 3.0);
  // X airframe (rotors rotated by 45 deg): P != B. Independent check: to_paper_frame (control
  // module) of the B state must give back (phi0, theta0, 0).
  Airframe xa = paper_airframe();
  const double c = std::sqrt(0.5);
  for (Rotor& r : xa.rotors) {
    const Vec3 p = r.position_B;
    r.position_B = Vec3(c * (p.x() - p.y()), c * (p.x() + p.y()), p.z());
  }
  const QuadFaultModelResult xm = quad_fault_model(xa, 3);
  REQUIRE(xm);
  REQUIRE(std::abs(xm.model.yaw_offset) > 0.1);
  const State xb = fault_state(xm.model, 0.3, -0.2, 3.0);
  const PaperFrameState X = to_paper_frame(xm.model, xb);
  CHECK(X.phi == Approx(0.3).margin(1e-12));
  CHECK(X.theta == Approx(-0.2).margin(1e-12));
  CHECK(X.psi == Approx(0.0).margin(1e-12));
  CHECK(state_in_paper_frame(xm.model, xb)(kPhi) == Approx(0.3).margin(1e-12));
}

TEST_CASE("point_in_obstacle: hand cases on the rectangle [10, 14] x [0, 8]", "[scenario][run]") {
  const Obstacle o{10, 0, 4, 8};  // docs/authors-code.md A13 obstacle [10, 0, 4, 8]
  CHECK(point_in_obstacle(o, 12, 4, 0));      // interior
  CHECK(point_in_obstacle(o, 10, 0, 0));      // corner belongs to the closed set
  CHECK_FALSE(point_in_obstacle(o, 9.9, 4, 0));
  CHECK(point_in_obstacle(o, 9.9, 4, 0.2));   // 0.1 m outside, inflation 0.2 m
  CHECK_FALSE(point_in_obstacle(o, 14.3, 8.3, 0.2));
}

TEST_CASE("Options are validated with the key named", "[scenario][options]") {
  ScenarioSpec h = shipped("I");
  h.monte_carlo.runs = 0;
  CHECK_THROWS_WITH(run_scenario(h, paper_airframe()), Catch::Contains("ScenarioSpec.monte_carlo.runs"));
  ScenarioSpec g = shipped("I-2");
  g.grid.step = 0;
  CHECK_THROWS_WITH(run_scenario(g, paper_airframe()), Catch::Contains("ScenarioSpec.grid.step"));
  ScenarioSpec w = shipped("II");
  w.planner.num_waypoints = 0;
  CHECK_THROWS_WITH(run_scenario(w, paper_airframe()), Catch::Contains("num_waypoints"));
  ScenarioSpec f = shipped("III");
  f.waypoint.field.obstacles[2].width = 0;
  CHECK_THROWS_WITH(run_scenario(f, paper_airframe()), Catch::Contains("ScenarioSpec.waypoint.field.obstacles[2]"));
  f = shipped("III");
  f.planner.asmp_horizon = -1.0;  // an explicit horizon must be > 0 (unset = minimal certified)
  CHECK_THROWS_WITH(run_scenario(f, paper_airframe()), Catch::Contains("asmp_horizon"));
  f = shipped("II");
  f.compare_governor = true;  // II has no [governor_comparison]
  CHECK_THROWS_WITH(run_scenario(f, paper_airframe()), Catch::Contains("governor_comparison"));
  ScenarioRunOptions r;
  r.position_gain = -1;
  CHECK_THROWS_WITH(simulate_run(paper_airframe(), fault_state(paper_model(), 0, 0, 3), r),
                    Catch::Contains("position_gain"));
  r = ScenarioRunOptions{};
  r.reference = ReferenceSource::kStandalonePosition;  // needs a route (its goal)
  CHECK_THROWS_WITH(simulate_run(paper_airframe(), fault_state(paper_model(), 0, 0, 3), r),
                    Catch::Contains("planner.num_waypoints"));
  r = ScenarioRunOptions{};
  r.reference = ReferenceSource::kPlanner;
  r.planner.phi_pe = 70 * kDeg;  // outside the exact PE range (planner test: F1 > F_max)
  CHECK_THROWS_WITH(simulate_run(paper_airframe(), fault_state(paper_model(), 0, 0, 3), r),
                    Catch::Contains("phi_pe"));
}

// ------------------------------------------------------------------------- scenario I

TEST_CASE("Scenario I draws: phi0 ~ N(20 deg, 10 deg) from the seed", "[scenario][I]") {
  // Paper Sec. 5.1: mean 20 deg, sd 10 deg. For n = 20000 draws the sample mean has standard
  // error 10/sqrt(n) = 0.071 deg (check within 4 of them) and the sample sd is within 2 %.
  MonteCarloSpec o = shipped("I").monte_carlo;
  REQUIRE(o.phi0_mean == 20 * kDeg);
  REQUIRE(o.phi0_sd == 10 * kDeg);
  o.runs = 20000;
  o.seed = 7;
  const SampleStats s = sample_stats(hover_initial_rolls(o));
  CHECK(s.mean / kDeg == Approx(20.0).margin(4 * 10 / std::sqrt(20000.0)));
  CHECK(s.sd / kDeg == Approx(10.0).epsilon(0.02));
  // The documented recipe (scenarios.hpp, hover_initial_rolls): phi0_k = mean + sd n_k, n_k the
  // k-th draw of std::normal_distribution<double>(0, 1) on std::mt19937_64(seed), recomputed here;
  // so fewer runs give a prefix of the same sequence.
  const std::vector<double> many = hover_initial_rolls(o);
  o.runs = 50;
  const std::vector<double> draws = hover_initial_rolls(o);
  REQUIRE(draws.size() == 50);
  std::mt19937_64 gen(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (size_t k = 0; k < draws.size(); ++k) {
    const double expected = o.phi0_mean + o.phi0_sd * normal(gen);
    CHECK(draws[k] == expected);
    CHECK(many[k] == expected);
  }
  MonteCarloSpec o2 = o;
  o2.seed = 8;
  CHECK(hover_initial_rolls(o) != hover_initial_rolls(o2));
}

TEST_CASE("Scenario I: same seed -> identical output, different seed -> different", "[scenario][I]") {
  ScenarioSpec o = shipped("I");
  o.monte_carlo.runs = 4;
  o.loop.duration = 2.0;
  o.loop.metrics_end = 2.0;
  o.controllers = {VirtualControl::kPD, VirtualControl::kBSC};
  o.monte_carlo.seed = 42;
  const HoverMonteCarloReport a = run_hover_monte_carlo(paper_airframe(), o, threads(1));
  // thread count must not change anything
  const HoverMonteCarloReport b = run_hover_monte_carlo(paper_airframe(), o, threads(2));
  o.monte_carlo.seed = 43;
  const HoverMonteCarloReport c = run_hover_monte_carlo(paper_airframe(), o, threads(2));
  REQUIRE(a.controllers.size() == 2);
  CHECK(a.phi0_rad == b.phi0_rad);
  CHECK(a.phi0_rad != c.phi0_rad);
  for (size_t k = 0; k < 2; ++k)
    for (int i = 0; i < o.monte_carlo.runs; ++i) {
      CHECK(same(a.controllers[k].standalone.runs[static_cast<size_t>(i)], b.controllers[k].standalone.runs[static_cast<size_t>(i)]));
      CHECK(same(a.controllers[k].planner.runs[static_cast<size_t>(i)], b.controllers[k].planner.runs[static_cast<size_t>(i)]));
    }
  CHECK(a.controllers[0].standalone.rmse_deg.mean != c.controllers[0].standalone.rmse_deg.mean);
  // Stand-alone RMSE against phi_d = 0 is at least the RMS of a decaying error that starts at
  // |phi0|: nonzero; with the planner the ASMP starts at phi0 (zero initial error), so its
  // tracking RMSE is far below the stand-alone one (paper Table 3: planner < stand-alone).
  for (const HoverMonteCarloController& hc : a.controllers)
    CHECK(hc.planner.rmse_deg.mean < hc.standalone.rmse_deg.mean);
}

// ------------------------------------------------------------------------- Proposition 2

TEST_CASE("Proposition 2: a certified ASMP is tracked without leaving [0, F_max]", "[scenario][asmp]") {
  // Eq. (29) certifies that the ASMP reference needs inputs in U = {0 <= F_i <= F_max}; with an
  // FTC that tracks it (zero initial error: the ASMP starts at phi0 with the initial rates 0)
  // the simulated commanded thrusts stay in U over [0, T^A]. Horizons from
  // minimal_certified_horizon (planner module), phi_PE = 40 deg, 0 <= phi0 <= phi_PE as in
  // Proposition 2; threshold 0: any excess counts.
  const QuadFaultModel q = paper_model();
  for (double phi0_deg : {0.0, 10.0, 20.0, 30.0}) {
    const double phi0 = phi0_deg * kDeg;
    const AsmpHorizon h = minimal_certified_horizon(q, 0.0, RollInitial{phi0, 0, 0}, 40 * kDeg, 0.0);
    REQUIRE(h);
    for (VirtualControl law : {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC}) {
      for (GainPreset preset : {GainPreset::kPaper, GainPreset::kCode}) {
        if (law != VirtualControl::kSMC && preset == GainPreset::kCode) continue;  // same gains
        ScenarioRunOptions ro;
        ro.controller = controller_options(law, preset);
        ro.reference = ReferenceSource::kPlanner;
        ro.planner.phi_pe = 40 * kDeg;
        ro.planner.asmp_horizon = std::nullopt;  // minimal certified, chosen by the Planner
        ro.planner.eps_attitude = 1e6;      // one ASMP, no re-planning
        ro.loop.dt = 1e-3;
        ro.loop.duration = h.T + 1.0;
        ro.loop.metrics_end = h.T;          // the ASMP phase only
        ro.loop.excess_threshold = 0.0;
        const ScenarioRunReport r = simulate_run(paper_airframe(), fault_state(q, phi0, 0, 3), ro);
        INFO(to_string(law) << " (" << to_string(preset) << ") phi0 = " << phi0_deg << " deg, T = " << h.T);
        CHECK(r.initial_asmp_certified);
        CHECK(r.initial_asmp_horizon_s == Approx(h.T).margin(1e-12));
        CHECK_FALSE(r.loop.crash_time_s);
        if (law == VirtualControl::kSMC && preset == GainPreset::kPaper) {
          // The paper's SMC switches K sign(s): u_p jumps by I_x K = 4.856e-3 * 10 N m, i.e. F2 =
          // u_p / l by I_x K / l = 0.4856 N around the tracked value (hand derivation from
          // Table A.6 and eq. (5)); near F2 ~ 0 this is the whole excess. Proposition 2 assumes
          // exact tracking, which the discontinuous law does not give.
          CHECK(r.loop.sat_excess_max_N > 0.1);
          CHECK(r.loop.sat_excess_max_N <= q.Ix * 10.0 / q.l + 1e-3);
        } else {
          CHECK(r.loop.sat_excess_max_N == 0.0);
          CHECK(r.loop.sat_time_s == 0.0);
        }
        // Tracking error stays small (well below 1 deg) along the certified ASMP.
        CHECK(r.loop.max_attitude_error_rad < 1.0 * kDeg);
      }
    }
  }
  // Counter-check that the excess measure can fail: an uncertified 0.3 s horizon from
  // phi0 = 10 deg needs more than the rotors give (asmp_inverse_dynamics: excess > 1 N).
  const double phi0 = 10 * kDeg;
  const InverseDynamicsCheck id = asmp_inverse_dynamics(q, make_asmp(0, 0.3, RollInitial{phi0, 0, 0}, 40 * kDeg), 0.0);
  REQUIRE_FALSE(id.within_limits);
  ScenarioRunOptions ro;
  ro.controller = controller_options(VirtualControl::kPD, GainPreset::kPaper);
  ro.reference = ReferenceSource::kPlanner;
  ro.planner.phi_pe = 40 * kDeg;
  ro.planner.asmp_horizon = 0.3;
  ro.planner.eps_attitude = 1e6;
  ro.loop.duration = 1.3;
  ro.loop.metrics_end = 0.3;
  ro.loop.excess_threshold = 0.0;
  const ScenarioRunReport r = simulate_run(paper_airframe(), fault_state(q, phi0, 0, 3), ro);
  CHECK_FALSE(r.initial_asmp_certified);
  CHECK(r.loop.sat_excess_max_N > 0.5 * id.max_excess);
}

// ------------------------------------------------------------------------- scenario II / III

TEST_CASE("Scenario II starts at the end of the healthy pre-failure flight, II-rest at rest", "[scenario][II]") {
  // A10: the failed runs of scenario II start where the healthy flight toward (10, 0) is at the
  // failure (5 s); t = 0 of the failed run is the failure. The first sample of every failed run
  // (recorded by the Recorder hook) is that state; II-rest starts at [start] (level, at rest).
  const Airframe& a = paper_airframe();
  ScenarioSpec o = shipped("II");
  o.loop.duration = 0.01;
  REQUIRE(o.waypoint.pre_failure);
  const HealthyFlightReport h = fly_healthy(a, o.x0, *o.waypoint.pre_failure);
  REQUIRE(h);
  std::vector<std::unique_ptr<Recorder>> recs;
  ScenarioHooks hooks;
  hooks.recorders = [&](VirtualControl, bool) {
    recs.push_back(std::make_unique<Recorder>(4, 16, "N"));
    return recs.back().get();
  };
  o.controllers = {VirtualControl::kPD};
  const WaypointReport r = run_waypoint_scenario(a, o, hooks);
  REQUIRE(r.pre_failure);
  CHECK(r.pre_failure->final_state == h.final_state);
  REQUIRE(recs.size() == 2);  // planner and stand-alone
  for (const auto& rec : recs) {
    REQUIRE(rec->size() > 0);
    // Recorder samples are taken after each step: compare the first step's start via the
    // distance travelled in one step (v dt, hand bound with v < 4.5 m/s, A10 figure ~2.3).
    const Sample& s0 = rec->samples().front();
    CHECK(s0.t == Approx(o.loop.dt));
    CHECK(std::abs(s0.x(kX) - h.final_state(kX)) < 4.5 * o.loop.dt + 1e-9);
    CHECK(std::abs(s0.x(kTheta) - h.final_state(kTheta)) < 0.01);
  }
  // The pitch at the failure is about 10 deg (A10).
  CHECK(h.final_state(kTheta) == Approx(10 * kDeg).margin(0.5 * kDeg));
  const ScenarioSpec rest = shipped("II-rest");
  CHECK_FALSE(rest.waypoint.pre_failure);
  const FaultStart f = fault_start(a, rest);
  CHECK(f.x0 == rest.x0);
  CHECK_FALSE(f.pre_failure);
}

TEST_CASE("Scenario I metrics: tracking RMSE and RMSE to phi_PE differ by the planned transition", "[scenario][I]") {
  // A planner run from phi0 = 20 deg (at rest) to phi_PE = 40 deg with the shipped fixed 1 s ASMP
  // horizon, window [0, 1] s = the ASMP. The reference is the rest-to-rest quintic (eq. (25)-(27)
  // with zero initial rate and acceleration) phi_ref = phi_PE + (phi0 - phi_PE)(1 - s(tau)),
  // s = 10 tau^3 - 15 tau^4 + 6 tau^5. Hand integral: int_0^1 (1 - s)^2 = int_0^1 s^2 =
  // 100/7 - 300/8 + 345/9 - 180/10 + 36/11 = 0.391775, so RMS(phi_PE - phi_ref) = 20 deg *
  // sqrt(0.391775) = 12.518 deg. The two error vectors differ by (phi_PE - phi_ref, 0), so
  // (Minkowski) |RMSE_to_target - 12.518 deg| <= RMSE_tracking (+ 0.05 deg for the 1001-sample
  // mean against the integral). The planner tracks well (zero initial error): tracking RMSE << 12.5.
  const Airframe& a = paper_airframe();
  const ScenarioSpec spec = shipped("I");
  REQUIRE(spec.planner.asmp_horizon == std::optional<double>(1.0));
  ScenarioRunOptions ro;
  ro.controller = controller_options(VirtualControl::kPD, spec.gains);
  ro.loop = spec.loop;
  ro.loop.duration = 1.0;
  ro.loop.metrics_start = 0.0;
  ro.loop.metrics_end = 1.0;
  ro.reference = ReferenceSource::kPlanner;
  ro.planner = planner_options(spec, 40 * kDeg);
  const State x0 = fault_state(paper_model(), 20 * kDeg, 0.0, 3.0);
  const ScenarioRunReport r = simulate_run(a, x0, ro);
  const double tracking = r.loop.rmse_attitude_rad / kDeg, target = r.rmse_target_rad / kDeg;
  WARN("window [0, 1] s: tracking RMSE " << tracking << " deg, RMSE to phi_PE " << target << " deg");
  const double expected = 20.0 * std::sqrt(100.0 / 7 - 300.0 / 8 + 345.0 / 9 - 180.0 / 10 + 36.0 / 11);
  CHECK(expected == Approx(12.518).margin(1e-3));
  CHECK(tracking < 2.0);
  CHECK(std::abs(target - expected) <= tracking + 0.05);
  CHECK(target > 5 * tracking);
  // Stand-alone hover: the target is the reference (level), so the two coincide exactly.
  ro.reference = ReferenceSource::kStandaloneHover;
  const ScenarioRunReport s = simulate_run(a, x0, ro);
  CHECK(s.rmse_target_rad == Approx(s.loop.rmse_attitude_rad).epsilon(1e-12));
}

TEST_CASE("Scenario II: the planner brings the vehicle into the safe zone (PD, SMC, BSC)", "[scenario][II]") {
  // Propositions 3-4 + Algorithm 1 (re-planning at every PSMP period): the PSMP legs end
  // inside the safe zone (paper Figs. 20-21: every FTC with the planner reaches (25, -10)).
  // Start at the end of the healthy pre-failure flight (docs/authors-code.md A10, shipped II),
  // goal (25, -10), safe zone radius 2 m (A11).
  ScenarioSpec o = shipped("II");
  o.loop.duration = 90.0;
  o.waypoint.stop_after_arrival = 10.0;  // stays inside for 10 s after arrival
  const WaypointReport r = run_waypoint_scenario(paper_airframe(), o);
  REQUIRE(r.controllers.size() == 3);
  for (const WaypointController& c : r.controllers) {
    INFO(to_string(c.law));
    const WaypointSide& p = c.planner;
    CHECK_FALSE(p.figures.crash_time_s);
    REQUIRE(p.arrival_time_s);
    CHECK(*p.arrival_time_s < o.loop.duration);
    CHECK(p.final_distance_m <= o.planner.safe_zone_radius);
    CHECK(p.inside_at_end);
    CHECK(p.t_end_s == Approx(*p.arrival_time_s + 10.0).margin(2 * o.loop.dt));
    // Straight-line lower bound on the travel time: 26.9 m at the fastest PSMP mean speed; the
    // arrival cannot be earlier than the ASMP + hold (>= 1 s) plus a positive flight time.
    CHECK(*p.arrival_time_s > 2.0);
    WARN(to_string(c.law) << " + planner: arrival " << *p.arrival_time_s << " s, final distance "
                          << p.final_distance_m << " m, replans " << p.replans << ", sat excess "
                          << p.figures.sat_excess_max_N << " N");
    // Stand-alone FTC with the proportional law (authors' code): the paper (Sec. 5.2, Fig. 20)
    // reports that it never reaches the safe zone.
    REQUIRE(c.standalone);
    CHECK_FALSE(c.standalone->inside_at_end);
    CHECK_FALSE(c.standalone->arrival_time_s);
  }
}

TEST_CASE("Scenario III: the planner reaches the safe zone without touching an obstacle", "[scenario][III]") {
  // docs/authors-code.md A13, A14 (scenario III): the authors' waypoints and obstacles; paper
  // Table 4: 0 % collisions with the proposed planner. Checked: bookkeeping (clearance >= 0, a
  // collision iff some sample lies within the inflation, i.e. min clearance <= inflation),
  // arrival in the safe zone around (40, 44), and no collision with the 0.2 m inflation (vehicle
  // arm l = 0.1 m, Table 1, plus margin) for every FTC.
  ScenarioSpec o = shipped("III");
  REQUIRE(o.waypoint.field.inflation == 0.2);
  o.waypoint.run_standalone = false;
  o.waypoint.stop_after_arrival = 2.0;
  const WaypointReport r = run_waypoint_scenario(paper_airframe(), o);
  REQUIRE(r.controllers.size() == 3);
  for (const WaypointController& c : r.controllers) {
    const WaypointSide& p = c.planner;
    INFO(to_string(c.law) << ": collided " << p.collided << " (obstacle " << p.collision_obstacle
                          << "), min clearance " << p.min_clearance_m << " m");
    CHECK_FALSE(p.figures.crash_time_s);
    REQUIRE(p.arrival_time_s);
    CHECK(p.inside_at_end);
    // min over the samples of the distance to the nearest obstacle (run.hpp): finite once a
    // sample has been checked against the obstacles (it starts at +inf).
    CHECK(std::isfinite(p.min_clearance_m));
    CHECK(p.collided == (p.min_clearance_m <= o.waypoint.field.inflation));
    CHECK_FALSE(p.collided);
    WARN("scenario III " << to_string(c.law) << " + planner: arrival " << *p.arrival_time_s
                         << " s, min clearance " << p.min_clearance_m << " m");
  }
  // The bookkeeping can report a collision: a heading tolerance of 0.35 rad (the planner's
  // earlier default) flies the route with a direction bias and touches an obstacle (PD:
  // obstacle 9 at ~73 s).
  ScenarioSpec biased = o;
  biased.controllers = {VirtualControl::kPD};
  biased.planner.heading_tolerance = 0.35;
  biased.planner.lookahead_distance = 0.0;          // aim at the waypoint itself
  biased.planner.switch_on_closest_approach = false;
  const WaypointReport rb = run_waypoint_scenario(paper_airframe(), biased);
  CHECK(rb.controllers[0].planner.collided);
}

// ------------------------------------------------------------------------- scenario I-2

TEST_CASE("route_min_clearance / route_length: hand cases", "[scenario][III]") {
  // Hand geometry: the leg (0, 0) -> (10, 0) passes 2 m below the square [4, 6] x [2, 4];
  // the leg (10, 0) -> (10, 5) ends 4 m right of it (x = 10 vs x_max = 6); a leg through it is 0.
  const std::vector<Obstacle> sq{{4, 2, 2, 2}};
  CHECK(route_min_clearance({0, 0}, {{10, 0}}, sq) == Approx(2.0).margin(1e-12));
  CHECK(route_min_clearance({10, 0}, {{10, 5}}, sq) == Approx(4.0).margin(1e-12));
  CHECK(route_min_clearance({0, 0}, {{10, 0}, {10, 5}}, sq) == Approx(2.0).margin(1e-12));
  CHECK(route_min_clearance({0, 3}, {{10, 3}}, sq) == 0.0);
  // Corner: the leg (0, 10) -> (10, 0) (x + y = 10) vs the corner (6, 4) on it -> 0; shifted to
  // x + y = 12 the distance is |6 + 4 - 12| / sqrt(2) = sqrt(2).
  CHECK(route_min_clearance({0, 12}, {{12, 0}}, sq) == Approx(std::sqrt(2.0)).epsilon(1e-12));
  CHECK(route_length({0, 0}, {{3, 4}, {3, 10}}) == Approx(11.0).epsilon(1e-15));  // 5 + 6
}

TEST_CASE("Scenario III with RRT* waypoints (seed 1, planning inflation 2 m): PD reaches the safe zone",
          "[scenario][III][rrtstar]") {
  // The paper's Scenario III plans the waypoints with RRT*; here OMPL RRT* (pathplan) on the
  // obstacles of docs/authors-code.md A13 grown by the planning inflation of
  // data/scenarios/III.toml [rrt_star] (derivation there), then the closed loop as with the authors' waypoints. Checked: the planned
  // route keeps the planning inflation from every raw obstacle (exact Euclidean clearance of the
  // polyline >= L_inf clearance >= inflation, rrt_star.hpp guarantee), a moderate waypoint count,
  // and for PD: arrival in the safe zone, no crash, no collision with the 0.2 m vehicle
  // inflation (paper Table 4: 0 % collisions).
  ScenarioSpec o = shipped("III");
  REQUIRE(o.waypoint.rrt_star);
  REQUIRE(o.waypoint.rrt_star->seed == 1);
  const double planning_inflation = o.waypoint.rrt_star->inflation;
  REQUIRE(planning_inflation == 2.0);
  o.waypoint.plan_route = true;
  o.controllers = {VirtualControl::kPD};
  o.waypoint.run_standalone = false;
  o.waypoint.stop_after_arrival = 2.0;
  const ScenarioReport rep = run_scenario(o, paper_airframe());
  REQUIRE(rep.route);
  REQUIRE(rep.route->rrt);
  const PathReport& path = *rep.route->rrt;
  INFO(path.message);
  REQUIRE(path.status == PathStatus::kSolved);
  const std::vector<Waypoint> route = route_of(rep.spec);  // the flown route: the planned one
  REQUIRE(route.size() == path.waypoints.size() - 1);
  REQUIRE(route.size() >= 2);
  CHECK(route.size() <= 12);
  CHECK(route.back().x == 40.0);  // the exact goal (docs/authors-code.md A11)
  CHECK(route.back().y == 44.0);
  const Waypoint start{o.x0(kX), o.x0(kY)};
  CHECK(route_min_clearance(start, route, o.waypoint.field.obstacles) >= planning_inflation - 1e-9);
  CHECK(route_length(start, route) == Approx(path.length_m).epsilon(1e-12));
  CHECK(rep.route->length_m == route_length(start, route));
  REQUIRE(rep.waypoint);
  const WaypointSide& p = rep.waypoint->controllers.at(0).planner;
  INFO("collided " << p.collided << " (obstacle " << p.collision_obstacle << "), min clearance " << p.min_clearance_m);
  CHECK_FALSE(p.figures.crash_time_s);
  REQUIRE(p.arrival_time_s);
  CHECK(p.inside_at_end);
  CHECK_FALSE(p.collided);
  CHECK(p.min_clearance_m > o.waypoint.field.inflation);
  WARN("scenario III RRT* (" << route.size() << " waypoints, " << path.length_m << " m, "
                             << path.planning_time_ms << " ms) + PD planner: arrival " << *p.arrival_time_s
                             << " s, min clearance " << p.min_clearance_m << " m");
}

TEST_CASE("Scenario I-2 grid (10 deg step): planner lowers the maximum attitude error", "[scenario][I-2]") {
  ScenarioSpec o = shipped("I-2");
  o.grid.step = 10 * kDeg;  // 9 x 9 cells of the authors' -40:1:40 grid
  o.gains = GainPreset::kCode;  // the authors' SMC surface/switch (upstream data were made with it)
  const GridReport g = run_grid(paper_airframe(), o);
  REQUIRE(g.n == 9);
  REQUIRE(g.controllers.size() == 3);
  for (const GridController& c : g.controllers) {
    INFO(to_string(c.law));
    REQUIRE(c.cells.size() == 81);
    // Figs. 14/16 and the authors' 81 x 81 means (docs/authors-code.md A19): with the planner
    // the mean max attitude error roughly halves (PD 43.1 -> 20.8 deg, SMC 41.6 -> 20.5,
    // BSC 41.3 -> 20.3).
    CHECK(c.planner_best.att_err_max_deg < c.standalone.att_err_max_deg);
    // Stand-alone: the error includes t = 0, so every cell is >= |phi0| + |theta0|
    // (upstream_grid.json metric definition, data/reference/README.md).
    for (const GridCell& cell : c.cells) {
      CHECK(cell.standalone.max_attitude_error_rad >= std::abs(cell.phi0) + std::abs(cell.theta0) - 1e-12);
      // Planner reference starts at phi0, so its initial error is |theta0| only.
      CHECK(cell.planner_best.max_attitude_error_rad >= std::abs(cell.theta0) - 1e-12);
    }
    WARN(to_string(c.law) << ": stand-alone " << c.standalone.att_err_max_deg << " deg -> planner "
                          << c.planner_best.att_err_max_deg << " deg (authors' 81x81: see above)");
  }
  // Comparison with the authors' data at the same 81 cells. The file ships with the repository
  // (data/reference/upstream_grid.json): a missing or unreadable file fails the test.
  const UpstreamComparison up = compare_with_upstream(g, o.loop.duration, upstream_path());
  INFO(upstream_path() << ": " << to_string(up.status) << ", " << up.message);
  REQUIRE(up.status == UpstreamStatus::kOk);
  CHECK(up.cells == 81);
  for (const UpstreamControllerComparison& c : up.controllers) {
    WARN(to_string(c.law) << " theirs | ours: stand-alone " << c.standalone.theirs.att_err_max_deg << " | "
                          << c.standalone.ours.att_err_max_deg << " deg, planner " << c.planner_best.theirs.att_err_max_deg
                          << " | " << c.planner_best.ours.att_err_max_deg << " deg");
    if (c.law == VirtualControl::kPD || c.law == VirtualControl::kSMC) {
      // PD and SMC (code variant) are fully specified by Table 2 + docs/authors-code.md A2-A7,
      // so an independent implementation of the same plant and law must agree with the
      // authors' Simulink output (upstream_grid.json) up to integrator/sampling details:
      // within 1 deg in the means and 0.05 N in the mean saturation excess.
      CHECK(c.standalone.ours.att_err_max_deg == Approx(c.standalone.theirs.att_err_max_deg).margin(1.0));
      CHECK(c.planner_best.ours.att_err_max_deg == Approx(c.planner_best.theirs.att_err_max_deg).margin(1.0));
      CHECK(c.standalone.ours.sat_excess_max_N == Approx(c.standalone.theirs.sat_excess_max_N).margin(0.05));
    }
  }
}

TEST_CASE("Scenario I-2 --setup authors: saturated time of the cell whose history the authors stored",
          "[scenario][I-2][setup]") {
  // The stand-alone cell phi0 = theta0 = 40 deg (the last cell of the authors' grids, whose time
  // series their result files keep). Expected values: data/reference/upstream_grid.json
  // "checks" / "last_cell_sat_time_vs_excess_threshold" (read out of the authors' data_*_0.mat,
  // data/reference/README.md): saturated time (s) with an excess above 1e-6 N / 1e-3 N:
  // PD 0.44 / 0.44, SMC 2.11 / 1.21, BSC 0.46 / 0.46. Above these thresholds the round-off at the
  // 0 N bound (the authors' any-excess count: SMC 4.66 s, BSC 3.21 s) no longer counts, so an
  // independent implementation of the same plant and laws (A2-A8) must agree up to the
  // integrator: within 0.05 s = 5 samples of 10 ms (docs/results.md, "Scenario I-2").
  struct Expected {
    VirtualControl law;
    double above_1e6, above_1e3;
  };
  const Expected expected[] = {{VirtualControl::kPD, 0.44, 0.44}, {VirtualControl::kSMC, 2.11, 1.21},
                               {VirtualControl::kBSC, 0.46, 0.46}};
  for (double threshold : {1e-6, 1e-3}) {
    ScenarioSpec o = shipped("I-2");
    apply_setup(SetupPreset::kAuthors, o);
    REQUIRE(o.loop.excess_threshold == 0.0);  // the authors' count (A3)
    o.loop.excess_threshold = threshold;
    o.grid.lo = o.grid.hi = 40 * kDeg;  // one cell
    o.grid.phi_pe = {40 * kDeg};
    const GridReport g = run_grid(paper_airframe(), o);
    REQUIRE(g.controllers.size() == 3);
    for (const GridController& c : g.controllers) {
      REQUIRE(c.cells.size() == 1);
      for (const Expected& e : expected)
        if (e.law == c.law) {
          INFO(to_string(c.law) << " above " << threshold << " N");
          CHECK(c.cells[0].standalone.sat_time_s == Approx(threshold < 1e-4 ? e.above_1e6 : e.above_1e3).margin(0.05));
        }
    }
  }
}

TEST_CASE("Scenario I-2: results do not depend on the thread count, a missing upstream file is a status",
          "[scenario][I-2]") {
  ScenarioSpec o = shipped("I-2");
  o.grid.lo = -20 * kDeg;
  o.grid.hi = 20 * kDeg;
  o.grid.step = 20 * kDeg;
  o.loop.duration = 3.0;
  o.controllers = {VirtualControl::kBSC};
  o.grid.phi_pe = {20 * kDeg, 40 * kDeg};
  const GridReport a = run_grid(paper_airframe(), o, threads(1));
  const GridReport b = run_grid(paper_airframe(), o, threads(2));
  REQUIRE(a.controllers[0].cells.size() == 9);
  for (size_t i = 0; i < 9; ++i) {
    CHECK(same(a.controllers[0].cells[i].standalone, b.controllers[0].cells[i].standalone));
    CHECK(same(a.controllers[0].cells[i].planner_best, b.controllers[0].cells[i].planner_best));
  }
  // Best-of rule (FTMP_Simulation_Results.m): the best att_err is the min over the candidates.
  for (const GridCell& c : a.controllers[0].cells)
    CHECK(c.planner_best.max_attitude_error_rad ==
          std::fmin(c.planner[0].max_attitude_error_rad, c.planner[1].max_attitude_error_rad));
  const UpstreamComparison up = compare_with_upstream(a, o.loop.duration, "/nonexistent/upstream_grid.json");
  CHECK(up.status == UpstreamStatus::kFileMissing);
  CHECK_THAT(up.message, Catch::Contains("/nonexistent/upstream_grid.json"));
}

TEST_CASE("Early stops (arrival + T, first collision) equal a run of the shorter duration", "[scenario][run]") {
  // Independent computation: the same run with loop.duration = the stop time. The loop is
  // causal, so both must agree bit for bit up to their common last sample.
  const QuadFaultModel q = paper_model();
  ScenarioRunOptions ro;
  ro.reference = ReferenceSource::kPlanner;
  ro.planner.num_waypoints = 1;
  ro.planner.waypoints[0] = {6.0, 0.0};
  ro.planner.asmp_horizon = std::nullopt;
  ro.loop.dt = 2e-3;
  ro.loop.duration = 60.0;
  ro.stop.after_arrival = 1.5;
  const State x0 = fault_state(q, 0, 0, 3);
  const ScenarioRunReport a = simulate_run(paper_airframe(), x0, ro);
  REQUIRE(a.arrival_time_s);
  CHECK(a.loop.stopped_early);
  CHECK(a.loop.t_end_s == Approx(*a.arrival_time_s + 1.5).margin(0.5 * ro.loop.dt));
  ScenarioRunOptions rs = ro;
  rs.stop.after_arrival = std::numeric_limits<double>::infinity();
  rs.loop.duration = a.loop.t_end_s;
  const ScenarioRunReport b = simulate_run(paper_airframe(), x0, rs);
  CHECK_FALSE(b.loop.stopped_early);
  CHECK(b.loop.steps == a.loop.steps);
  CHECK(b.loop.final_state == a.loop.final_state);
  CHECK(b.loop.rmse_attitude_rad == a.loop.rmse_attitude_rad);
  CHECK(b.arrival_time_s == a.arrival_time_s);
  CHECK(b.final_distance_m == a.final_distance_m);
  CHECK(b.planner_replans == a.planner_replans);
  // Collision stop: an obstacle across the route (x in [3, 4]) is hit on the way.
  ScenarioRunOptions rc = rs;
  rc.loop.duration = 60.0;
  rc.field.obstacles = {{3.0, -5.0, 1.0, 10.0}};
  rc.stop.on_collision = true;
  const ScenarioRunReport c = simulate_run(paper_airframe(), x0, rc);
  REQUIRE(c.collided);
  REQUIRE(c.collision_time_s);
  CHECK(c.loop.stopped_early);
  CHECK(c.loop.t_end_s == *c.collision_time_s);
  rc.stop.on_collision = false;
  rc.loop.duration = *c.collision_time_s;
  const ScenarioRunReport d = simulate_run(paper_airframe(), x0, rc);
  CHECK(d.loop.steps == c.loop.steps);
  CHECK(d.loop.final_state == c.loop.final_state);
  CHECK(d.collision_time_s == c.collision_time_s);
  CHECK(d.min_clearance_m == c.min_clearance_m);
  ro.stop.after_arrival = -1;
  CHECK_THROWS_WITH(simulate_run(paper_airframe(), x0, ro), Catch::Contains("stop.after_arrival"));
}

// ------------------------------------------------------------------------- reference governor

TEST_CASE("governor comparison: short scenario III, deterministic for a fixed noise seed", "[scenario][governor]") {
  ScenarioSpec o = shipped("III");
  REQUIRE(o.governor_comparison);
  o.governor_comparison->runs = 2;
  o.governor_comparison->governor.variant = GovernorVariant::kOneStep;  // the authors' governor
  o.loop.duration = 20.0;  // short: timing / completion only, not Table 4's figures
  const GovernorComparisonReport a = run_governor_comparison(paper_airframe(), o);
  for (const ComparisonSide* s : {&a.planner, &a.governor}) {
    CHECK(s->runs == 2);
    CHECK(std::isfinite(s->rmse_attitude_deg.mean));
    CHECK(s->rmse_attitude_deg.mean > 0);
    CHECK(std::isfinite(s->compute_mean_s));
    CHECK(s->compute_calls > 0);
    CHECK(s->compute_worst_s >= s->compute_mean_s);
    CHECK(std::isfinite(s->collision_rate_percent));
  }
  // 20 s at 5 ms: the planner is called at every sample (4001), the governor every 10 ms (2001).
  CHECK(a.planner.per_run.size() == 2);
  CHECK(a.planner.timed_runs == 2);
  CHECK(a.governor.compute_calls == 2 * 2001);
  CHECK(a.governor.governor_failed_solves == 0);
  // Determinism: the same seed gives the same trajectories (timings differ, they are measured).
  const GovernorComparisonReport b = run_governor_comparison(paper_airframe(), o);
  for (int side = 0; side < 2; ++side) {
    const ComparisonSide& x = side ? a.governor : a.planner;
    const ComparisonSide& y = side ? b.governor : b.planner;
    for (size_t k = 0; k < 2; ++k) {
      CHECK(same(x.per_run[k].side.figures, y.per_run[k].side.figures));
      CHECK(x.per_run[k].side.final_distance_m == y.per_run[k].side.final_distance_m);
    }
  }
  // The noise matters: a different seed changes the flown trajectory (noise enters the
  // planner's and the governor's measured position).
  o.governor_comparison->noise.seed = 99;
  const GovernorComparisonReport c = run_governor_comparison(paper_airframe(), o);
  CHECK(c.governor.per_run[0].side.final_distance_m != a.governor.per_run[0].side.final_distance_m);
}

TEST_CASE("governor comparison: the predictive governor makes progress where the one-step governor does not", "[scenario][governor]") {
  // Scenario III's route and start (level at rest, R4 lost at t = 0), no noise, 6 s. Reference:
  // the one-step governor barely moves (about 5 m in 200 s; 0 / 25 arrivals, docs/results.md).
  // The predictive one (III.toml settings) must leave the start by more than the first
  // waypoint's switching radius.
  ScenarioSpec o = shipped("III");
  REQUIRE(o.governor_comparison);
  o.governor_comparison->runs = 1;
  o.governor_comparison->noise.sd = 0.0;
  o.loop.duration = 6.0;
  double travelled[2] = {0, 0};
  for (int v = 0; v < 2; ++v) {
    o.governor_comparison->governor.variant = v == 0 ? GovernorVariant::kOneStep : GovernorVariant::kPredictive;
    const GovernorComparisonReport r = run_governor_comparison(paper_airframe(), o);
    REQUIRE(r.governor.per_run.size() == 1);
    CHECK(r.governor.crashes == 0);
    CHECK(r.governor.governor_failed_solves == 0);
    // Distance from the start (0, 0) = goal distance at the start minus at the end, bounded below
    // by the triangle inequality: |goal - start| - final distance <= distance travelled.
    travelled[v] = std::hypot(40.0, 44.0) - r.governor.per_run[0].side.final_distance_m;
  }
  CHECK(travelled[1] > 1.5);
  CHECK(travelled[1] > travelled[0] + 1.0);
}
