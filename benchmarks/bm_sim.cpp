// Simulator core timings: derivative (eq. (3) generalised), one RK4 step, one Simulator step
// (clip + failure mask + allocation product + RK4) for the quadrotor and hexacopter presets,
// and a 10 s run at 1 ms. Figures are machine-specific.
#include <benchmark/benchmark.h>

#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "ftmr/sim/simulator.hpp"

using namespace ftmr;

namespace {

Airframe preset(int rotors) {
  const std::string name = rotors == 4 ? "quadrotor_paper" : "hexacopter_paper";
  return load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + name + ".toml");
}

State moving_state() {
  State x;
  x << 1, 2, 3, 0.5, -0.2, 0.1, 0.3, -0.2, 1.0, 0.4, -0.3, 2.0;
  return x;
}

/// Hover command m g / sum(k_i) per rotor (every rotor vertical in both presets).
RotorVec hover_command(const Airframe& a) {
  double k = 0;
  for (const Rotor& r : a.rotors) k += r.thrust_coefficient;
  return RotorVec::Constant(a.num_rotors(), a.weight() / k);
}

void BM_Derivative(benchmark::State& st) {
  const PlantParams plant(preset(4).body);
  const State x = moving_state();
  Vec6 w;
  w << 0.01, -0.02, 0.003, 0, 0, 12;
  for (auto _ : st) {
    State dx = derivative(plant, x, w);
    benchmark::DoNotOptimize(dx);
  }
}
BENCHMARK(BM_Derivative);

void BM_Rk4Step(benchmark::State& st) {
  const PlantParams plant(preset(4).body);
  State x = moving_state();
  Vec6 w;
  w << 0.01, -0.02, 0.003, 0, 0, 12;
  for (auto _ : st) {
    x = rk4_step(plant, x, w, 1e-3);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Rk4Step);

/// Arg: rotor count (4 = quadrotor_paper, 6 = hexacopter_paper); rotor 0 failed.
void BM_SimulatorStep(benchmark::State& st) {
  const Airframe a = preset(static_cast<int>(st.range(0)));
  Simulator sim(a);
  sim.reset(moving_state());
  sim.inject_failure(rotor_bit(0), 0.0);
  const RotorVec u = hover_command(a);
  for (auto _ : st) {
    benchmark::DoNotOptimize(sim.step(u));
    benchmark::DoNotOptimize(sim.state());
    if (sim.time() > 1.0) sim.reset(moving_state());  // stay on a bounded trajectory
  }
}
BENCHMARK(BM_SimulatorStep)->Arg(4)->Arg(6);

/// 10 s at dt = 1 ms (10 000 steps), hover command, one rotor failed at 1 s.
void BM_Run10s(benchmark::State& st) {
  const Airframe a = preset(static_cast<int>(st.range(0)));
  Simulator sim(a);
  sim.inject_failure(rotor_bit(0), 1.0);
  const RotorVec u = hover_command(a);
  for (auto _ : st) {
    State x0 = State::Zero();
    x0(kZ) = 3;
    sim.reset(x0);
    for (int k = 0; k < 10000; ++k) benchmark::DoNotOptimize(sim.step(u));
    benchmark::DoNotOptimize(sim.state());
  }
  st.counters["steps/s"] = benchmark::Counter(10000.0 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Run10s)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace
