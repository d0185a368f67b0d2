#pragma once
// Time-series recorder for a Simulator run and its CSV writer.
//
// One row per record() call after a step: the time t and state x(t) at the END of the step, and
// the commanded / applied rotor values and saturation excess of the step that ended at t
// (held over [t - dt, t]). CSV columns (header row, units in the names):
//   t_s, x_m, y_m, z_m, vx_mps, vy_mps, vz_mps, phi_rad, theta_rad, psi_rad,
//   p_radps, q_radps, r_radps, cmd_0<U>..cmd_{n-1}<U>, applied_0<U>..applied_{n-1}<U>, excess<U>
// Command columns are in the airframe's command units (N for the quadrotor preset, % PWM for the
// hexacopter); <U> is "_" + command_unit (e.g. cmd_0_N) when a unit is given, else empty.
#include <cstddef>
#include <string>
#include <vector>

#include "ftmr/core/eigen_types.hpp"
#include "ftmr/core/state.hpp"

namespace ftmr {

class Simulator;

struct Sample {
  double t = 0.0;              ///< s
  State x = State::Zero();     ///< state at t (core/state.hpp)
  RotorVec commanded;          ///< pre-clip command of the step ending at t
  RotorVec applied;            ///< applied rotor values of that step
  double excess = 0.0;         ///< saturation excess of that step (command units)
};

class Recorder {
 public:
  /// Records num_rotors-wide samples; reserves `capacity` samples up front. `command_unit` names
  /// the airframe's command unit in the CSV header (e.g. "N", "pct"; empty = not stated). Throws
  /// std::invalid_argument unless 1 <= num_rotors <= kMaxRotors and command_unit holds only
  /// letters, digits, '_', '%' or '/'.
  explicit Recorder(int num_rotors, std::size_t capacity = 0, std::string command_unit = "");

  /// Reserve room for `capacity` samples (record() does not allocate while size() < capacity).
  void reserve(std::size_t capacity) { samples_.reserve(capacity); }
  /// Appends time, state and last-step records of `sim`. Throws std::invalid_argument if the
  /// rotor count differs; allocates only when size() == capacity().
  void record(const Simulator& sim);
  /// Appends one sample. Throws std::invalid_argument if a rotor vector has the wrong size.
  void record(double t, const State& x, const RotorVec& commanded, const RotorVec& applied, double excess);
  void clear() noexcept { samples_.clear(); }

  int num_rotors() const noexcept { return num_rotors_; }
  const std::string& command_unit() const noexcept { return command_unit_; }
  std::size_t size() const noexcept { return samples_.size(); }
  std::size_t capacity() const noexcept { return samples_.capacity(); }
  const std::vector<Sample>& samples() const noexcept { return samples_; }

  /// Saturation time (s) of a fixed-step run: dt times the number of samples with excess > 0.
  double saturation_time(double dt) const noexcept;
  /// Largest recorded excess (command units), 0 if empty.
  double max_excess() const noexcept;

  /// CSV header line (no newline) for n rotors and a command unit (see file comment).
  static std::string csv_header(int num_rotors, const std::string& command_unit = "");
  /// Writes header + one row per sample (17 significant digits) to `path` + ".tmp", then
  /// renames it to `path`. Throws std::runtime_error naming the path if it cannot be written.
  void write_csv(const std::string& path) const;

 private:
  int num_rotors_;
  std::string command_unit_;
  std::vector<Sample> samples_;
};

}  // namespace ftmr
