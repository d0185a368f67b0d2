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

static void BM_AsmpFeasibility(benchmark::State& st) {  // one eq. (29) certificate
  const QuadFaultModel q = table1();
  const AsmpTrajectory tr = make_asmp(0, 1.5, RollInitial{0.2, 0, 0}, 0.6981317007977318);
  for (auto _ : st) {
    AsmpFeasibility f = asmp_feasibility(q, tr, 0.0);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_AsmpFeasibility);

static void BM_DesignPsmp(benchmark::State& st) {
  const QuadFaultModel q = table1();
  const PeriodicEquilibrium pe = periodic_equilibrium(q, 0.7);
  for (auto _ : st) {
    PsmpPlan p = design_psmp(q, pe, 0, 0, 0, 0, 25, -10, 1.5, 0, 0.8);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_DesignPsmp);

// The horizon search alone, from the BM_ReplanMinimalHorizon state (phi0 = 0.2 rad at rest,
// phi_PE = 40 deg, r0 = 0); counters: certificates and interval bounds evaluated per search.
static void horizon_search_bench(benchmark::State& st, HorizonMethod method) {
  const QuadFaultModel q = table1();
  HorizonSearch hs;
  hs.method = method;
  AsmpHorizon h;
  for (auto _ : st) {
    h = minimal_certified_horizon(q, 0.0, RollInitial{0.2, 0, 0}, 0.6981317007977318, 0.0, hs);
    benchmark::DoNotOptimize(h);
  }
  st.counters["T_s"] = h.T;
  st.counters["certificates"] = h.certificates;
  st.counters["bounds"] = h.bounds;
}
static void BM_HorizonSearchPruned(benchmark::State& st) { horizon_search_bench(st, HorizonMethod::kPruned); }
static void BM_HorizonSearchDense(benchmark::State& st) { horizon_search_bench(st, HorizonMethod::kDenseGrid); }
BENCHMARK(BM_HorizonSearchPruned);
BENCHMARK(BM_HorizonSearchDense);

// Envelope cells: one cell = one certified-horizon search from a post-failure state on a
// phi0 x theta0 grid (-40..40 deg, 5 deg steps: 17 x 17 cells), body rates p = q = 0, yaw rate
// r = 2 rad/s (so theta0 enters phi_dot0 = r cos(phi0) tan(theta0), eq. (2)), phi_PE = 40 deg.
// items_per_second = cells per second on one core.
static void envelope_bench(benchmark::State& st, HorizonMethod method) {
  const QuadFaultModel q = table1();
  HorizonSearch hs;
  hs.method = method;
  const double deg = 3.14159265358979323846 / 180, r = 2.0;
  long cells = 0, certified = 0, certs = 0, bounds = 0;
  for (auto _ : st) {
    for (int i = 0; i <= 16; ++i)
      for (int j = 0; j <= 16; ++j) {
        const double phi0 = (-40 + 5 * i) * deg, theta0 = (-40 + 5 * j) * deg;
        const RollInitial in{phi0, r * std::cos(phi0) * std::tan(theta0), 0};
        const AsmpHorizon h = minimal_certified_horizon(q, 0.0, in, 40 * deg, r, hs);
        benchmark::DoNotOptimize(h);
        certified += h ? 1 : 0;
        certs += h.certificates;
        bounds += h.bounds;
        ++cells;
      }
  }
  st.SetItemsProcessed(cells);
  st.counters["certified_share"] = cells ? static_cast<double>(certified) / cells : 0.0;
  st.counters["certificates_per_cell"] = cells ? static_cast<double>(certs) / cells : 0.0;
  st.counters["bounds_per_cell"] = cells ? static_cast<double>(bounds) / cells : 0.0;
}
static void BM_EnvelopeCellsPruned(benchmark::State& st) { envelope_bench(st, HorizonMethod::kPruned); }
static void BM_EnvelopeCellsDense(benchmark::State& st) { envelope_bench(st, HorizonMethod::kDenseGrid); }
BENCHMARK(BM_EnvelopeCellsPruned)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnvelopeCellsDense)->Unit(benchmark::kMillisecond);
