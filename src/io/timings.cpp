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

void write_timings(const std::filesystem::path& file, const Timings& t) { write_file_atomic(file, timings_json(t)); }

}  // namespace ftmr::io
