// Wall-clock figures of a CLI run (include/ftmr/io/timings.hpp).
#include "ftmr/io/timings.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "ftmr/io/output.hpp"

namespace ftmr::io {

std::string timings_json(const Timings& t) {
  nlohmann::json j;
  nlohmann::json why = nlohmann::json::object();
  j["tool"] = t.tool;
  j["wall_s"] = std::isfinite(t.wall_s) ? nlohmann::json(t.wall_s) : nlohmann::json(nullptr);
  if (!std::isfinite(t.wall_s)) why["wall_s"] = "clock not finite";
  j["threads"] = t.threads;
  j["shard"] = {{"index", t.shard_index}, {"count", t.shard_count}};
  if (t.cases >= 0) {
    j["cases"] = t.cases;
    if (t.wall_s > 0 && std::isfinite(t.wall_s)) {
      j["cases_per_s"] = static_cast<double>(t.cases) / t.wall_s;
      j["cases_per_s_per_thread"] = static_cast<double>(t.cases) / t.wall_s / t.threads;
    } else {
      j["cases_per_s"] = j["cases_per_s_per_thread"] = nullptr;
      why["cases_per_s"] = why["cases_per_s_per_thread"] = "wall time not > 0";
    }
  } else {
    j["cases"] = j["cases_per_s"] = j["cases_per_s_per_thread"] = nullptr;
    why["cases"] = why["cases_per_s"] = why["cases_per_s_per_thread"] = "not a sweep";
  }
  if (!why.empty()) j["null_reasons"] = why;
  if (!t.computation.empty()) j["computation"] = nlohmann::json::parse(t.computation);
  return j.dump(1) + "\n";
}

std::string throughput_json(long simulated_steps, double wall_s, int threads, const SimulatorStepCost& floor) {
  nlohmann::json j;
  nlohmann::json why = nlohmann::json::object();
  j["simulated_steps"] = simulated_steps;
  const bool have_rate = wall_s > 0 && std::isfinite(wall_s) && threads > 0;
  const double rate = have_rate ? static_cast<double>(simulated_steps) / wall_s / threads : 0.0;
  if (have_rate) {
    j["simulated_steps_per_s_per_thread"] = rate;
  } else {
    j["simulated_steps_per_s_per_thread"] = nullptr;
    why["simulated_steps_per_s_per_thread"] = "wall time not > 0";
  }
  const bool have_floor = floor.seconds_per_step > 0 && std::isfinite(floor.seconds_per_step);
  if (have_floor) {
    j["simulator_step_s"] = floor.seconds_per_step;
    j["simulator_steps_per_s"] = 1.0 / floor.seconds_per_step;
  } else {
    j["simulator_step_s"] = j["simulator_steps_per_s"] = nullptr;
    why["simulator_step_s"] = why["simulator_steps_per_s"] = "step time not > 0 (clock resolution)";
  }
  if (have_rate && have_floor) {
    j["floor_ratio"] = rate * floor.seconds_per_step;
  } else {
    j["floor_ratio"] = nullptr;
    why["floor_ratio"] = "a rate is not defined";
  }
  j["simulator_step_measurement"] = "best of " + std::to_string(floor.repeats) + " loops of " +
                                    std::to_string(floor.steps) +
                                    " Simulator::step on the sweep's airframe and dt, rotor failed, at start-up "
                                    "(bm_sim's BM_SimulatorStep loop, sim/step_cost.hpp)";
  if (!why.empty()) j["null_reasons"] = why;
  return j.dump();
}

void write_timings(const std::filesystem::path& file, const Timings& t) { write_file_atomic(file, timings_json(t)); }

}  // namespace ftmr::io
