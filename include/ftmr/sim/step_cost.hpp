#pragma once
// Wall-clock cost of one Simulator::step: the simulator's floor, measured in the same
// process as a sweep so that its throughput can be read against it (verify-envelope,
// simulate-scenario --timings). The loop is bm_sim's BM_SimulatorStep (benchmarks/bm_sim.cpp):
// `airframe` with rotor `failed_rotor` failed from t = 0, from a moving state, a constant
// command (0 for the failed rotor and the one with the most negative dot product of positions,
// m g / ((n - 2) k) for the others), reset to the start state after every simulated second.
// Offline tool (allocates; not for the control loop).
#include "ftmr/core/airframe.hpp"

namespace ftmr {

struct SimulatorStepCost {
  double seconds_per_step = 0;  ///< s, the best (smallest) of the repeats
  long steps = 0;               ///< steps per repeat
  int repeats = 0;
};

/// Times `repeats` loops of `steps` Simulator::step calls at time step dt (s) and returns the
/// best per-step time. Throws std::invalid_argument for an invalid airframe, dt, failed_rotor
/// outside 0..n-1, steps < 1 or repeats < 1.
SimulatorStepCost simulator_step_cost(const Airframe& airframe, int failed_rotor, double dt, long steps = 20000,
                                      int repeats = 5);

}  // namespace ftmr
