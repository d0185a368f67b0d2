#pragma once
// Fixed-step simulator of a multirotor with rotor failures and command saturation.
//
// Per step of length dt, with the rotor command u held constant over [t, t + dt]:
//   applied_i = 0                                      if rotor i has failed (t >= t_fail,i)
//             = clamp(u_i, command_min_i, command_max_i) otherwise
//   wrench_B  = W applied          (W = effectiveness(airframe), 6 x n, core/effectiveness.hpp)
//   x(t + dt) = rk4_step(plant, x(t), wrench_B, dt)   (sim/dynamics.hpp)
// plus, for an airframe with rotor drag (core/airframe.hpp Rotor::has_drag), the drag wrench of
// sim/rotor_drag.hpp at the rotor speeds of the applied thrusts (held over the step).
// Saturation bookkeeping (as the authors' code, docs/authors-code.md A3: the largest excess of a
// commanded rotor value outside [min, max], before clipping):
//   excess = max over healthy rotors i of max(0, u_i - command_max_i, command_min_i - u_i)
// in command units (N for the quadrotor preset). Saturation time = sum of dt over steps with
// excess > 0. Failed rotors do not count toward the excess (their command has no effect).
#include <array>
#include <string>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"
#include "ftmr/core/state.hpp"
#include "ftmr/sim/dynamics.hpp"

namespace ftmr {

struct SimOptions {
  double dt = 1e-3;  ///< s, fixed RK4 step; must be finite and > 0

  /// True if valid; otherwise false and "<key>: expected ..., got ..." in *why (may be null).
  bool IsValid(std::string* why) const;
};

class Simulator {
 public:
  /// Throws std::invalid_argument if the airframe fails IsValid() or the options fail IsValid().
  /// Initial state zero, time 0, no failures.
  explicit Simulator(const Airframe& airframe, const SimOptions& options = SimOptions{});

  /// Rotors in `rotors` (bit i = rotor i) fail at time t_fail (s) and stay failed. A rotor that
  /// already has an earlier failure time keeps it. A rotor is failed during a step starting at t
  /// if t >= t_fail - 1e-9 dt (so t_fail = k dt takes effect in step k despite round-off).
  /// Throws std::invalid_argument if a bit >= num_rotors() is set or t_fail is not finite.
  void inject_failure(RotorMask rotors, double t_fail);
  /// Removes every injected failure.
  void clear_failures() noexcept;
  /// Rotors failed for a step starting at time t.
  RotorMask failed_at(double t) const noexcept;
  /// Rotors failed for the next step (failed_at(time())).
  RotorMask failed() const noexcept { return failed_at(time()); }

  /// Advances one RK4 step. Returns false, and changes nothing (state, time, last-step records,
  /// saturation totals), if command.size() != num_rotors(), an entry is not finite, or the new
  /// state would not be finite (e.g. at gimbal lock, cos(theta) = 0, where eq. (2) is singular).
  /// No heap allocation, no exceptions.
  bool step(const RotorVec& command) noexcept;

  const State& state() const noexcept { return state_; }
  /// Current time in s (t0 + steps * dt, no accumulated round-off).
  double time() const noexcept { return t0_ + static_cast<double>(steps_) * options_.dt; }
  /// Replaces the state, keeps the time.
  void set_state(const State& x) noexcept { state_ = x; }
  /// Replaces state and time, clears last-step records and saturation totals (failures are kept).
  void reset(const State& x, double t0 = 0.0) noexcept;

  /// Command of the last step before clipping (size num_rotors(); zeros before any step).
  const RotorVec& last_commanded() const noexcept { return last_commanded_; }
  /// Rotor values actually applied in the last step (clipped, 0 for failed rotors).
  const RotorVec& last_applied() const noexcept { return last_applied_; }
  /// Saturation excess of the last step (command units, >= 0), see file comment.
  double last_excess() const noexcept { return last_excess_; }
  /// Body wrench [tau_B; f_B] applied in the last step (N m, N).
  const Vec6& last_wrench() const noexcept { return last_wrench_; }
  /// Since construction / reset(): total time (s) of steps with excess > 0, and the largest excess.
  double saturation_time() const noexcept { return saturation_time_; }
  double max_excess() const noexcept { return max_excess_; }

  int num_rotors() const noexcept { return static_cast<int>(effectiveness_.cols()); }
  const PlantParams& plant() const noexcept { return plant_; }
  const SimOptions& options() const noexcept { return options_; }
  /// Full 6 x n effectiveness matrix of the healthy airframe.
  const WrenchMap& effectiveness() const noexcept { return effectiveness_; }
  const RotorVec& command_min() const noexcept { return command_min_; }
  const RotorVec& command_max() const noexcept { return command_max_; }
  /// Rotor drag constants of the airframe (drag().any false: no rotor drag).
  const RotorDragModel& drag() const noexcept { return drag_; }

 private:
  PlantParams plant_;
  SimOptions options_;
  WrenchMap effectiveness_;
  RotorDragModel drag_;
  RotorVec command_min_, command_max_;
  std::array<double, kMaxRotors> fail_time_{};
  State state_ = State::Zero();
  double t0_ = 0.0;
  long long steps_ = 0;
  RotorVec last_commanded_, last_applied_;
  double last_excess_ = 0.0;
  double saturation_time_ = 0.0;
  double max_excess_ = 0.0;
  Vec6 last_wrench_ = Vec6::Zero();
};

}  // namespace ftmr
