// Early end of a run once it holds its periodic equilibrium (scenario/run.hpp
// PeHoldStop, scenario/envelope.hpp EnvelopeEarlyEnd, docs/envelope.md "Early end").
//
// The claim under test is that ending a settled run early changes no verdict. The reference is
// the same sweep flown for the full duration (EnvelopeEarlyEnd::enabled = false): every cell's
// class and certified flag must be identical, on
//   * grid A: Nam's quadrotor (data/airframes/quadrotor_paper.toml, Table 1), rotor R4 lost,
//     phi0, theta0 in [-40, 40] deg at 10 deg (81 cells), PD, SMC and BSC, the EnvelopeOptions
//     defaults (the paper's set-up: phi_PE 40 deg, Table 2 / A.6 gains with the sign() SMC that
//     chatters around the PE, unclipped allocation), 15 s at 10 ms;
//   * grid B: the same vehicle at 20 deg (25 cells) with parameter uncertainty, mass +-10 %,
//     inertia +-10 %, F_max +-5 %, 3 draws per cell, seed 1 (envelope_draw), phi_PE 40 deg;
//   * grid C: grid A's cells with the limit-aware allocation and the authors' tanh SMC (--setup
//     ftmr's laws) at phi_PE 56.72 deg (the Remark 4 optimum, docs/envelope.md).
// The figures of an early-ended run are those of a run of duration t_end_s (the ClosedLoopHooks::
// stop contract, control/closed_loop.hpp), checked bit for bit on one run.
#include <catch2/catch.hpp>
#include "paper_vehicle.hpp"
#include <cmath>
#include <string>

#include "ftmr/scenario/envelope.hpp"
#include "ftmr/scenario/run.hpp"
#include "ftmr/scenario/scenario_file.hpp"
#include "ftmr/scenario/scenarios.hpp"

using namespace ftmr;

namespace {

constexpr double kDeg = kScenarioDeg;
using ftmr::test::paper_airframe;
using ftmr::test::paper_model;

EnvelopeOptions grid(double step_deg) {
  EnvelopeOptions o;  // defaults: phi0, theta0 in [-40, 40] deg, PD/SMC/BSC, phi_PE 40 deg, 15 s at 10 ms
  o.step = step_deg * kDeg;
  return o;
}

/// Every (cell, controller) of `early` has the class and certified flag of `full`; the early
/// runs' figures are those of a prefix of the full run. Returns the runs that ended early.
long require_same_classes(const EnvelopeReport& full, const EnvelopeReport& early) {
  REQUIRE(full.cases.size() == early.cases.size());
  long ended = 0, runs = 0;
  for (size_t i = 0; i < full.cases.size(); ++i) {
    const EnvelopeCase &f = full.cases[i], &e = early.cases[i];
    REQUIRE(f.index == e.index);
    for (size_t c = 0; c < full.options.controllers.size(); ++c) {
      const EnvelopeVerdict vf = envelope_verdict(f, c), ve = envelope_verdict(e, c);
      INFO("case " << f.index << " (phi0 " << full.phi0[static_cast<size_t>(f.index / full.n_theta)] / kDeg
                   << " deg, theta0 " << full.theta0[static_cast<size_t>(f.index % full.n_theta)] / kDeg
                   << " deg), " << to_string(full.options.controllers[c]));
      CHECK(to_string(ve.klass) == std::string(to_string(vf.klass)));
      CHECK(ve.certified == vf.certified);
      CHECK(ve.simulated_recovered == vf.simulated_recovered);
      for (size_t p = 0; p < f.runs[c].size(); ++p) {
        const EnvelopeRun &rf = f.runs[c][p], &re = e.runs[c][p];
        ++runs;
        CHECK_FALSE(rf.ended_early);
        CHECK(re.recovered == rf.recovered);
        if (!re.ended_early) {
          // Not ended early: the very same run.
          CHECK(re.t_end_s == rf.t_end_s);
          CHECK(re.max_attitude_error_rad == rf.max_attitude_error_rad);
          CHECK(re.sat_time_s == rf.sat_time_s);
          continue;
        }
        ++ended;
        // Ended early: recovered, before the full run's end, its figures those of a prefix.
        CHECK(re.recovered);
        CHECK(re.t_end_s < rf.t_end_s);
        CHECK(re.final_pe_error_rad <= full.options.early_end.attitude_fraction * full.options.pe_tolerance);
        CHECK(re.max_attitude_error_rad <= rf.max_attitude_error_rad);
        CHECK(re.sat_time_s <= rf.sat_time_s + 1e-12);
        CHECK(re.sat_excess_max_N <= rf.sat_excess_max_N);
      }
    }
  }
  CHECK(ended > 0);  // the comparison is about runs that did end early
  WARN(ended << " of " << runs << " runs ended early");
  return ended;
}

EnvelopeReport full_duration(EnvelopeOptions o) {
  o.early_end.enabled = false;
  EnvelopeHooks h;
  h.threads = 2;
  return run_envelope(paper_airframe(), o, h);
}

EnvelopeReport with_early_end(EnvelopeOptions o) {
  REQUIRE(o.early_end.enabled);  // the default
  EnvelopeHooks h;
  h.threads = 2;
  return run_envelope(paper_airframe(), o, h);
}

}  // namespace

TEST_CASE("early end: grid A (10 deg, paper set-up, three laws) classifies as the full duration",
          "[scenario][envelope][early_end]") {
  const EnvelopeOptions o = grid(10);
  const EnvelopeReport full = full_duration(o), early = with_early_end(o);
  REQUIRE(full.cases.size() == 81);
  require_same_classes(full, early);
  for (size_t c = 0; c < full.summaries.size(); ++c) {
    CHECK(early.summaries[c].certified_but_failed == full.summaries[c].certified_but_failed);
    CHECK(early.summaries[c].certified_but_failed_cases == full.summaries[c].certified_but_failed_cases);
  }
  CHECK(early.status == full.status);
}

TEST_CASE("early end: grid B (20 deg, uncertainty 10/10/5 %, 3 draws, seed 1) classifies as the full duration",
          "[scenario][envelope][early_end]") {
  EnvelopeOptions o = grid(20);
  o.uncertainty.mass = 0.1;
  o.uncertainty.inertia = 0.1;
  o.uncertainty.thrust = 0.05;
  o.uncertainty.draws = 3;
  o.uncertainty.seed = 1;
  const EnvelopeReport full = full_duration(o), early = with_early_end(o);
  REQUIRE(full.cases.size() == 25);
  require_same_classes(full, early);
}

TEST_CASE("early end: grid C (10 deg, limit-aware allocation, tanh SMC, phi_PE 56.72 deg) classifies as the full "
          "duration",
          "[scenario][envelope][early_end]") {
  EnvelopeOptions o = grid(10);
  o.allocation = ThrustAllocation::kLimitAware;
  o.gains = GainPreset::kCode;
  o.phi_pe = {56.72 * kDeg};  // docs/envelope.md "vehicle-derived values": the Remark 4 optimum, rounded
  const EnvelopeReport full = full_duration(o), early = with_early_end(o);
  require_same_classes(full, early);
}

TEST_CASE("early end: an early-ended run has exactly the figures of a run of duration t_end",
          "[scenario][envelope][early_end]") {
  // One planner run from (phi0, theta0) = (10, 10) deg, PD, phi_PE 40 deg (grid A's set-up).
  const QuadFaultModel model = paper_model();
  const State x0 = fault_state(model, 10 * kDeg, 10 * kDeg, 3.0);
  ScenarioRunOptions ro;
  ro.controller = controller_options(VirtualControl::kPD, GainPreset::kPaper);
  ro.reference = ReferenceSource::kPlanner;
  ro.planner.phi_pe = 40 * kDeg;
  ro.planner.num_waypoints = 0;
  ro.loop.dt = 0.01;
  ro.loop.duration = 15.0;
  ro.stop.pe_hold.enabled = true;
  const ScenarioRunReport e = simulate_run(paper_airframe(), x0, ro);
  REQUIRE(e.pe_hold_stop);
  REQUIRE(e.pe_hold_since_s);
  CHECK(e.loop.stopped_early);
  CHECK(e.loop.t_end_s < 15.0);
  // The hold lasted the stated periods of the PE at 40 deg (periodic_equilibrium).
  const PeriodicEquilibrium pe = periodic_equilibrium(model, 40 * kDeg);
  REQUIRE(pe);
  CHECK(e.loop.t_end_s - *e.pe_hold_since_s >= ro.stop.pe_hold.periods * pe.period - 0.5 * ro.loop.dt);
  CHECK(e.loop.t_end_s - *e.pe_hold_since_s < ro.stop.pe_hold.periods * pe.period + 0.5 * ro.loop.dt);
  // The same run with duration t_end and no early end.
  ScenarioRunOptions rd = ro;
  rd.stop.pe_hold.enabled = false;
  rd.loop.duration = e.loop.t_end_s;
  const ScenarioRunReport d = simulate_run(paper_airframe(), x0, rd);
  CHECK_FALSE(d.pe_hold_stop);
  CHECK(d.loop.steps == e.loop.steps);
  CHECK(d.loop.t_end_s == e.loop.t_end_s);
  CHECK(d.loop.max_attitude_error_rad == e.loop.max_attitude_error_rad);
  CHECK(d.loop.rmse_attitude_rad == e.loop.rmse_attitude_rad);
  CHECK(d.loop.sat_time_s == e.loop.sat_time_s);
  CHECK(d.loop.sat_excess_max_N == e.loop.sat_excess_max_N);
  CHECK(d.alt_err_signed_m == e.alt_err_signed_m);
  CHECK(d.loop.final_state == e.loop.final_state);
  // Held means: at the PE within the stated tolerances at the last sample (P frame; P = B here).
  const State& x = e.loop.final_state;
  CHECK(std::abs(x(kPhi) - 40 * kDeg) + std::abs(x(kTheta)) <= ro.stop.pe_hold.attitude_tolerance);
  CHECK(std::abs(x(kP)) + std::abs(x(kQ) - pe.q) + std::abs(x(kR) - pe.r) <=
        ro.stop.pe_hold.rate_fraction * std::abs(pe.psi_dot));
  CHECK(std::abs(x(kVz)) <= ro.stop.pe_hold.vz_tolerance);
}

TEST_CASE("early end: invalid hold settings are named", "[scenario][envelope][early_end]") {
  EnvelopeOptions o = grid(10);
  std::string why;
  o.early_end.attitude_fraction = 1.5;
  CHECK_FALSE(o.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("early_end.attitude_fraction"));
  o = grid(10);
  o.early_end.periods = -1;
  CHECK_FALSE(o.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("early_end.periods"));
  ScenarioRunOptions ro;
  ro.stop.pe_hold.vz_tolerance = 0;
  CHECK_FALSE(ro.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("stop.pe_hold.vz_tolerance"));
}

TEST_CASE("early end: scenario I-2 (20 deg grid) crashes where the full duration crashes, figures of a prefix",
          "[scenario][I-2][early_end]") {
  // data/scenarios/I-2.toml at a 20 deg step (5 x 5 cells), three laws, stand-alone + 4 phi_PE.
  ScenarioSpec o = load_scenario_file(std::string(FTMR_DATA_DIR) + "/scenarios/I-2.toml");
  o.grid.step = 20 * kDeg;
  REQUIRE(o.grid.early_end.enabled);  // the default
  ScenarioHooks h;
  h.threads = 2;
  const GridReport early = run_grid(paper_airframe(), o, h);
  o.grid.early_end.enabled = false;
  const GridReport full = run_grid(paper_airframe(), o, h);
  REQUIRE(early.controllers.size() == full.controllers.size());
  for (size_t c = 0; c < full.controllers.size(); ++c) {
    const GridController &ge = early.controllers[c], &gf = full.controllers[c];
    REQUIRE(ge.cells.size() == 25);
    CHECK(ge.standalone.n_crash == gf.standalone.n_crash);
    CHECK(ge.planner_best.n_crash == gf.planner_best.n_crash);
    for (size_t i = 0; i < gf.cells.size(); ++i) {
      const GridCell &a = ge.cells[i], &b = gf.cells[i];
      INFO(to_string(gf.law) << " cell " << i);
      CHECK(a.standalone.crash_time_s == b.standalone.crash_time_s);
      CHECK(a.standalone.max_attitude_error_rad <= b.standalone.max_attitude_error_rad);
      CHECK(a.standalone.sat_time_s <= b.standalone.sat_time_s + 1e-12);
      for (size_t p = 0; p < b.planner.size(); ++p) {
        CHECK(a.planner[p].crash_time_s == b.planner[p].crash_time_s);
        CHECK(a.planner[p].max_attitude_error_rad <= b.planner[p].max_attitude_error_rad);
        CHECK(a.planner[p].sat_excess_max_N <= b.planner[p].sat_excess_max_N);
      }
    }
  }
}
