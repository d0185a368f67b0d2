#include "ftmr/control/closed_loop.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftmr/sim/recorder.hpp"
#include "ftmr/sim/simulator.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

bool fail(std::string* why, const char* key, const char* expected, double got) {
  if (why) {
    std::ostringstream s;
    s << key << ": expected " << expected << ", got " << got;
    *why = s.str();
  }
  return false;
}

}  // namespace

bool ClosedLoopOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(duration) && duration > 0)) return fail(why, "duration", "finite and > 0 (s)", duration);
  if (!(std::isfinite(dt) && dt > 0)) return fail(why, "dt", "finite and > 0 (s)", dt);
  if (dt > duration) return fail(why, "dt", "<= duration (s)", dt);
  if (failed_rotor < 0 || failed_rotor >= 4)
    return fail(why, "failed_rotor", "0 <= index < 4", failed_rotor);
  if (!(std::isfinite(t_fail) && t_fail >= 0)) return fail(why, "t_fail", "finite and >= 0 (s)", t_fail);
  if (!(std::isfinite(metrics_start) && metrics_start >= 0))
    return fail(why, "metrics_start", "finite and >= 0 (s)", metrics_start);
  if (!(metrics_end > metrics_start)) return fail(why, "metrics_end", "> metrics_start (s)", metrics_end);
  if (!(std::isfinite(excess_threshold) && excess_threshold >= 0))
    return fail(why, "excess_threshold", "finite and >= 0 (N)", excess_threshold);
  if (!(std::isfinite(crash_angle) && crash_angle > 0))
    return fail(why, "crash_angle", "finite and > 0 (rad)", crash_angle);
  if (!std::isfinite(ground_z)) return fail(why, "ground_z", "finite (m)", ground_z);
  return true;
}

ReferenceFn constant_reference(const AttitudeReference& ref) {
  return [ref](double, const State&) { return ref; };
}

const char* to_string(ClosedLoopStatus s) noexcept {
  switch (s) {
    case ClosedLoopStatus::kCompleted: return "completed";
    case ClosedLoopStatus::kCrashed: return "crashed";
    case ClosedLoopStatus::kControllerFailed: return "controller_failed";
    case ClosedLoopStatus::kSimulatorRejected: return "simulator_rejected";
  }
  return "?";
}

ClosedLoopReport run_closed_loop(const Airframe& airframe, const NdiFtcOptions& controller,
                                 const State& x0, const ReferenceFn& reference,
                                 const ClosedLoopOptions& options, const ClosedLoopHooks& hooks) {
  ValidateOrThrow(options, "ClosedLoopOptions");
  return run_closed_loop(airframe, quad_fault_model(airframe, options.failed_rotor), controller, x0, reference,
                         options, hooks);
}

ClosedLoopReport run_closed_loop(const Airframe& airframe, const QuadFaultModelResult& qm,
                                 const NdiFtcOptions& controller, const State& x0, const ReferenceFn& reference,
                                 const ClosedLoopOptions& options, const ClosedLoopHooks& hooks) {
  ValidateOrThrow(options, "ClosedLoopOptions");
  if (!reference) throw std::invalid_argument("reference: expected a callable, got an empty function");
  if (!x0.allFinite()) throw std::invalid_argument("x0: expected finite state, got a non-finite entry");
  if (qm.status == QuadFaultModelStatus::kOk && qm.model.airframe_rotor[3] != options.failed_rotor)
    throw std::invalid_argument("run_closed_loop: plant model: expected R4 = rotor " +
                                std::to_string(options.failed_rotor) + ", got " +
                                std::to_string(qm.model.airframe_rotor[3]));
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor ||
      qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  if (options.controller_model && options.controller_model->airframe_rotor[3] != options.failed_rotor)
    throw std::invalid_argument("ClosedLoopOptions.controller_model.airframe_rotor[3]: expected failed_rotor = " +
                                std::to_string(options.failed_rotor) + ", got " +
                                std::to_string(options.controller_model->airframe_rotor[3]));
  const QuadFaultModel& ctrl_model = options.controller_model ? *options.controller_model : qm.model;
  NdiFtc ftc(ctrl_model, controller);  // throws for bad gains/model

  SimOptions so;
  so.dt = options.dt;
  Simulator sim(airframe, so);
  sim.inject_failure(rotor_bit(options.failed_rotor), options.t_fail);
  sim.reset(x0, 0.0);
  if (hooks.recorder && hooks.recorder->num_rotors() != sim.num_rotors())
    throw std::invalid_argument("hooks.recorder: expected 4 rotors, got " +
                                std::to_string(hooks.recorder->num_rotors()));

  // Command units per N (quad_fault_model() requires equal thrust coefficients).
  RotorVec k_inv(sim.num_rotors());
  for (int i = 0; i < sim.num_rotors(); ++i)
    k_inv[i] = 1.0 / airframe.rotors[static_cast<size_t>(i)].thrust_coefficient;
  const double k_thrust = airframe.rotors[0].thrust_coefficient;

  ClosedLoopReport rep;
  if (qm.status != QuadFaultModelStatus::kOk) rep.message = "warning: " + qm.message + "; ";
  const long n_steps = std::lround(options.duration / options.dt);
  const double t_lo = options.metrics_start;
  const double t_hi = options.metrics_end;
  const double t_eps = 1e-9 * options.dt;  // window membership tolerance on t_k = k dt
  double sum_sq = 0;
  RotorVec command(sim.num_rotors());
  bool stopped = false;

  for (long k = 0; k <= n_steps && !stopped; ++k) {
    const double t = sim.time();
    const State x = sim.state();  // copy: the step below overwrites sim.state()
    const AttitudeReference ref = reference(t, x);
    const PaperFrameState X = to_paper_frame(qm.model, x);
    const double e_phi = ref.phi - X.phi, e_theta = ref.theta - X.theta, e_z = ref.z - X.z;
    const bool in_window = t >= t_lo - t_eps && t <= t_hi + t_eps;
    if (in_window) {
      ++rep.window_samples;
      sum_sq += e_phi * e_phi + e_theta * e_theta;
      rep.max_attitude_error_rad = std::fmax(rep.max_attitude_error_rad, std::abs(e_phi) + std::abs(e_theta));
      rep.max_altitude_error_m = std::fmax(rep.max_altitude_error_m, std::abs(e_z));
    }
    rep.t_end_s = t;
    // Crash check at the sample (NaN counts as a crash).
    const bool att = !(std::abs(X.phi) < options.crash_angle && std::abs(X.theta) < options.crash_angle);
    const bool gnd = !(X.z > options.ground_z);
    if ((att || gnd) && !rep.crash_time_s) {
      rep.crash_attitude = att;
      rep.crash_ground = gnd;
      rep.crash_time_s = t;
      if (options.stop_on_crash) break;
    }
    if (k == n_steps) break;
    if (hooks.stop && hooks.stop(t, x)) {
      rep.stopped_early = true;
      break;
    }

    const NdiOutput out = ftc.compute(x, ref, options.dt);
    if (!out) ++rep.controller_fail_steps;
    for (int i = 0; i < sim.num_rotors(); ++i) command[i] = out.thrust_airframe[i] * k_inv[i];
    if (!sim.step(command)) {
      rep.status = ClosedLoopStatus::kSimulatorRejected;
      rep.message += "simulator refused the step (non-finite command or state) at t = " + std::to_string(t) + " s";
      stopped = true;
      break;
    }
    ++rep.steps;
    // The plant's clipping, or (limit-aware allocation) the NDI demand the allocation cut.
    const double excess_N = std::fmax(sim.last_excess() * k_thrust, out.demand_excess);
    if (in_window) {
      rep.sat_excess_max_N = std::fmax(rep.sat_excess_max_N, excess_N);
      if (excess_N > options.excess_threshold) rep.sat_time_s += options.dt;
    }
    if (hooks.recorder) {
      // The recorded excess (command units) is the one counted above: the NDI demand the
      // limit-aware allocation cut, when it exceeds the plant's clipping.
      const double plant = sim.last_excess();
      hooks.recorder->record(sim.time(), sim.state(), sim.last_commanded(), sim.last_applied(),
                             out.demand_excess > plant * k_thrust ? out.demand_excess / k_thrust : plant);
    }
    if (hooks.on_step) {
      ClosedLoopStep s;
      s.t = t;
      s.x = &x;
      s.ref = &ref;
      s.control = &out;
      s.excess_N = excess_N;
      hooks.on_step(s);
    }
  }

  rep.rmse_attitude_rad = rep.window_samples > 0 ? std::sqrt(sum_sq / static_cast<double>(rep.window_samples)) : 0.0;
  rep.final_state = sim.state();
  if (rep.status == ClosedLoopStatus::kSimulatorRejected) return rep;
  if (rep.crash_time_s) {
    rep.status = ClosedLoopStatus::kCrashed;
    std::ostringstream s;
    s << "crashed at t = " << *rep.crash_time_s << " s (" << (rep.crash_attitude ? "attitude" : "")
      << (rep.crash_attitude && rep.crash_ground ? ", " : "") << (rep.crash_ground ? "ground" : "") << ")";
    rep.message += s.str();
  } else if (rep.controller_fail_steps > 0) {
    rep.status = ClosedLoopStatus::kControllerFailed;
    rep.message += std::to_string(rep.controller_fail_steps) + " controller steps singular/invalid (hover fallback)";
  } else if (rep.stopped_early) {
    std::ostringstream s;
    s << "completed (stopped by hooks.stop at t = " << rep.t_end_s << " s)";
    rep.message += s.str();
  } else {
    rep.message += "completed";
  }
  return rep;
}

}  // namespace ftmr
