// Planner timings (machine-specific). Paper Table 4: 2.61 us mean per step (MATLAB, Ryzen 7 3700X).
#include <benchmark/benchmark.h>

#include <cmath>

#include "ftmr/planner/planner.hpp"

using namespace ftmr;

namespace {
QuadFaultModel table1() {
  QuadFaultModel q;
  q.m = 1.282; q.g = 9.81; q.l = 0.1; q.b = 6.6e-3;
  q.Ix = q.Iy = 4.856e-3; q.Iz = 8.801e-3; q.kt = 0.5; q.kr = 0.02; q.Fmax = q.m * q.g;
  return q;
}
PlannerOptions opts() {
  PlannerOptions o;
  o.waypoints[0] = {25, -10};
  o.num_waypoints = 1;
  return o;
}
}  // namespace

static void BM_AsmpEval(benchmark::State& st) {
  const AsmpTrajectory tr = make_asmp(0, 1.0, RollInitial{0.2, 0.1, 0}, 0.7);
  double t = 0;
  for (auto _ : st) {
    AttitudeReference r = tr.reference(t, 10);
    benchmark::DoNotOptimize(r);
    t += 1e-3;
    if (t > 0.999) t = 0;
  }
}
BENCHMARK(BM_AsmpEval);

static void BM_PsmpEval(benchmark::State& st) {
  const QuadFaultModel q = table1();
  const PeriodicEquilibrium pe = periodic_equilibrium(q, 0.7);
  const PsmpPlan p = design_psmp(q, pe, 0, 0, 0, 0, 25, -10, 0, 0, 0.8);
  double t = 0;
  for (auto _ : st) {
    AttitudeReference r = p.reference(t, 10);
    benchmark::DoNotOptimize(r);
    t += 1e-3;
  }
}
BENCHMARK(BM_PsmpEval);

static void BM_PlannerStep(benchmark::State& st) {  // full step incl. phase logic, PSMP phase
  Planner pl(table1(), opts());
  State x = State::Zero();
  x(kZ) = 10;
  x(kPhi) = 0.7;
  double t = 0;
  (void)pl.step(t, x);
  for (auto _ : st) {
    PlannerOutput o = pl.step(t, x);
    benchmark::DoNotOptimize(o);
    t += 1e-3;
    x(kPsi) = 6.4 * t;
  }
}
BENCHMARK(BM_PlannerStep);

static void BM_Replan(benchmark::State& st) {  // fixed horizon: PE cached, ASMP + (29) + PSMP leg
  Planner pl(table1(), opts());
  State x = State::Zero();
  x(kZ) = 10;
  x(kPhi) = 0.2;
  for (auto _ : st) {
    PlanReport r = pl.replan(0.0, x, 0.0);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Replan);

static void BM_ReplanMinimalHorizon(benchmark::State& st) {  // horizon search by (29)
  PlannerOptions o = opts();
  o.asmp_horizon = std::nullopt;  // minimal certified
  Planner pl(table1(), o);
  State x = State::Zero();
  x(kZ) = 10;
  x(kPhi) = 0.2;
  for (auto _ : st) {
    PlanReport r = pl.replan(0.0, x, 0.0);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ReplanMinimalHorizon);

static void BM_PeriodicEquilibrium(benchmark::State& st) {
  const QuadFaultModel q = table1();
  double phi = 0.1;
  for (auto _ : st) {
    PeriodicEquilibrium pe = periodic_equilibrium(q, phi);
    benchmark::DoNotOptimize(pe);
    phi = phi > 1.0 ? 0.1 : phi + 1e-3;
  }
}
BENCHMARK(BM_PeriodicEquilibrium);
