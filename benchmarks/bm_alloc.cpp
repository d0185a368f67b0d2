// Benchmarks of the fault-tolerance analysis (module analysis). Figures are machine-specific.
// Targets (task brief): Lemma-4 min thrust <= 20 us, f at one theta and one rotor <= 5 ms,
// full default sweep (60..120 deg step 0.5 deg, every rotor, hexacopter preset) <= 2 s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "ftmr/analysis/attainable_set.hpp"
#include "ftmr/analysis/fault_tolerance.hpp"
#include "ftmr/analysis/min_thrust.hpp"
#include "ftmr/analysis/tilt_sweep.hpp"
#include "ftmr/analysis/worst_case_torque.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"

namespace {

constexpr double kTheta73 = 73.0 * 3.14159265358979323846 / 180.0;

const ftmr::Airframe& preset() {
  static const ftmr::Airframe a = ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml");
  return a;
}

// Lemma 4 (eq. (11)) from a ready effectiveness matrix: the allocation-free hot path.
void BM_MinThrustLemma4(benchmark::State& st) {
  const ftmr::WrenchMap W = ftmr::effectiveness(ftmr::with_uniform_tilt(preset(), kTheta73));
  for (auto _ : st) {
    auto r = ftmr::analysis::min_vertical_thrust(W, 1);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MinThrustLemma4)->Unit(benchmark::kMicrosecond);

// Same, including tilting the airframe and building the effectiveness matrix.
void BM_MinThrustLemma4FromAirframe(benchmark::State& st) {
  for (auto _ : st) {
    auto r = ftmr::analysis::min_vertical_thrust(ftmr::with_uniform_tilt(preset(), kTheta73), 1);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MinThrustLemma4FromAirframe)->Unit(benchmark::kMicrosecond);

void BM_WorstCaseTorque(benchmark::State& st) {
  const ftmr::WrenchMap W = ftmr::effectiveness(ftmr::with_uniform_tilt(preset(), kTheta73));
  for (auto _ : st) {
    auto r = ftmr::analysis::worst_case_torque(W, 1);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_WorstCaseTorque)->Unit(benchmark::kMillisecond);

void BM_MinNormAllocation(benchmark::State& st) {
  const ftmr::WrenchMap W = ftmr::effectiveness(ftmr::with_uniform_tilt(preset(), kTheta73), ftmr::rotor_bit(1),
                                                ftmr::FailedColumns::kRemoved);
  const ftmr::analysis::AllocMap M = W.topRows<3>();
  const ftmr::analysis::AllocTarget q = ftmr::Vec3(0.003, -0.007, 0.005);
  for (auto _ : st) {
    auto r = ftmr::analysis::min_norm_nonnegative_allocation(M, q);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MinNormAllocation)->Unit(benchmark::kMicrosecond);

void BM_PositiveKernelLP(benchmark::State& st) {
  const ftmr::TorqueMap A = ftmr::torque_rows(ftmr::effectiveness(ftmr::with_uniform_tilt(preset(), kTheta73),
                                                                  ftmr::rotor_bit(1), ftmr::FailedColumns::kRemoved));
  for (auto _ : st) {
    auto r = ftmr::analysis::positive_kernel_test(A);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_PositiveKernelLP)->Unit(benchmark::kMicrosecond);

void BM_DefaultSweep(benchmark::State& st) {
  for (auto _ : st) {
    auto r = ftmr::analysis::tilt_sweep(preset(), ftmr::analysis::TiltSweepOptions{});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_DefaultSweep)->Unit(benchmark::kMillisecond)->Iterations(3);

// What design-tilt-angle computes for its default run: the sweep above plus the attainable
// torque set at every swept angle (nominal + each failure).
void BM_DesignTiltAngleDefault(benchmark::State& st) {
  for (auto _ : st) {
    const auto r = ftmr::analysis::tilt_sweep(preset(), ftmr::analysis::TiltSweepOptions{});
    std::vector<double> thetas;
    for (const auto& s : r.samples) thetas.push_back(s.theta);
    auto a = ftmr::analysis::attainable_tilt_sweep(preset(), thetas, std::nullopt);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_DesignTiltAngleDefault)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
