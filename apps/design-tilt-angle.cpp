// design-tilt-angle: choose the uniform rotor tilt of a multirotor for single-rotor-failure
// tolerance (Giribet et al., Sec. III, Example 2, Figs. 4-6; corrections in docs/papers.md H1-H12).
//
// theta = 90 deg is the vertical rotor (tilt from vertical = 90 deg - theta). For every theta of
// the grid and each single failure: min thrust v_min (Lemma 3/4) [N], worst-case effort f
// (Fig. 4) [command units], positive-kernel margin (Theorem 2), thrust loss 1 - sin theta, and
// the torque ball attainable at hover [N m]. Recommends the theta minimising the failure-case
// v_min (branch adjacent to 90 deg), the theta minimising f, and the design angle (closest to
// 90 deg with v_min <= m g after any single failure). Library call: analysis::design_tilt.
//
// stdout: a table, or one JSON object with --json; stderr: progress. CSV and SVG in --out.
// --airframes F...: each airframe studied alone, one JSON object (table) per airframe; --shard K/N
// studies those with index % N == K and writes tilt_shard_K_of_N.jsonl to --out (ftmr-merge
// combines the shards into this output; docs/sharding.md). --timings FILE: the wall clock.
// Exit codes: 0 ok, 2 bad input (flag or airframe file), 1 run-time failure.
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ftmr/analysis/tilt_design.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/io/tilt_design_io.hpp"
#include "ftmr/io/timings.hpp"

namespace {

constexpr const char* kProg = "design-tilt-angle";

struct Cli {
  ftmr::io::TiltDesignRequest req;
  double qmax = 0.01;
  std::string failed = "all";
  bool torque_plus_thrust = false;
  std::string out;
  bool plot = false;
  bool json = false;
  std::vector<std::string> airframes;  ///< --airframes: the list mode
  std::string shard = "0/1";
  std::string timings;
};

/// The options of the study for `airframe` (the flags were checked in degrees before); `flag`
/// names the airframe in a --failed error of a list run ("" for the single --airframe).
ftmr::analysis::TiltDesignOptions study_options(const Cli& c, const ftmr::Airframe& airframe, const std::string& flag) {
  const auto& r = c.req;
  ftmr::analysis::TiltDesignOptions o;
  o.sweep.theta_min = ftmr::deg_to_rad(r.theta_min_deg);
  o.sweep.theta_max = ftmr::deg_to_rad(r.theta_max_deg);
  o.sweep.theta_step = ftmr::deg_to_rad(r.step_deg);
  o.sweep.q_max = c.qmax;
  if (c.failed != "all") {
    const std::string name = flag.empty() ? "--failed" : "--failed (" + flag + ")";
    const std::vector<int> rotors = ftmr::io::rotors_from_cli(c.failed, airframe.num_rotors(), name);
    if (rotors.size() != 1)  // the worst-case torque f(theta) is defined for one lost rotor
      throw ftmr::io::BadInput(name + ": expected 'all' or one rotor number (the tilt design evaluates one failure "
                               "at a time; use hover-after-failure --failed for sets), got \"" + c.failed + "\"");
    o.sweep.failed_rotor = rotors.front();
  }
  o.torque_plus_thrust = c.torque_plus_thrust;
  return o;
}

void progress(std::string_view line) { std::cerr << kProg << ": " << line << "\n"; }

/// design-tilt-angle --airframes F...: case i = airframe i (docs/sharding.md).
int run_list(const Cli& c) {
  using ftmr::io::BadInput;
  if (c.plot) throw BadInput("--plot: expected a single --airframe (a list run writes no curves or plots)");
  int k = 0, n = 1;
  ftmr::io::parse_shard_arg(c.shard, "--shard", &k, &n);
  std::vector<ftmr::Airframe> frames;
  std::vector<ftmr::analysis::TiltDesignOptions> opts;
  for (size_t i = 0; i < c.airframes.size(); ++i) {
    const std::string flag = "--airframes[" + std::to_string(i) + "]";
    frames.push_back(ftmr::io::load_airframe_arg(c.airframes[i], flag));
    opts.push_back(study_options(c, frames.back(), flag));
  }
  if (!c.out.empty()) ftmr::io::ensure_directory(c.out, "--out");
  const ftmr::io::WallClock clock;
  std::vector<ftmr::io::TiltListPiece> pieces;
  for (size_t i = static_cast<size_t>(k); i < frames.size(); i += static_cast<size_t>(n)) {
    std::cerr << kProg << ": airframe " << i << ": " << c.airframes[i] << "\n";
    const auto report = ftmr::analysis::design_tilt(frames[i], opts[i], progress);
    ftmr::io::TiltDesignRequest req = c.req;
    req.airframe_file = c.airframes[i];
    pieces.push_back({static_cast<long>(i), c.airframes[i], ftmr::io::tilt_design_json(report, frames[i], req),
                      ftmr::io::tilt_design_table(report, frames[i])});
  }
  const double wall = clock.seconds();
  std::cerr << kProg << ": " << pieces.size() << " airframes in " << wall << " s\n";
  if (!c.out.empty()) {
    const std::filesystem::path dir(c.out);
    const std::string request =
        ftmr::io::tilt_request_json(c.req, c.airframes, c.qmax, c.failed, c.torque_plus_thrust);
    const auto f = dir / ftmr::io::shard_file_name("tilt", k, n);
    ftmr::io::write_file_atomic(f, ftmr::io::tilt_shard_jsonl(request, static_cast<long>(frames.size()), k, n, pieces));
    std::cerr << kProg << ": wrote " << f.string() << "\n";
    if (n == 1) {
      ftmr::io::write_file_atomic(dir / "tilt_sweeps.json", ftmr::io::tilt_list_json(pieces));
      std::cerr << kProg << ": wrote " << (dir / "tilt_sweeps.json").string() << "\n";
    }
  }
  if (!c.timings.empty())
    ftmr::io::write_timings(c.timings, {kProg, wall, 1, k, n, static_cast<long>(pieces.size())});
  ftmr::io::write_stdout(c.json ? ftmr::io::tilt_list_json(pieces) : ftmr::io::tilt_list_text(pieces));
  return ftmr::io::kExitOk;
}

int run(const Cli& c) {
  using ftmr::io::BadInput;
  if (c.plot && c.out.empty()) throw BadInput("--plot: requires --out DIR (the SVG files are written there)");
  const auto& r = c.req;
  // Flag-level checks in degrees (the library re-validates in radians, naming its fields).
  auto bad = [](const std::string& flag, const std::string& cond, double got) {
    throw BadInput(flag + ": expected " + cond + ", got " + std::to_string(got));
  };
  if (!(c.qmax > 0) || !std::isfinite(c.qmax)) bad("--qmax", "a finite torque bound > 0 N m", c.qmax);
  if (!(r.theta_min_deg > 0 && r.theta_min_deg < 180)) bad("--theta-min", "an angle in (0, 180) deg", r.theta_min_deg);
  if (!(r.theta_max_deg > 0 && r.theta_max_deg < 180)) bad("--theta-max", "an angle in (0, 180) deg", r.theta_max_deg);
  if (!(r.theta_min_deg < r.theta_max_deg)) bad("--theta-min", "a value < --theta-max", r.theta_min_deg);
  if (!(r.step_deg > 0) || !std::isfinite(r.step_deg)) bad("--step", "a step > 0 deg", r.step_deg);
  if (r.step_deg > r.theta_max_deg - r.theta_min_deg) bad("--step", "a step <= theta-max - theta-min", r.step_deg);
  if ((r.theta_max_deg - r.theta_min_deg) / r.step_deg > 1e5) bad("--step", "at most 1e5 grid points", r.step_deg);
  if (!c.timings.empty()) ftmr::io::check_output_file(c.timings, "--timings");  // before the work
  if (!c.airframes.empty() && !r.airframe_file.empty())
    throw BadInput("--airframes: expected either --airframe F or --airframes F..., got both");
  if (!c.airframes.empty()) return run_list(c);
  if (r.airframe_file.empty()) throw BadInput("--airframe: expected an airframe file (or --airframes F...), got none");
  if (c.shard != "0/1") throw BadInput("--shard: expected --airframes F... (a list of airframes to shard), got one --airframe");

  const ftmr::Airframe airframe = ftmr::io::load_airframe_arg(r.airframe_file, "--airframe");
  const ftmr::analysis::TiltDesignOptions o = study_options(c, airframe, "");
  if (!c.out.empty()) ftmr::io::ensure_directory(c.out, "--out");

  const ftmr::io::WallClock clock;
  const auto report = ftmr::analysis::design_tilt(airframe, o, progress);
  const double wall = clock.seconds();
  std::cerr << kProg << ": done in " << wall << " s\n";
  if (!c.timings.empty()) ftmr::io::write_timings(c.timings, {kProg, wall, 1, 0, 1, -1});

  if (!c.out.empty()) {
    const std::filesystem::path dir(c.out);
    ftmr::io::write_file_atomic(dir / "curves.csv", ftmr::io::tilt_design_csv(report, airframe));
    std::cerr << kProg << ": wrote " << (dir / "curves.csv").string() << "\n";
    if (c.plot)
      for (const auto& p : ftmr::io::write_tilt_design_plots(dir, report, airframe)) {
        if (p.report) std::cerr << kProg << ": wrote " << (dir / p.file).string() << "\n";
        else std::cerr << kProg << ": --plot: " << p.file << " not written (" << to_string(p.report.status) << ": "
                       << p.report.message << ")\n";
      }
  }
  ftmr::io::write_stdout(c.json ? ftmr::io::tilt_design_json(report, airframe, c.req)
                                : ftmr::io::tilt_design_table(report, airframe));
  return ftmr::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Choose the uniform rotor tilt for single-rotor-failure tolerance (Giribet et al.): sweeps theta, reports\n"
      "min thrust (Lemma 3/4), worst-case effort f, positive-kernel margin, thrust loss and the attainable torque\n"
      "ball, and recommends angles. theta = 90 deg is the vertical rotor."};
  Cli c;
  app.add_option("--airframe", c.req.airframe_file, "Airframe TOML file (e.g. data/airframes/hexacopter_paper.toml)");
  app.add_option("--airframes", c.airframes,
                 "A list of airframe files, each studied alone (instead of --airframe): one JSON object / table per "
                 "airframe; shards with --shard")
      ->expected(1, 100000);
  app.add_option("--shard", c.shard, "K/N with --airframes: study the airframes with index % N == K; with --out the "
                                     "shard file tilt_shard_K_of_N.jsonl (ftmr-merge combines the shards)")
      ->capture_default_str();
  app.add_option("--timings", c.timings, "write the wall-clock figures (JSON) to this file (never in --json)");
  app.add_option("--qmax", c.qmax, "Torque bound q_max to allocate after a failure [N m]")->capture_default_str();
  app.add_option("--failed", c.failed, "Failed rotor: 'all' or a 1-based rotor number as in the paper")
      ->capture_default_str();
  app.add_option("--theta-min", c.req.theta_min_deg, "Smallest tilt theta [deg]")->capture_default_str();
  app.add_option("--theta-max", c.req.theta_max_deg, "Largest tilt theta [deg]")->capture_default_str();
  app.add_option("--step", c.req.step_deg, "Grid step of theta [deg]")->capture_default_str();
  app.add_flag("--torque-plus-thrust", c.torque_plus_thrust,
               "f(theta) with the vertical thrust fixed to m g as well (extension; default: torque only, Fig. 4)");
  app.add_option("--out", c.out, "Directory for curves.csv (and SVG plots with --plot); created if missing");
  app.add_flag("--plot", c.plot, "Write SVG plots with gnuplot into --out");
  app.add_flag("--json", c.json, "Print one JSON object on stdout instead of the table");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
