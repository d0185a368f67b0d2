// Controller step (NdiFtc::compute) for the three virtual-control laws, Table 1 quadrotor with
// R4 lost. Figures are machine-specific.
#include <benchmark/benchmark.h>

#include <string>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/airframe_io.hpp"

namespace {

ftmr::QuadFaultModel paper_model() {
  const ftmr::Airframe a = ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  return ftmr::quad_fault_model(a, 3).model;
}

void BM_NdiStep(benchmark::State& st, ftmr::VirtualControl law, bool tanh_smc) {
  ftmr::NdiFtcOptions o;
  o.law = law;
  if (tanh_smc) o.smc = ftmr::SmcGains::reference_code();
  ftmr::NdiFtc ftc(paper_model(), o);
  ftmr::State x = ftmr::State::Zero();
  x[ftmr::kZ] = 3.0;
  x[ftmr::kPhi] = 0.6;
  x[ftmr::kTheta] = 0.02;
  x[ftmr::kQ] = 4.0;
  x[ftmr::kR] = 5.5;
  ftmr::AttitudeReference ref;
  ref.phi = 0.698;
  ref.z = 3.0;
  double k = 0;
  for (auto _ : st) {
    x[ftmr::kPhi] = 0.6 + 1e-9 * k;  // defeat hoisting
    k += 1;
    const ftmr::NdiOutput out = ftc.compute(x, ref, 1e-3);
    benchmark::DoNotOptimize(out.thrust_airframe);
  }
}

BENCHMARK_CAPTURE(BM_NdiStep, PD, ftmr::VirtualControl::kPD, false);
BENCHMARK_CAPTURE(BM_NdiStep, SMC_sign, ftmr::VirtualControl::kSMC, false);
BENCHMARK_CAPTURE(BM_NdiStep, SMC_tanh, ftmr::VirtualControl::kSMC, true);
BENCHMARK_CAPTURE(BM_NdiStep, BSC, ftmr::VirtualControl::kBSC, false);

}  // namespace
