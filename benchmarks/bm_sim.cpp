// Simulator core timings: derivative (eq. (3) generalised), one RK4 step, one Simulator step
// (clip + failure mask + allocation product + RK4) for the quadrotor and hexacopter presets with
// one rotor failed, and a 10 s run at 1 ms on a bounded trajectory. Figures are machine-specific.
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

/// Command that keeps the vehicle on a bounded trajectory with rotor 0 failed: rotor 0 and the
/// opposite rotor n/2 at 0, the other n - 2 at m g / ((n - 2) k) (every rotor vertical, equal k in
/// both presets). Quadrotor "+": F2 = F4 = m g/2 gives zero roll/pitch torque and u_r = -b m g,
/// a level spin-up to r = -b m g/k_r (eq. (3)); hexagon: rotors 2, 3, 5, 6 (spins ccw, cw, cw, ccw)
/// give zero torque, a hover at 51.4 % (Giribet et al. Sec. III-A kernel).
RotorVec one_failure_command(const Airframe& a) {
  const int n = a.num_rotors();
  RotorVec u = RotorVec::Constant(n, a.weight() / ((n - 2) * a.rotors[0].thrust_coefficient));
  u(0) = 0.0;
  u(n / 2) = 0.0;
  return u;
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
  const RotorVec u = one_failure_command(a);
  for (auto _ : st) {
    if (!sim.step(u)) {
      st.SkipWithError("Simulator::step refused a step");
      break;
    }
    benchmark::DoNotOptimize(sim.state());
    if (sim.time() > 1.0) sim.reset(moving_state());  // stay near the same operating point
  }
}
BENCHMARK(BM_SimulatorStep)->Arg(4)->Arg(6);

/// 10 s at dt = 1 ms (10 000 steps) from rest, rotor 0 failed at t = 0, one_failure_command().
void BM_Run10s(benchmark::State& st) {
  const Airframe a = preset(static_cast<int>(st.range(0)));
  Simulator sim(a);
  sim.inject_failure(rotor_bit(0), 0.0);
  const RotorVec u = one_failure_command(a);
  for (auto _ : st) {
    State x0 = State::Zero();
    x0(kZ) = 3;
    sim.reset(x0);
    int accepted = 0;
    for (int k = 0; k < 10000; ++k) accepted += sim.step(u) ? 1 : 0;
    benchmark::DoNotOptimize(sim.state());
    if (accepted != 10000) {
      st.SkipWithError("Simulator::step refused a step");
      break;
    }
  }
  st.counters["steps/s"] = benchmark::Counter(10000.0 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Run10s)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

}  // namespace
