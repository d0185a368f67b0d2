// Tests of the predictive reference governor (baselines/predictive_governor.hpp). Every expected
// value names its source. Airframe: data/airframes/quadrotor_paper.toml (Table 1), rotor R4 lost.
#include <catch2/catch.hpp>
#include "paper_vehicle.hpp"
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ftmr/baselines/predictive_governor.hpp"
#include "ftmr/baselines/reference_governor.hpp"
#include "ftmr/control/closed_loop.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/core/validation.hpp"

using namespace ftmr;

namespace {

using ftmr::test::paper_airframe;

QuadFaultModel paper_model() {
  QuadFaultModel m = ftmr::test::paper_model();
  REQUIRE(m.yaw_offset == 0.0);  // P = B for this airframe and rotor: states compare directly
  return m;
}

/// A spinning, tilted fault state (paper frame), yaw rate near the PE value 4.9 rad/s
/// (docs/authors-code.md A18), drifting at 0.5 m/s in x.
State spinning_state() {
  State x = State::Zero();
  x(kZ) = 3.0;
  x(kVx) = 0.5;
  x(kPhi) = 0.5;
  x(kTheta) = 0.03;
  x(kPsi) = 0.4;
  x(kR) = 4.9;
  return x;
}

}  // namespace

TEST_CASE("predictive governor: its model is the simulated closed loop over the horizon", "[baselines][predictive]") {
  // Independent computation: run_closed_loop (Simulator with the airframe's effectiveness matrix
  // and command clipping, control/closed_loop.hpp) with a reference written here from the filter
  // equation of scenario/run.hpp and the block sequence held per period, at the same step.
  PredictiveGovernorOptions o;
  o.period = 0.05;
  o.model_step = 0.005;
  o.horizon_steps = 6;
  o.blocks = 3;  // blocks of 2 periods: 0.1 s each
  const NdiFtcOptions ctl;  // PD, Table 2
  const double wn = 20.0;
  PredictiveGovernor g(paper_model(), ctl, wn, o, {{10.0, 0.0}}, 1.5);
  const State x0 = spinning_state();
  const RollFilterState f0{0.45, 0.2};
  const double c[3] = {0.6, 0.1, 0.4};  // rad
  const GovernorPrediction p = g.predict(x0, f0, 3.0, {10.0, 0.0}, c);
  REQUIRE_FALSE(p.crashed);

  double phi_f = f0.phi, phi_f_dot = f0.phi_dot;
  const ReferenceFn ref = [&](double t, const State&) {
    const int block = std::min(2, static_cast<int>(std::floor(t / 0.1 + 1e-9)));
    const double h = 0.005;
    double acc = wn * wn * (c[block] - phi_f) - 2 * wn * phi_f_dot;
    phi_f_dot += h * acc;
    phi_f += h * phi_f_dot;
    acc = wn * wn * (c[block] - phi_f) - 2 * wn * phi_f_dot;
    AttitudeReference r;
    r.phi = phi_f, r.phi_dot = phi_f_dot, r.phi_ddot = acc, r.z = 3.0;
    return r;
  };
  ClosedLoopOptions lo;
  lo.dt = 0.005;
  lo.duration = 0.3;  // N T_s = 6 x 0.05 s
  const ClosedLoopReport cl = run_closed_loop(paper_airframe(), ctl, x0, ref, lo);
  REQUIRE(cl.steps == 60);
  // Same RK4, same NDI law and clipping in another code path: equal to rounding.
  for (int i = 0; i < 12; ++i) CHECK(p.final_state(i) == Approx(cl.final_state(i)).margin(1e-9));
  // The state moved (the comparison is not of two copies of x0).
  CHECK(std::abs(p.final_state(kPsi) - x0(kPsi)) > 1.0);
  // J's terminal term: the distance to the waypoint at the end, recomputed here.
  CHECK(p.terminal_distance_m == Approx(std::hypot(cl.final_state(kX) - 10.0, cl.final_state(kY))).epsilon(1e-9));
}

TEST_CASE("predictive governor: the optimum is no worse than constant or one-step-like sequences", "[baselines][predictive]") {
  // Hand-set case: spinning state, waypoint 8 m away. Candidates: the one-step governor's own
  // command from this state (reference_governor.hpp, ReferenceGovernor::step) held over the
  // horizon; every constant sequence on a 5-point grid of [roll_min, roll_max]; and the bang-bang
  // pair (0, 40 deg) alternating per block (the one-step governor's observed flipping, docs/results.md).
  // The constants at roll_min, the middle and roll_max are also the optimiser's start screen
  // (predictive_governor.hpp), so those three checks only confirm the screen; the others do not.
  PredictiveGovernorOptions o;
  o.period = 0.1;
  o.horizon_steps = 8;
  o.blocks = 4;
  o.max_evaluations = 80;
  PredictiveGovernor g(paper_model(), NdiFtcOptions{}, 20.0, o, {{8.0, 0.0}}, 1.5);
  const State x0 = spinning_state();
  const RollFilterState f0{0.5, 0.0};
  const PredictiveGovernorOutput out = g.step(x0, f0, 3.0);
  CHECK(out.status != PredictiveGovernorStatus::kFailed);
  CHECK(out.phi_cmd >= o.roll_min);
  CHECK(out.phi_cmd <= o.roll_max);
  std::vector<std::vector<double>> cands;
  for (int i = 0; i <= 4; ++i) cands.push_back(std::vector<double>(4, o.roll_min + i * (o.roll_max - o.roll_min) / 4));
  ReferenceGovernor one_step(paper_model(), ReferenceGovernorOptions{}, {{8.0, 0.0}}, 1.5);
  const GovernorOutput os = one_step.step(x0, 3.0);
  REQUIRE(os.status == GovernorStatus::kOk);
  cands.push_back(std::vector<double>(4, os.phi_cmd));
  cands.push_back({o.roll_min, o.roll_max, o.roll_min, o.roll_max});
  cands.push_back({o.roll_max, o.roll_min, o.roll_max, o.roll_min});
  for (const auto& c : cands) {
    const GovernorPrediction p = g.predict(x0, f0, 3.0, {8.0, 0.0}, c.data());
    CHECK(out.objective <= p.objective + 1e-12);
  }
}

TEST_CASE("predictive governor: deterministic, and a bad state is a status", "[baselines][predictive]") {
  PredictiveGovernorOptions o;
  o.horizon_steps = 4;
  o.blocks = 2;
  o.max_evaluations = 20;
  auto run = [&] {
    PredictiveGovernor g(paper_model(), NdiFtcOptions{}, 20.0, o, {{5.0, 5.0}, {10.0, 0.0}}, 1.5);
    std::vector<double> cmds;
    State x = spinning_state();
    for (int k = 0; k < 3; ++k) {
      cmds.push_back(g.step(x, {x(kPhi), 0.0}, 3.0).phi_cmd);
      x(kPsi) += 0.5;
    }
    return cmds;
  };
  CHECK(run() == run());  // COBYLA is deterministic: same inputs, same commands, bit for bit
  PredictiveGovernor g(paper_model(), NdiFtcOptions{}, 20.0, o, {{5.0, 5.0}}, 1.5);
  State bad = spinning_state();
  bad(kX) = std::nan("");
  const PredictiveGovernorOutput out = g.step(bad, {0.5, 0.0}, 3.0);
  CHECK(out.status == PredictiveGovernorStatus::kInvalidState);
  CHECK(std::isfinite(out.phi_cmd));
}

TEST_CASE("predictive governor: invalid options name the key and the condition", "[baselines][predictive]") {
  auto why_of = [](PredictiveGovernorOptions o) {
    std::string why;
    CHECK_FALSE(o.IsValid(&why));
    return why;
  };
  PredictiveGovernorOptions o;
  std::string why;
  CHECK(o.IsValid(&why));
  o.horizon_steps = 0;
  CHECK_THAT(why_of(o), Catch::StartsWith("horizon_steps: expected in [1, 400], got 0"));
  o = {};
  o.blocks = 11;  // > horizon_steps = 10
  CHECK_THAT(why_of(o), Catch::StartsWith("blocks: expected in [1, min(horizon_steps, 16)], got 11"));
  o = {};
  o.model_step = 0.03;  // 0.1 / 0.03 is not an integer
  CHECK_THAT(why_of(o), Catch::Contains("model_step: expected a divisor of period"));
  o = {};
  o.roll_min = o.roll_max;
  CHECK_THAT(why_of(o), Catch::StartsWith("roll_min: expected finite, > -pi/2 and < roll_max"));
  o = {};
  o.weight_attitude = -1;
  CHECK_THAT(why_of(o), Catch::StartsWith("weight_attitude: expected finite and >= 0"));
  o = {};
  o.period = std::nan("");
  CHECK_THROWS_WITH(PredictiveGovernor(paper_model(), NdiFtcOptions{}, 20.0, o, {{1.0, 1.0}}, 1.5),
                    Catch::Contains("PredictiveGovernorOptions.period: expected finite and > 0"));
  CHECK_THROWS_WITH(PredictiveGovernor(paper_model(), NdiFtcOptions{}, 20.0, PredictiveGovernorOptions{}, {}, 1.5),
                    Catch::Contains("PredictiveGovernor.waypoints"));
  CHECK_THROWS_WITH(PredictiveGovernor(paper_model(), NdiFtcOptions{}, 0.0, PredictiveGovernorOptions{}, {{1.0, 1.0}}, 1.5),
                    Catch::Contains("PredictiveGovernor.filter_wn"));
}
