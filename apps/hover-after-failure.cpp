// hover-after-failure: after losing rotors, can the vehicle still hover - with full attitude
// control, still (constant attitude, zero torque), spinning (steady spin about a world-vertical
// axis, Nam et al.'s periodic equilibrium generalised), or not at all - and with how much margin?
// Any airframe, any failure set. Library call: ftmr::equilibrium::hover_after_failure
// (equilibrium/hover_after_failure.hpp); output: ftmr::io (hover_after_failure_io.hpp).
//
//   hover-after-failure --airframe FILE [--failed 2,5] [--max-failures K] [--max-rate r/s]
//                       [--max-orbit-radius m] [--position-error-mm MM] [--axis-error-deg DEG]
//                       [--yaw-damping-points N] [--yaw-damping-range x]
//                       [--json] [--out DIR]
//
// Rotors are 1-based. Default: every single failure; --max-failures 2 adds every pair; --failed
// classifies that one set only. stdout: a text table (or ONE JSON object with --json); with --out
// the JSON is also written atomically to DIR/hover.json. Exit codes: 0 ok, 2 bad input, 1 run-time.
#include <cmath>
#include <iostream>
#include <string>

#include "ftmr/core/constants.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/hover_after_failure_io.hpp"
#include "ftmr/io/output.hpp"

namespace {

constexpr const char* kProg = "hover-after-failure";
/// Largest number of failure sets one invocation classifies (~0.1-0.3 s each on the presets).
constexpr int kMaxFailureSets = 1000;

struct Cli {
  std::string airframe;
  std::string failed;
  int max_failures = 1;
  double max_rate = 50.0;
  double max_orbit_radius = 1.0;
  double position_error_mm = 5.0;  // mm at this edge only; the library takes m
  double axis_error_deg = 1.0;     // deg at this edge only; the library takes rad
  int yaw_damping_points = ftmr::equilibrium::HoverAfterFailureOptions{}.yaw_damping_points;
  double yaw_damping_range = ftmr::equilibrium::HoverAfterFailureOptions{}.yaw_damping_range;
  bool json_out = false;
  std::string out_dir;
};

int run(const Cli& c) {
  using ftmr::io::BadInput;
  if (!(std::isfinite(c.max_rate) && c.max_rate > 0))
    throw BadInput("--max-rate: expected a finite number > 0 rad/s, got " + std::to_string(c.max_rate));
  if (!(std::isfinite(c.max_orbit_radius) && c.max_orbit_radius > 0))
    throw BadInput("--max-orbit-radius: expected a finite number > 0 m, got " + std::to_string(c.max_orbit_radius));
  // Geometry-error box of the robustness analysis (docs/verdict-robustness.md); the ranges are
  // those of VerdictRobustnessOptions::IsValid in the CLI's units.
  if (!(std::isfinite(c.position_error_mm) && c.position_error_mm >= 0 && c.position_error_mm <= 100))
    throw BadInput("--position-error-mm: expected a number in [0, 100] mm, got " + std::to_string(c.position_error_mm));
  if (!(std::isfinite(c.axis_error_deg) && c.axis_error_deg >= 0 && c.axis_error_deg <= 10))
    throw BadInput("--axis-error-deg: expected a number in [0, 10] deg, got " + std::to_string(c.axis_error_deg));
  if (c.yaw_damping_points != 0 && (c.yaw_damping_points < 3 || c.yaw_damping_points > 50))
    throw BadInput("--yaw-damping-points: expected 0 (off) or 3..50, got " + std::to_string(c.yaw_damping_points));
  if (!(std::isfinite(c.yaw_damping_range) && c.yaw_damping_range > 0 && c.yaw_damping_range <= 1000))
    throw BadInput("--yaw-damping-range: expected a number in (0, 1000] (times k_ref), got " +
                   std::to_string(c.yaw_damping_range));
  const ftmr::Airframe airframe = ftmr::io::load_airframe_arg(c.airframe, "--airframe");
  const int n = airframe.num_rotors();
  std::vector<std::vector<int>> sets;
  if (!c.failed.empty()) {
    sets.push_back(ftmr::io::rotors_from_cli(c.failed, n, "--failed"));
    if (static_cast<int>(sets[0].size()) >= n) throw BadInput("--failed: at least one rotor must stay healthy");
  } else {
    if (c.max_failures < 1 || c.max_failures >= n)
      throw BadInput("--max-failures: expected 1.." + std::to_string(n - 1) + " for " + std::to_string(n) +
                     " rotors, got " + std::to_string(c.max_failures));
    // Work bound before anything is enumerated: sum_k C(n, k) sets, each a few NLP solves.
    double count = 0, binom = 1;
    for (int k = 1; k <= c.max_failures; ++k) count += (binom = binom * (n - k + 1) / k);
    if (count > kMaxFailureSets)
      throw BadInput("--max-failures " + std::to_string(c.max_failures) + " on " + std::to_string(n) + " rotors gives " +
                     std::to_string(static_cast<long long>(count)) + " failure sets; the limit is " +
                     std::to_string(kMaxFailureSets) + " (use a smaller --max-failures or --failed)");
    sets = ftmr::equilibrium::failure_sets(n, c.max_failures);
  }
  ftmr::equilibrium::HoverAfterFailureOptions o;
  o.max_rate = c.max_rate;
  o.max_orbit_radius = c.max_orbit_radius;
  o.robustness.position_error = c.position_error_mm * 1e-3;
  o.robustness.axis_error = ftmr::deg_to_rad(c.axis_error_deg);
  o.yaw_damping_points = c.yaw_damping_points;
  o.yaw_damping_range = c.yaw_damping_range;

  std::cerr << kProg << ": " << sets.size() << " failure set(s) of " << airframe.name << "...\n";
  const auto report = ftmr::equilibrium::hover_after_failure(airframe, sets, o);
  const std::string json = ftmr::io::hover_after_failure_json(report, c.airframe);
  if (!c.out_dir.empty()) {
    ftmr::io::ensure_directory(c.out_dir, "--out");  // only once the study succeeded
    const std::string path = c.out_dir + "/hover.json";
    ftmr::io::write_file_atomic(path, json);
    std::cerr << "wrote " << path << "\n";
  }
  ftmr::io::write_stdout(c.json_out ? json : ftmr::io::hover_after_failure_text(report, c.airframe));
  return ftmr::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "After losing rotors, can the vehicle still hover? For every failure set: full attitude control "
      "(positive-kernel LP), still hover (constant attitude, zero torque, |f| = m g), spinning hover "
      "(steady spin about a world-vertical axis; margin maximised over the whole family by Ipopt and "
      "NLopt, cross-checked) or none, with the saturation margin min_i min(F_i - F_min, F_max - F_i) in N "
      "of rotor thrust. Every spinning result says what sets its margin (\"spin set by\", JSON decided_by): "
      "the vehicle, or the cap --max-rate / --max-orbit-radius, in which case the figure is the cap's value "
      "(typical without yaw damping: the margin grows with the spin rate). Details: docs/hover-verdicts.md."};
  Cli c;
  app.add_option("--airframe", c.airframe, "airframe TOML file (e.g. data/airframes/hexacopter_paper.toml)")->required();
  app.add_option("--failed", c.failed, "one failure set, 1-based comma-separated rotors (e.g. 2,5)");
  app.add_option("--max-failures", c.max_failures, "without --failed: every set of 1..K rotors (2 adds every pair)")
      ->capture_default_str();
  app.add_option("--max-rate", c.max_rate, "cap on the spin (yaw) rate of a spinning hover [rad/s]")->capture_default_str();
  app.add_option("--max-orbit-radius", c.max_orbit_radius, "cap on the orbit radius of a spinning hover [m]")
      ->capture_default_str();
  app.add_option("--position-error-mm", c.position_error_mm,
                 "robustness of controllable / still verdicts: each coordinate of each rotor position may be off by "
                 "+- this [mm]; the worst-case still margin over the box is certified (lower bound) and a verdict not "
                 "guaranteed in it is labelled fragile (docs/verdict-robustness.md)")
      ->capture_default_str();
  app.add_option("--axis-error-deg", c.axis_error_deg,
                 "robustness: each rotor axis may tilt by +- this in each of two perpendicular planes [deg]")
      ->capture_default_str();
  app.add_option("--yaw-damping-points", c.yaw_damping_points,
                 "airframes without any yaw damping (drag_yaw = 0, no rotor drag), verdict spinning or none: "
                 "repeat the spinning search at this many body yaw dampings k_r on [0, range x k_ref] and find "
                 "the least k_r with a spinning hover (min_yaw_damping_N_m_s, yaw_damping_sweep); 0 = off")
      ->capture_default_str();
  app.add_option("--yaw-damping-range", c.yaw_damping_range,
                 "upper end of that sweep in units of k_ref = m g max_i |yaw torque per N of rotor i| / max-rate "
                 "[N m s/rad]")
      ->capture_default_str();
  app.add_flag("--json", c.json_out, "print one JSON object on stdout");
  app.add_option("--out", c.out_dir, "also write the JSON to DIR/hover.json (atomically)");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
