// Benchmarks of the offline optimisers (figures are machine specific; 2-core dev machine here).
#include <benchmark/benchmark.h>

#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/optim/psmp_amplitude.hpp"

namespace {

ftmr::QuadFaultModel table1() {
  const auto a = ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  return ftmr::quad_fault_model(a, 3).model;
}

void BM_PhiPe(benchmark::State& state, ftmr::PhiPeSolvers s, ftmr::NloptMethod m) {
  const ftmr::QuadFaultModel q = table1();
  ftmr::PhiPeOptimiserOptions o;
  o.solvers = s;
  o.solver.nlopt_method = m;
  o.solver.max_iterations = 5000;
  for (auto _ : state) {
    ftmr::PhiPeOptimum r = ftmr::optimise_phi_pe(q, o);
    benchmark::DoNotOptimize(r.phi_opt);
    if (!r) state.SkipWithError(r.message.c_str());
  }
}
BENCHMARK_CAPTURE(BM_PhiPe, ipopt, ftmr::PhiPeSolvers::kIpopt, ftmr::NloptMethod::kSlsqp)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PhiPe, nlopt_slsqp, ftmr::PhiPeSolvers::kNlopt, ftmr::NloptMethod::kSlsqp)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhiPe, nlopt_cobyla, ftmr::PhiPeSolvers::kNlopt, ftmr::NloptMethod::kCobyla)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhiPe, both, ftmr::PhiPeSolvers::kBoth, ftmr::NloptMethod::kSlsqp)
    ->Unit(benchmark::kMillisecond);

void BM_PeThrustJet(benchmark::State& state) {
  const ftmr::QuadFaultModel q = table1();
  double phi = 0.9;
  for (auto _ : state) {
    ftmr::PeThrustJet j = ftmr::pe_thrust_jet(q, phi);
    benchmark::DoNotOptimize(j);
  }
}
BENCHMARK(BM_PeThrustJet);

void BM_PsmpAmplitude(benchmark::State& state) {
  const ftmr::QuadFaultModel q = table1();
  const double phi = ftmr::optimise_phi_pe(q).phi_opt;
  for (auto _ : state) {
    ftmr::PsmpAmplitudeReport r = ftmr::psmp_amplitude(q, phi);
    benchmark::DoNotOptimize(r.a_opt);
  }
}
BENCHMARK(BM_PsmpAmplitude)->Unit(benchmark::kMillisecond);

}  // namespace
