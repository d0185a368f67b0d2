#pragma once
// The scenario CLI edge (apps/simulate-scenario.cpp): the flags that override a scenario file,
// and the output of a ScenarioReport (scenario/scenario.hpp) as JSON, a text table, CSV files
// and thinned time series. Degrees at this boundary; never NaN in JSON (null + reason).
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/io/errors.hpp"
#include "ftmr/scenario/work.hpp"
#include "ftmr/scenario/scenario.hpp"
#include "ftmr/sim/recorder.hpp"

namespace ftmr::io {

/// Flag values that override the scenario file (unset = the file's value). Degrees as typed.
struct ScenarioOverrides {
  std::optional<std::string> airframe;         ///< --airframe
  std::optional<std::string> controller;       ///< --controller PD | SMC | BSC | all
  std::optional<std::string> setup;            ///< --setup paper | authors (applied first)
  std::optional<std::string> gains;            ///< --gains paper | code
  std::optional<int> runs;                     ///< --runs (I: Monte Carlo; III --compare-governor)
  std::optional<std::uint64_t> seed;           ///< --seed (I)
  std::optional<double> grid_step_deg;         ///< --grid-step (I-2)
  std::optional<double> grid_range_deg;        ///< --grid-range (I-2): [-range, range]
  std::optional<std::string> upstream;         ///< --upstream (I-2)
  bool replan = false;                         ///< --replan (I, I-2)
  bool full_duration = false;                  ///< --full-duration (I-2: no early end)
  std::optional<double> dt;                    ///< --dt (s)
  std::optional<double> duration;              ///< --duration (s)
  std::optional<double> window_start;          ///< --window-start (s from the failure)
  std::optional<double> window_end;            ///< --window-end (s from the failure)
  std::optional<double> excess_threshold;      ///< --excess-threshold (N)
  std::optional<double> inflation;             ///< --inflation (m)
  std::optional<double> phi_pe_deg;            ///< --phi-pe DEG (given)
  std::optional<std::string> phi_pe_choice;    ///< --phi-pe paper | optimal
  std::optional<std::string> psmp_amplitude;   ///< --psmp-amplitude margin | bound35 | DEG (cap)
  std::optional<double> psmp_fixed_amplitude_deg;  ///< --psmp-fixed-amplitude DEG (0 = (34)-(35))
  std::optional<double> psmp_frequency_factor;  ///< --psmp-frequency-factor (omega_p / psi_dot_PSMP)
  std::optional<std::string> margin;           ///< --margin 0.5 | 0.5N | 10% (kept by a derived amplitude)
  std::optional<std::string> bsc_filter;       ///< --bsc-filter spin_scaled | code | RAD_S
  std::optional<double> bsc_c1;                ///< --bsc-c1 (1/s, roll / pitch virtual-control gain)
  std::optional<double> bsc_k;                 ///< --bsc-k (1/s, roll / pitch K_BSC)
  std::optional<std::string> thrust_allocation;  ///< --thrust-allocation unclipped | limit_aware | derived
  std::optional<std::string> asmp_horizon;     ///< --asmp-horizon: seconds or "certified"
  std::optional<double> heading_tol_deg;       ///< --heading-tol
  std::optional<std::string> waypoints;        ///< --waypoints file | authors | rrtstar
  std::optional<std::uint32_t> rrt_seed;       ///< --rrt-seed
  std::optional<double> rrt_inflation;         ///< --rrt-inflation (m)
  std::optional<int> rrt_iterations;           ///< --rrt-iterations
  bool compare_governor = false;               ///< --compare-governor (III)
  std::optional<std::uint64_t> noise_seed;     ///< --noise-seed
  std::optional<double> noise_sd;              ///< --noise-sd (m)
  std::optional<std::string> governor_set;     ///< --governor-set exact | code
  std::optional<std::string> governor_model;   ///< --governor-model corrected | authors_swap
  std::optional<std::string> governor;         ///< --governor one_step | predictive
  std::optional<int> governor_horizon_steps;   ///< --governor-horizon-steps (predictive: N)
  std::vector<double> governor_horizon_sweep;  ///< --governor-horizon-sweep (s; empty = none)
};

/// Fills o.phi_pe_deg (a number of degrees) or o.phi_pe_choice ("paper", "optimal") from the text
/// of --phi-pe; BadInput "--phi-pe: expected ..." otherwise.
void set_phi_pe_flag(const std::string& text, ScenarioOverrides& o);

/// Applies `o` to `spec`. --airframe naming another file than the scenario's airframe re-derives
/// the scenario's vehicle values (phi_PE, ASMP horizon, PSMP amplitude: they were chosen for its
/// airframe) unless flags give them (docs/vehicle-defaults.md); BadInput naming the flag and its condition for a bad value or a flag
/// the scenario's kind has no use for (e.g. --grid-step for II).
void apply_overrides(const ScenarioOverrides& o, ScenarioSpec& spec);

/// The names a work-limit message uses (scenario/work.hpp): the flag where `o` sets the value,
/// the scenario-file key otherwise.
WorkKeyNames work_key_names(const ScenarioOverrides& o);

/// The bad-input error of a library std::invalid_argument raised while running a scenario, with
/// the library's option names ("PlannerOptions.phi_pe ... rad") replaced by the flag the user
/// typed (and its value in the flag's unit) or by the scenario-file key.
BadInput scenario_input_error(const std::invalid_argument& e, const ScenarioOverrides& o);

/// The JSON summary of the CLI (one object, pretty-printed with a trailing newline).
std::string scenario_json(const ScenarioReport& r);
/// The text table of the CLI.
std::string scenario_text(const ScenarioReport& r);
/// The measured (wall-clock) figures of a report, which scenario_json / scenario_text leave out
/// so that two runs of one scenario print byte-identical results: the computation per period of
/// each side of a governor comparison (Table 4's time columns: mean, worst, per run, ratios) or
/// of a horizon sweep, and the RRT* planning time of a planned route. As one JSON object (text,
/// compact; "" when the report has none), stored under "computation" of the --timings file, and
/// as text lines for stderr ("" when none).
std::string scenario_timings_json(const ScenarioReport& r);
std::string scenario_timings_text(const ScenarioReport& r);

/// Time-series recorders of a waypoint scenario (one per law and side), for
/// ScenarioHooks::recorders. `command_unit` names the CSV command columns ("N" for thrusts).
class ScenarioRecorders {
 public:
  ScenarioRecorders(const ScenarioSpec& spec, std::string command_unit);
  Recorder* operator()(VirtualControl law, bool with_planner);
  /// Key "<law>_planner" / "<law>_standalone" -> recorder.
  const std::map<std::string, std::unique_ptr<Recorder>>& recorders() const { return recs_; }
  const std::string& command_unit() const { return unit_; }

 private:
  size_t capacity_;
  std::string unit_;
  std::map<std::string, std::unique_ptr<Recorder>> recs_;
};

/// Every step k with k % every == 0, and the last, as the CSV of sim/recorder.hpp.
std::string thinned_time_series_csv(const Recorder& rec, int every);

/// Writes the files of `r` into `dir` (each atomically): per-run / per-cell CSV, the time
/// series of `recorders` (every `record_every`-th step) and the summary JSON; for a governor
/// horizon sweep also its SVG (collision and arrival rates vs horizon; gnuplot without a shell,
/// io/gnuplot.hpp). Returns the paths; a plot not written is a line in *warnings (if given).
std::vector<std::filesystem::path> write_scenario_files(const std::filesystem::path& dir, const ScenarioReport& r,
                                                        const ScenarioRecorders* recorders, int record_every,
                                                        std::vector<std::string>* warnings = nullptr);

}  // namespace ftmr::io
