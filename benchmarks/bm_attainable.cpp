// Attainable torque set timings (machine-specific figures; see include/ftmr/analysis/attainable_set.hpp).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "ftmr/analysis/attainable_set.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"

namespace {
using namespace ftmr;
using namespace ftmr::analysis;
constexpr double kPi = 3.14159265358979323846;

const Airframe& hex73() {
  static const Airframe a =
      with_uniform_tilt(load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml"), 73 * kPi / 180);
  return a;
}

// One failure: 5 healthy rotors, 80 box-edge candidates.
void BM_AttainableSet_Hexa73_OneFailure(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(attainable_torque_set(hex73(), rotor_bit(1)).radius);
}
BENCHMARK(BM_AttainableSet_Hexa73_OneFailure)->Unit(benchmark::kMicrosecond);

// Nominal: 6 rotors, 192 candidates.
void BM_AttainableSet_Hexa73_Nominal(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(attainable_torque_set_nominal(hex73()).radius);
}
BENCHMARK(BM_AttainableSet_Hexa73_Nominal)->Unit(benchmark::kMicrosecond);

// Generic map with m columns (m 2^(m-1) candidates): scaling up to kMaxRotors.
void BM_AttainableSet_RandomMap(benchmark::State& st) {
  const int m = static_cast<int>(st.range(0));
  TorqueMap A(3, m);
  RotorVec a(m), lo(m), hi(m);
  for (int i = 0; i < m; ++i) {
    const double p = 2 * kPi * i / m;
    A.col(i) << std::cos(p), std::sin(p), (i % 2 ? 0.3 : -0.3);
    a[i] = 1.0;
    lo[i] = 0.0;
    hi[i] = 1.0;
  }
  for (auto _ : st) benchmark::DoNotOptimize(attainable_torque_set(A, a, lo, hi, 0.4 * m).radius);
}
BENCHMARK(BM_AttainableSet_RandomMap)->Arg(4)->Arg(6)->Arg(8)->Arg(12)->Unit(benchmark::kMicrosecond);

// The CLI's default sweep: 121 angles x (nominal + 6 failures).
void BM_AttainableTiltSweep_Default(benchmark::State& st) {
  const Airframe hex = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml");
  std::vector<double> th;
  for (int k = 0; k <= 120; ++k) th.push_back((60.0 + 0.5 * k) * kPi / 180);
  for (auto _ : st) benchmark::DoNotOptimize(attainable_tilt_sweep(hex, th, std::nullopt).size());
}
BENCHMARK(BM_AttainableTiltSweep_Default)->Unit(benchmark::kMillisecond);
}  // namespace
