// Benchmarks of the comparison baselines (figures are machine specific; 2-core dev machine here).
//
// Like for like: BM_PlannerPeriod and BM_PredictiveGovernorPeriod replay the SAME
// recorded closed-loop flight (planner + PD along scenario III's route, 20 s at 5 ms, flown once
// before timing) and time only one call of each source's step() per control period of its own
// (planner: every 5 ms sample; governor: every 0.1 s, the shipped III period), as
// scenario/run.hpp times them in the scenario JSON. The headline is the ratio of the two.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/baselines/predictive_governor.hpp"
#include "ftmr/baselines/reference_governor.hpp"
#include "ftmr/control/closed_loop.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/planner/planner.hpp"

namespace {

const ftmr::Airframe& paper_airframe() {
  static const ftmr::Airframe a = ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  return a;
}

ftmr::QuadFaultModel table1() { return ftmr::quad_fault_model(paper_airframe(), 3).model; }

/// Scenario III's route (docs/authors-code.md A14), phi_PE 40 deg, switching radius 1.5 m; the
/// other planner options at their defaults (III.toml also sets lookahead and heading tolerance).
ftmr::PlannerOptions route_options() {
  ftmr::PlannerOptions o;
  const std::array<ftmr::Waypoint, 6> w{{{2.95, 9.56}, {2.59, 24.14}, {15.81, 27.95}, {29.88, 27.92}, {34.0, 36.0}, {40.0, 44.0}}};
  for (size_t i = 0; i < w.size(); ++i) o.waypoints[i] = w[i];
  o.num_waypoints = static_cast<int>(w.size());
  o.phi_pe = 0.6981317007977318;  // 40 deg
  o.switching_radius = 1.5;
  return o;
}

constexpr double kDt = 0.005;  ///< s, scenario III's step

struct Flight {
  std::vector<double> t;
  std::vector<ftmr::State> x;
};

/// The planner's closed-loop flight (PD) of the first 20 s of scenario III, recorded per sample.
const Flight& recorded_flight() {
  static const Flight f = [] {
    Flight r;
    ftmr::Planner pl(table1(), route_options());
    ftmr::ClosedLoopOptions lo;
    lo.dt = kDt;
    lo.duration = 20.0;
    ftmr::State x0 = ftmr::State::Zero();
    x0(ftmr::kZ) = 3.0;
    const ftmr::ReferenceFn ref = [&](double t, const ftmr::State& x) {
      r.t.push_back(t);
      r.x.push_back(x);
      return pl.step(t, x).ref;
    };
    (void)ftmr::run_closed_loop(paper_airframe(), ftmr::NdiFtcOptions{}, x0, ref, lo);
    return r;
  }();
  return f;
}

/// One Planner::step() per 5 ms sample along the recorded flight (a fresh planner each replay).
void BM_PlannerPeriod(benchmark::State& state) {
  const Flight& f = recorded_flight();
  std::optional<ftmr::Planner> pl;
  pl.emplace(table1(), route_options());
  size_t k = 0;
  for (auto _ : state) {
    if (k == f.x.size()) {
      state.PauseTiming();
      pl.emplace(table1(), route_options());
      k = 0;
      state.ResumeTiming();
    }
    const ftmr::PlannerOutput out = pl->step(f.t[k], f.x[k]);
    benchmark::DoNotOptimize(out.ref.phi);
    ++k;
  }
  state.counters["period_s"] = kDt;
}
BENCHMARK(BM_PlannerPeriod)->Unit(benchmark::kMicrosecond);

/// One PredictiveGovernor::step() per governor period (every 20th recorded sample = 0.1 s) along
/// the same flight, at the shipped III settings (data/scenarios/III.toml) or a horizon of N periods.
void BM_PredictiveGovernorPeriod(benchmark::State& state) {
  const Flight& f = recorded_flight();
  ftmr::PredictiveGovernorOptions o;  // shipped III settings are the defaults but the horizon
  o.horizon_steps = static_cast<int>(state.range(0));
  o.blocks = std::min(o.blocks, o.horizon_steps);
  const ftmr::PlannerOptions r = route_options();
  const std::vector<ftmr::Waypoint> route(r.waypoints.begin(), r.waypoints.begin() + r.num_waypoints);
  ftmr::PredictiveGovernor g(table1(), ftmr::NdiFtcOptions{}, 20.0, o, route, r.switching_radius);
  const size_t every = static_cast<size_t>(o.period / kDt + 0.5);
  size_t k = 0;
  long evaluations = 0, calls = 0;
  for (auto _ : state) {
    if (k >= f.x.size()) k = 0;
    const ftmr::State& x = f.x[k];
    const ftmr::PredictiveGovernorOutput out = g.step(x, {x(ftmr::kPhi), x(ftmr::kP)}, 3.0);
    benchmark::DoNotOptimize(out.phi_cmd);
    evaluations += out.evaluations;
    ++calls;
    k += every;
  }
  state.counters["period_s"] = o.period;
  state.counters["evaluations_per_call"] = calls > 0 ? static_cast<double>(evaluations) / static_cast<double>(calls) : 0.0;
}
BENCHMARK(BM_PredictiveGovernorPeriod)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);

/// One reference-governor period (both NLopt solves, reference_governor.hpp) from a spinning
/// fault state (yaw rate 4.9 rad/s, near r_PE), target 10 m away; the yaw advances every call so
/// the roll choice alternates between the bounds as in flight.
void BM_GovernorStep(benchmark::State& state, ftmr::GovernorInputSet set, ftmr::GovernorMethod m) {
  const ftmr::QuadFaultModel q = table1();
  ftmr::ReferenceGovernorOptions o;
  o.input_set = set;
  o.method = m;
  ftmr::ReferenceGovernor g(q, o, {{10.0, 10.0}}, 1.5);
  ftmr::State x = ftmr::State::Zero();
  x(ftmr::kZ) = 3.0;
  x(ftmr::kPhi) = 0.2;
  x(ftmr::kR) = 4.9;
  for (auto _ : state) {
    x(ftmr::kPsi) += 0.049;
    const ftmr::GovernorOutput out = g.step(x, 3.0);
    benchmark::DoNotOptimize(out.phi_cmd);
  }
}
BENCHMARK_CAPTURE(BM_GovernorStep, exact_slsqp, ftmr::GovernorInputSet::kExactRotorLimits, ftmr::GovernorMethod::kSlsqp)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GovernorStep, code_slsqp, ftmr::GovernorInputSet::kCodeBox, ftmr::GovernorMethod::kSlsqp)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_GovernorStep, exact_cobyla, ftmr::GovernorInputSet::kExactRotorLimits, ftmr::GovernorMethod::kCobyla)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
