#include "ftmr/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

}  // namespace

bool SimOptions::IsValid(std::string* why) const {
  if (std::isfinite(dt) && dt > 0) return true;
  if (why) {
    std::ostringstream s;
    s << "dt: expected finite and > 0, got " << dt;
    *why = s.str();
  }
  return false;
}

namespace {

const Airframe& checked(const Airframe& airframe, const SimOptions& options) {
  std::string why;
  if (!IsValid(airframe, &why)) throw std::invalid_argument("Simulator: airframe '" + airframe.name + "': " + why);
  ValidateOrThrow(options, "Simulator: SimOptions");
  return airframe;
}

}  // namespace

Simulator::Simulator(const Airframe& airframe, const SimOptions& options)
    : plant_(checked(airframe, options).body), options_(options), effectiveness_(ftmr::effectiveness(airframe)),
      drag_(make_rotor_drag_model(airframe)) {
  const int n = airframe.num_rotors();
  command_min_.resize(n);
  command_max_.resize(n);
  for (int i = 0; i < n; ++i) {
    command_min_(i) = airframe.rotors[static_cast<size_t>(i)].command_min;
    command_max_(i) = airframe.rotors[static_cast<size_t>(i)].command_max;
  }
  fail_time_.fill(kNever);
  last_commanded_ = RotorVec::Zero(n);
  last_applied_ = RotorVec::Zero(n);
}

void Simulator::inject_failure(RotorMask rotors, double t_fail) {
  const int n = num_rotors();
  if ((rotors & ~all_rotors(n)) != 0) {
    std::ostringstream s;
    s << "Simulator::inject_failure: rotors: expected bits < " << n << " (num_rotors), got mask 0x" << std::hex
      << rotors;
    throw std::invalid_argument(s.str());
  }
  if (!std::isfinite(t_fail)) {
    std::ostringstream s;
    s << "Simulator::inject_failure: t_fail: expected finite, got " << t_fail;
    throw std::invalid_argument(s.str());
  }
  for (int i = 0; i < n; ++i)
    if (rotors & rotor_bit(i)) fail_time_[static_cast<size_t>(i)] = std::min(fail_time_[static_cast<size_t>(i)], t_fail);
}

void Simulator::clear_failures() noexcept { fail_time_.fill(kNever); }

RotorMask Simulator::failed_at(double t) const noexcept {
  const double tol = 1e-9 * options_.dt;
  RotorMask m = 0;
  for (int i = 0; i < num_rotors(); ++i)
    if (t >= fail_time_[static_cast<size_t>(i)] - tol) m |= rotor_bit(i);
  return m;
}

void Simulator::reset(const State& x, double t0) noexcept {
  state_ = x;
  t0_ = t0;
  steps_ = 0;
  last_commanded_.setZero();
  last_applied_.setZero();
  last_excess_ = 0.0;
  last_wrench_.setZero();
  saturation_time_ = 0.0;
  max_excess_ = 0.0;
}

bool Simulator::step(const RotorVec& command) noexcept {
  const int n = num_rotors();
  if (command.size() != n || !command.allFinite()) return false;
  const RotorMask failed_now = failed();
  // Work on locals (bounded sizes, stack only) and commit only a finite result.
  RotorVec applied(n);
  double excess = 0.0;  // >= 0: starts at 0
  for (int i = 0; i < n; ++i) {
    const double u = command(i), lo = command_min_(i), hi = command_max_(i);
    if (failed_now & rotor_bit(i)) {
      applied(i) = 0.0;
      continue;
    }
    excess = std::max(excess, std::max(u - hi, lo - u));
    applied(i) = std::clamp(u, lo, hi);
  }
  Vec6 wrench;
  wrench.noalias() = effectiveness_ * applied;
  const State next = drag_.any ? rk4_step(plant_, state_, wrench, drag_, rotor_speeds_from_commands(drag_, applied), options_.dt)
                               : rk4_step(plant_, state_, wrench, options_.dt);
  if (!next.allFinite()) return false;  // e.g. gimbal lock, cos(theta) = 0 in eq. (2)

  last_commanded_ = command;
  last_applied_ = applied;
  last_excess_ = excess;
  if (excess > 0) saturation_time_ += options_.dt;
  max_excess_ = std::max(max_excess_, excess);
  last_wrench_ = wrench;
  state_ = next;
  ++steps_;
  return true;
}

}  // namespace ftmr
