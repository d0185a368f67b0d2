// verify-envelope: recovery envelope of a quadrotor after the complete loss of one rotor - per
// cell (phi0, theta0) and controller (PD / SMC / BSC): certified by the planner's eq. (29) (minimal
// certified ASMP horizon) and/or recovered in closed-loop simulation, with the max attitude error
// and the saturation time and excess (docs/envelope.md).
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
#include "ftmr/io/envelope_cli.hpp"
#include "ftmr/io/envelope_io.hpp"
#include "ftmr/io/output.hpp"
#include "ftmr/io/timings.hpp"
#include "ftmr/scenario/envelope.hpp"
#include "ftmr/sim/step_cost.hpp"

namespace {

constexpr const char* kProg = "verify-envelope";

using Cli = ftmr::io::EnvelopeCli;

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
  if (!c.timings.empty()) ftmr::io::check_output_file(c.timings, "--timings");  // before the work

  const ftmr::io::EnvelopeSource src{c.a.airframe, airframe.name};
  // The simulator's floor, measured in this process on this airframe (bm_sim's loop).
  const ftmr::SimulatorStepCost floor = ftmr::simulator_step_cost(airframe, opt.failed_rotor, opt.dt);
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
  long steps = 0;
  for (const ftmr::EnvelopeCase& cs : report.cases) steps += cs.steps;
  // Per thread: simulated steps / (wall x threads); the floor is 1 / (one Simulator::step).
  const double steps_per_s = wall > 0 ? static_cast<double>(steps) / wall / c.threads : 0.0;
  const double floor_per_s = floor.seconds_per_step > 0 ? 1.0 / floor.seconds_per_step : 0.0;
  const double ratio = floor_per_s > 0 ? steps_per_s / floor_per_s : 0.0;
  std::cerr << kProg << ": " << report.cases.size() << " cases in " << wall << " s ("
            << (wall > 0 ? static_cast<double>(report.cases.size()) / wall : 0.0) << " cells/s on " << c.threads
            << " threads)\n";
  std::cerr << kProg << ": " << steps << " simulated steps, " << steps_per_s
            << " steps/s per thread; Simulator::step alone (measured at start, best of " << floor.repeats << " x "
            << floor.steps << "): " << floor.seconds_per_step * 1e9 << " ns = " << floor_per_s
            << " steps/s; ratio " << ratio << " (>= 0.8: at the simulator's floor)\n";
  if (!c.out.empty()) {
    std::vector<std::string> notes;
    for (const auto& p : ftmr::io::write_envelope_files(c.out, report, src, &notes))
      std::cerr << "wrote " << p.string() << "\n";
    for (const std::string& n : notes) std::cerr << kProg << ": " << n << "\n";
  }
  if (!c.timings.empty()) {
    ftmr::io::write_timings(c.timings, {kProg, wall, c.threads, opt.shard_index, opt.shard_count,
                                        static_cast<long>(report.cases.size()),
                                        ftmr::io::throughput_json(steps, wall, c.threads, floor)});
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
  ftmr::io::add_envelope_flags(app, c);
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
