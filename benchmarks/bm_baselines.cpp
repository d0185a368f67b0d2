// Benchmarks of the comparison baselines (figures are machine specific; 2-core dev machine here).
#include <benchmark/benchmark.h>

#include <string>

#include "ftmr/baselines/reference_governor.hpp"
#include "ftmr/core/airframe_io.hpp"

namespace {

ftmr::QuadFaultModel table1() {
  const auto a = ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  return ftmr::quad_fault_model(a, 3).model;
}

/// One reference-governor period (both NLopt solves, reference_governor.hpp) from a spinning
/// fault state (yaw rate 4.9 rad/s, near r_PE), target 10 m away; the yaw advances every call so
/// the roll choice alternates between the bounds as in flight.
void BM_GovernorStep(benchmark::State& state, ftmr::GovernorInputSet set, ftmr::GovernorMethod m) {
  const ftmr::QuadFaultModel q = table1();
  ftmr::ReferenceGovernorOptions o;
  o.input_set = set;
  o.method = m;
  ftmr::ReferenceGovernor g(q, o, {{10.0, 10.0}});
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
