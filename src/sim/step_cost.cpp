// Simulator step cost (include/ftmr/sim/step_cost.hpp).
#include "ftmr/sim/step_cost.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "ftmr/sim/simulator.hpp"

namespace ftmr {

SimulatorStepCost simulator_step_cost(const Airframe& airframe, int failed_rotor, double dt, long steps, int repeats) {
  const int n = airframe.num_rotors();
  if (failed_rotor < 0 || failed_rotor >= n)
    throw std::invalid_argument("simulator_step_cost: failed_rotor: expected 0.." + std::to_string(n - 1) + ", got " +
                                std::to_string(failed_rotor));
  if (steps < 1 || repeats < 1)
    throw std::invalid_argument("simulator_step_cost: steps and repeats: expected >= 1, got " + std::to_string(steps) +
                                " and " + std::to_string(repeats));
  SimOptions so;
  so.dt = dt;
  Simulator sim(airframe, so);  // throws for a bad airframe or dt
  sim.inject_failure(rotor_bit(failed_rotor), 0.0);
  // bm_sim's moving state and one-failure command (the rotor "opposite" the failed one also at 0).
  State x0;
  x0 << 1, 2, 3, 0.5, -0.2, 0.1, 0.3, -0.2, 1.0, 0.4, -0.3, 2.0;
  const Vec3 pf = airframe.rotors[static_cast<size_t>(failed_rotor)].position_B;
  int opposite = failed_rotor;
  double most = 0;
  for (int i = 0; i < n; ++i) {
    const double d = pf.dot(airframe.rotors[static_cast<size_t>(i)].position_B);
    if (i != failed_rotor && (opposite == failed_rotor || d < most)) {
      most = d;
      opposite = i;
    }
  }
  const int active = n > 2 ? n - 2 : 1;
  RotorVec u(n);
  for (int i = 0; i < n; ++i)
    u(i) = (i == failed_rotor || i == opposite)
               ? 0.0
               : airframe.weight() / (active * airframe.rotors[static_cast<size_t>(i)].thrust_coefficient);
  SimulatorStepCost c;
  c.steps = steps;
  c.repeats = repeats;
  double best = 0;
  for (int r = 0; r < repeats; ++r) {
    sim.reset(x0);
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) {
      if (!sim.step(u) || sim.time() > 1.0) sim.reset(x0);
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r == 0 || s < best) best = s;
  }
  c.seconds_per_step = best / static_cast<double>(steps);
  return c;
}

}  // namespace ftmr
