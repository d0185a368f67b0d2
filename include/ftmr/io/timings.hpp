#pragma once
// Wall-clock figures of a CLI run: never in stdout or --json (so two runs of one
// sweep are byte-identical), only on stderr and in the separate --timings FILE, one JSON object:
//   {"tool":..., "wall_s":..., "threads":..., "shard":{"index":K,"count":N}, "cases":n | null,
//    "cases_per_s":... | null, "cases_per_s_per_thread":... | null, "null_reasons":{...},
//    "computation":{...} (a tool's own measured figures, e.g. scenario III's Table 4 times; if any)}
#include <chrono>
#include <filesystem>
#include <string>

#include "ftmr/sim/step_cost.hpp"

namespace ftmr::io {

/// Seconds since construction (steady clock).
class WallClock {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

struct Timings {
  std::string tool;
  double wall_s = 0;       ///< s, the run (after the input checks, before the output)
  int threads = 1;
  int shard_index = 0, shard_count = 1;
  long cases = -1;         ///< cases run (-1: not a sweep)
  /// "" or one JSON object (text) of the tool's own measured figures, written as "computation"
  /// (e.g. io/scenario_io.hpp scenario_timings_json).
  std::string computation = {};
};

/// The "computation" object of a simulating sweep: {"simulated_steps": n,
/// "simulated_steps_per_s_per_thread": n / (wall_s threads), "simulator_step_s": the floor's
/// best per-step time, "simulator_steps_per_s": 1 / that, "floor_ratio": the ratio of the two
/// rates (>= 0.8: the sweep runs at the simulator's floor), "simulator_step_measurement": how}
/// (null + reason where a figure is not defined).
std::string throughput_json(long simulated_steps, double wall_s, int threads, const SimulatorStepCost& floor);

/// The JSON object (pretty-printed, trailing newline; no NaN: null + reason).
std::string timings_json(const Timings& t);
/// Writes timings_json(t) to `file` atomically (io/output.hpp).
void write_timings(const std::filesystem::path& file, const Timings& t);

}  // namespace ftmr::io
