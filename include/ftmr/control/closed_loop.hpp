#pragma once
// Closed-loop runner (offline tool): Simulator (sim module) + NDI FTC + a reference source.
//
// Loop, for k = 0, 1, ..., N = round(duration / dt), t_k = k dt:
//   x_k   = simulator state at t_k (frame B)
//   ref_k = reference(t_k, x_k)                   (frame P, planner/reference.hpp)
//   e_k   = [phi_d - phi, theta_d - theta, z_d - z] (P-frame Euler angles)
//   metrics and crash check on (t_k, e_k)          (sample k; k = 0 is the initial error)
//   if hooks.stop(t_k, x_k) returns true: the run ends at sample k (stopped_early)
//   if k < N: u = NdiFtc::compute(x_k, ref_k, dt); rotor command = commanded thrust / k_i;
//             simulator step (clipping to [command_min, command_max], failed rotors give 0)
// Rotor `failed_rotor` fails at t_fail. The FTC runs from t = 0 and always commands 0 N to the
// lost rotor, so a run with t_fail > 0 differs from t_fail = 0 only if the reference source
// uses it (no healthy pre-failure controller is implemented).
//
// Metrics over the samples with metrics_start <= t_k <= metrics_end (docs/authors-code.md
// A3 and A12, data/reference/README.md metric definitions):
//   rmse_attitude  = sqrt(mean_k (e_phi^2 + e_theta^2))                   rad
//   max_attitude_error = max_k (|e_phi| + |e_theta|)  (1-norm, includes t = 0)   rad
//   max_altitude_error = max_k |e_z|                                        m
//   sat_excess_max = max over steps of the simulator's pre-clip excess (healthy rotors),
//                    converted to N (times the thrust coefficient)          N
//   sat_time       = dt * #steps with excess > excess_threshold             s
// A step k -> k+1 belongs to the window if t_k is in the window.
// Crash: |phi| >= crash_angle or |theta| >= crash_angle, or z <= ground_z, at a sample.
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/airframe.hpp"
#include "ftmr/core/state.hpp"
#include "ftmr/planner/reference.hpp"

namespace ftmr {

class Recorder;

struct ClosedLoopOptions {
  double duration = 5.0;     ///< s, simulated time; > 0
  double dt = 1e-3;          ///< s, simulator and controller step (authors' code: 1 ms, docs/authors-code.md A11); > 0
  int failed_rotor = 3;      ///< airframe rotor index that fails (paper: R4 = index 3)
  double t_fail = 0.0;       ///< s, failure time; >= 0
  double metrics_start = 0.0;  ///< s, window start; >= 0
  double metrics_end = std::numeric_limits<double>::infinity();  ///< s, window end; > start
  /// N, a step counts as saturated if its excess is > this (1e-9 N ignores the round-off at the
  /// 0 N bound of level three-rotor hover; data/reference/README.md caveats); >= 0
  double excess_threshold = 1e-9;
  double crash_angle = 1.5707963267948966;  ///< rad, |phi| or |theta| limit (90 deg); > 0
  double ground_z = 0.0;                    ///< m, crash if z <= ground_z
  bool stop_on_crash = true;                ///< stop the run at the first crash sample
  /// If set, the FTC uses this model instead of quad_fault_model(airframe, failed_rotor)
  /// (model-mismatch / robustness studies); the plant always uses the airframe. Its
  /// airframe_rotor must map R4 to failed_rotor.
  std::optional<QuadFaultModel> controller_model;

  bool IsValid(std::string* why) const;
};

/// Reference source: (t [s], x [frame B]) -> reference in P. Called once per sample.
using ReferenceFn = std::function<AttitudeReference(double t, const State& x)>;

/// A reference that returns `ref` at all times.
ReferenceFn constant_reference(const AttitudeReference& ref);

/// One step as seen by an observer (after the simulator step).
struct ClosedLoopStep {
  double t = 0;                 ///< s, start of the step
  const State* x = nullptr;     ///< state at t
  const AttitudeReference* ref = nullptr;
  const NdiOutput* control = nullptr;
  double excess_N = 0;          ///< pre-clip excess of this step, N
};

struct ClosedLoopHooks {
  /// Called after every step (not allocation-free if the callable allocates).
  std::function<void(const ClosedLoopStep&)> on_step;
  /// If set, Recorder::record(sim) after every step (reserve capacity to avoid allocation).
  Recorder* recorder = nullptr;
  /// If set, called at every sample t_k (after reference(t_k, x_k), the metrics and the crash
  /// check of that sample); returning true ends the run at t_k, exactly as a run with duration
  /// t_k would end (no further controller/simulator step; report.stopped_early = true).
  std::function<bool(double t, const State& x)> stop;
};

enum class ClosedLoopStatus {
  kCompleted,          ///< ran for the whole duration without crash
  kCrashed,            ///< a crash condition was met (see crash_* fields)
  kControllerFailed,   ///< the NDI reported singular/invalid input (hover fallback applied);
                       ///< the run continued; count in controller_fail_steps
  kSimulatorRejected,  ///< the simulator rejected a command (non-finite); run stopped
};
const char* to_string(ClosedLoopStatus s) noexcept;

struct [[nodiscard]] ClosedLoopReport {
  ClosedLoopStatus status = ClosedLoopStatus::kCompleted;
  std::string message;
  double rmse_attitude_rad = 0;
  double max_attitude_error_rad = 0;
  double max_altitude_error_m = 0;
  double sat_excess_max_N = 0;
  double sat_time_s = 0;
  bool crash_attitude = false;
  bool crash_ground = false;
  std::optional<double> crash_time_s;  ///< s, first crash sample (empty if none)
  double t_end_s = 0;                  ///< s, time of the last sample
  bool stopped_early = false;          ///< hooks.stop ended the run before `duration`
  long steps = 0;                      ///< simulator steps taken
  long window_samples = 0;             ///< samples inside the metrics window
  long controller_fail_steps = 0;      ///< steps where NdiFtc::compute() was not kOk
  State final_state = State::Zero();
  explicit operator bool() const noexcept { return status == ClosedLoopStatus::kCompleted; }
};

/// Runs the loop above on `airframe` (mapped to the paper frame by quad_fault_model() with
/// `options.failed_rotor`) from x0 at t = 0. Throws std::invalid_argument for bad options, an
/// airframe the simulator or quad_fault_model() rejects (message names the key), or an empty
/// reference function.
ClosedLoopReport run_closed_loop(const Airframe& airframe, const NdiFtcOptions& controller,
                                 const State& x0, const ReferenceFn& reference,
                                 const ClosedLoopOptions& options = ClosedLoopOptions{},
                                 const ClosedLoopHooks& hooks = ClosedLoopHooks{});

/// The same with `plant` = quad_fault_model(airframe, options.failed_rotor) already computed by
/// the caller (a sweep computes it once per vehicle, not per run: its phi_PE range bisection
/// costs as much as a few hundred steps). Throws std::invalid_argument if plant maps R4 to
/// another rotor than options.failed_rotor.
ClosedLoopReport run_closed_loop(const Airframe& airframe, const QuadFaultModelResult& plant,
                                 const NdiFtcOptions& controller, const State& x0, const ReferenceFn& reference,
                                 const ClosedLoopOptions& options = ClosedLoopOptions{},
                                 const ClosedLoopHooks& hooks = ClosedLoopHooks{});

}  // namespace ftmr
