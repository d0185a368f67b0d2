// Benchmarks of the hover-after-failure classification (figures are machine specific).
// Targets: all single failures of a hexacopter in well under a second; every single and pair
// failure of the coaxial octocopter px4_octo_cox in <= 1 s on one core.
#include <benchmark/benchmark.h>

#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"

namespace {

ftmr::Airframe preset(const char* name) {
  return ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + name + ".toml");
}

void BM_HoverAfterFailure(benchmark::State& state, const char* name, int max_failures) {
  const ftmr::Airframe a = preset(name);
  const auto sets = ftmr::equilibrium::failure_sets(a.num_rotors(), max_failures);
  for (auto _ : state) {
    const auto r = ftmr::equilibrium::hover_after_failure(a, sets);
    benchmark::DoNotOptimize(r.cases.data());
  }
  state.counters["cases"] = static_cast<double>(sets.size());
}
BENCHMARK_CAPTURE(BM_HoverAfterFailure, hexacopter_paper_singles, "hexacopter_paper", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HoverAfterFailure, rotors_firefly_singles, "rotors_firefly", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HoverAfterFailure, quadrotor_paper_singles, "quadrotor_paper", 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HoverAfterFailure, hexacopter_paper_singles_and_pairs, "hexacopter_paper", 2)
    ->Unit(benchmark::kMillisecond);
// PX4's coaxial octocopter (12001_octo_cox geometry): the 8 single and 28 pair failures, as
// `hover-after-failure --max-failures 2` (with the yaw-damping study of its 24 spinning / none
// sets and the robustness analysis of its 12 controllable ones). Target: <= 1 s on one core.
BENCHMARK_CAPTURE(BM_HoverAfterFailure, px4_octo_cox_singles_and_pairs, "px4_octo_cox", 2)
    ->Unit(benchmark::kMillisecond);

void BM_RelaxedHoverLp(benchmark::State& state) {
  const ftmr::Airframe a = preset("hexacopter_paper");
  const auto m = ftmr::equilibrium::make_hover_model(a, {0});
  const ftmr::Vec3 n = ftmr::Vec3(0.1, 0.2, 1.0).normalized();
  for (auto _ : state) {
    const auto lp = ftmr::equilibrium::relaxed_hover_lp(m, n, 7.0);
    benchmark::DoNotOptimize(lp.margin);
  }
}
BENCHMARK(BM_RelaxedHoverLp)->Unit(benchmark::kMicrosecond);

}  // namespace
