// verify-envelope: recovery envelope of a quadrotor after the complete loss of one rotor - per
// cell (phi0, theta0) and controller (PD / SMC / BSC): certified by the planner's eq. (29) (minimal
// certified ASMP horizon) and/or recovered in closed-loop simulation, with the max attitude error
// and the saturation time and excess (issue 10; docs/envelope.md).
// Library call: ftmr::run_envelope (scenario/envelope.hpp); output: io/envelope_io.hpp.
//
// stdout: a text summary, or ONE JSON object with --json (never NaN: null + reason; no
// wall-clock figure, so two runs are byte-identical); stderr: progress with an ETA, and the
// elapsed time (and --timings FILE: the same as JSON); --out DIR: the shard file envelope_shard_K_of_N.jsonl (combined by ftmr-merge),
// and for an unsharded run also envelope.json, envelope.csv and envelope_<law>.svg heat maps.
// --shard K/N runs the cases with index % N == K (0 <= K < N).
// Exit codes: 0 ok, 2 bad input (flag, airframe), 1 run-time failure.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "ftmr/io/cli.hpp"
#include "ftmr/io/envelope_io.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/timings.hpp"
#include "ftmr/scenario/envelope.hpp"

namespace {

constexpr const char* kProg = "verify-envelope";

struct Cli {
  ftmr::io::EnvelopeArgs a;
  std::string out;
  bool json = false;
  int threads = 1;
  std::string timings;
};

/// "m:ss" of a duration in seconds.
std::string clock_text(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

int run(const Cli& c) {
  using ftmr::io::BadInput;
  if (c.threads < 1 || c.threads > ftmr::io::kMaxThreads)
    throw BadInput("--threads: expected 1.." + std::to_string(ftmr::io::kMaxThreads) + ", got " + std::to_string(c.threads));
  const ftmr::Airframe airframe = ftmr::io::load_airframe_arg(c.a.airframe, "--airframe");
  const ftmr::EnvelopeOptions opt = ftmr::io::envelope_options_from_args(c.a, airframe);
  if (const std::string over = ftmr::envelope_work_violation(opt, {}, ftmr::io::envelope_key_names()); !over.empty())
    throw BadInput(over);
  const ftmr::EnvelopeReport layout = [&] {
    try {
      return ftmr::envelope_layout(airframe, opt);  // the vehicle and the candidates, before any output
    } catch (const std::invalid_argument& e) {
      throw BadInput(std::string("--airframe / --failed-rotor / --phi-pe: ") + e.what());
    }
  }();
  if (!c.out.empty()) ftmr::io::ensure_directory(c.out, "--out");

  const ftmr::io::EnvelopeSource src{c.a.airframe, airframe.name};
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  double last_print = -1;
  bool final_printed = false;
  ftmr::EnvelopeHooks hooks;
  hooks.threads = c.threads;
  hooks.progress = [&](long done, long total) {
    const double t = elapsed();
    if (done < total && t - last_print < 2.0) return;
    if (done >= total && final_printed) return;
    final_printed = done >= total;
    last_print = t;
    const double eta = done > 0 ? t / static_cast<double>(done) * static_cast<double>(total - done) : -1;
    std::cerr << kProg << ": " << done << "/" << total << " cases (" << (total ? done * 100 / total : 100)
              << " %), elapsed " << clock_text(t) << ", ETA " << clock_text(eta) << "\n";
  };
  for (const std::string& line : ftmr::io::envelope_value_lines(opt)) std::cerr << kProg << ": " << line << "\n";
  std::cerr << kProg << ": " << layout.n_phi << " x " << layout.n_theta << " cells, shard " << opt.shard_index << "/"
            << opt.shard_count << ", " << opt.controllers.size() << " controllers x " << layout.phi_pe.size()
            << " phi_PE, " << c.threads << " threads\n";
  const ftmr::EnvelopeReport report = ftmr::run_envelope(airframe, opt, hooks);
  const double wall = elapsed();
  std::cerr << kProg << ": " << report.cases.size() << " cases in " << wall << " s ("
            << (wall > 0 ? static_cast<double>(report.cases.size()) / wall : 0.0) << " cells/s on " << c.threads
            << " threads)\n";
  if (!c.out.empty()) {
    std::vector<std::string> notes;
    for (const auto& p : ftmr::io::write_envelope_files(c.out, report, src, &notes))
      std::cerr << "wrote " << p.string() << "\n";
    for (const std::string& n : notes) std::cerr << kProg << ": " << n << "\n";
  }
  if (!c.timings.empty()) {
    ftmr::io::write_timings(c.timings, {kProg, wall, c.threads, opt.shard_index, opt.shard_count,
                                        static_cast<long>(report.cases.size())});
    std::cerr << "wrote " << c.timings << "\n";
  }
  if (report.status == ftmr::EnvelopeStatus::kCertifiedButFailed) std::cerr << kProg << ": WARNING: " << report.message << "\n";
  ftmr::io::write_stdout(c.json ? ftmr::io::envelope_json(report, src) : ftmr::io::envelope_text(report, src));
  return ftmr::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Recovery envelope after the loss of one rotor: certified (eq. (29)) vs simulated, per controller"};
  Cli c;
  auto& a = c.a;
  app.add_option("--airframe", a.airframe, "airframe TOML (a '+' or X quadrotor)")->required();
  app.add_option("--failed-rotor", a.failed_rotor, "the lost rotor (1-based; the paper's R4 = 4)")->required();
  app.add_option("--phi0-range", a.phi0_range_deg, "LO HI: initial roll range (deg, |.| < 90)")->required()->expected(2);
  app.add_option("--theta0-range", a.theta0_range_deg, "LO HI: initial pitch range (deg, |.| < 90)")->required()->expected(2);
  app.add_option("--step", a.step_deg, "grid step of both axes (deg, > 0)")->required();
  app.add_option("--controller", a.controller, "PD | SMC | BSC | all")->capture_default_str();
  app.add_option("--setup", a.setup,
                 "ftmr: every vehicle value computed for this airframe and rotor (optimal phi_PE, limit-aware "
                 "allocation, the authors' tanh SMC, BSC filter 10 x the PE spin rate) | paper: phi_PE 40 deg, "
                 "unclipped allocation, paper gains, BSC filter 100 rad/s; the flags below override")
      ->capture_default_str();
  app.add_option("--phi-pe", a.phi_pe,
                 "phi_PE candidates (deg; per cell the best is reported) | paper (40 deg) | optimal (Remark 4 "
                 "optimum of this airframe and rotor). Default: the setup's")
      ->expected(1, 64);
  app.add_option("--thrust-allocation", a.thrust_allocation,
                 "NDI command outside the rotor limits: unclipped (the paper's: the plant clips each rotor) | "
                 "limit_aware (thrusts within [0, F_max] closest to the commanded accelerations) | derived. "
                 "Default: the setup's");
  app.add_option("--bsc-filter", a.bsc_filter,
                 "BSC command-filter bandwidth: spin_scaled (10 x the fastest candidate's PE spin rate) | code "
                 "(100 rad/s, authors' code A8) | RAD_S. Default: the setup's");
  app.add_option("--shard", a.shard, "K/N: run the cases with index % N == K (0 <= K < N)")->capture_default_str();
  app.add_option("--out", c.out, "directory for the shard file (and, unsharded, JSON, CSV, SVG heat maps)");
  app.add_flag("--json", c.json, "one JSON object on stdout (default: a text summary)");
  app.add_option("--timings", c.timings, "write the wall-clock figures (JSON: wall_s, cells/s) to this file (never in --json)");
  app.add_option("--threads", c.threads, "worker threads (results do not depend on it)")->capture_default_str();
  app.add_option("--gains", a.gains,
                 "paper (Table 2 / A.6) | code (authors' SMC surface + tanh). Default: the setup's (ftmr: code)");
  app.add_option("--dt", a.dt, "simulation step (s, > 0; default 0.01 as scenario I-2)");
  app.add_option("--duration", a.duration, "simulated time per run (s, > 0; default 15 as scenario I-2)");
  app.add_option("--pe-tolerance", a.pe_tolerance_deg,
                 "recovered if |phi - phi_PE| + |theta| <= this at the end (deg, > 0; default 5.73 = 0.1 rad)");
  app.add_option("--rates", a.rates_deg_s, "P Q R: initial body rates of every cell (deg/s, paper frame)")->expected(3);
  app.add_option("--vz0", a.vz0, "initial vertical speed of every cell (m/s, up)");
  app.add_option("--uncertainty-mass", a.uncertainty_mass,
                 "fraction f: the true mass of each draw is m (1 + d), d ~ U[-f, f] (0..0.5; needs --draws)");
  app.add_option("--uncertainty-inertia", a.uncertainty_inertia, "fraction: the same for the inertia matrix");
  app.add_option("--uncertainty-thrust", a.uncertainty_thrust,
                 "fraction: the same for every rotor's thrust limit F_max (command_max)");
  app.add_option("--draws", a.draws,
                 "true vehicles per cell (1..1000); planner, certificate and FTC keep the nominal model; a cell is "
                 "certified / recovered only if it is for every draw, its figures are the worst draw's");
  app.add_option("--seed", a.seed, "seed of the draws (each drawn from seed, cell index and draw index; default 1)")
      ->check(ftmr::io::seed_text(64));
  app.add_flag("--replan", a.replan, "Algorithm 1 eps_2 re-planning during the flight (default: fly the first ASMP)");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
