#pragma once
// Tilt-angle design study for single-rotor-failure tolerance (Giribet et al. Sec. III, Example 2,
// Figs. 4-6): the library call behind `design-tilt-angle`.
//
// For every theta of the sweep (theta = pi/2 is the vertical rotor; core/conventions.hpp) it
// evaluates tilt_sweep (min thrust v_min of Lemma 3/4 [N], worst-case effort f [command units],
// positive-kernel margin, thrust loss 1 - sin theta) and attainable_tilt_sweep (largest torque
// ball [N m] at hover m g), then adds:
//   * the positive-kernel test with vertical rotors (theta = pi/2, the standard configuration);
//   * per analysed failure, kernel / min-thrust / attainable figures at one angle: the design
//     angle if found, else the min-failure-thrust angle, else vertical;
//   * the singular angle: closed form for the symmetric hexagon (Lemma 1), else the first
//     refined loss of the positive kernel other than pi/2, else the reason there is none;
//   * the sweep sample with the largest attainable torque ball.
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ftmr/analysis/attainable_set.hpp"
#include "ftmr/analysis/fault_tolerance.hpp"
#include "ftmr/analysis/min_thrust.hpp"
#include "ftmr/analysis/tilt_sweep.hpp"
#include "ftmr/core/airframe.hpp"

namespace ftmr::analysis {

struct TiltDesignOptions {
  /// Angles [rad], step, failed rotor (0-based, nullopt = every single failure), q_max [N m].
  TiltSweepOptions sweep;
  /// f(theta) with the vertical thrust fixed to m g as well (extension; default: torque only,
  /// the problem of Fig. 4). Sets sweep.worst_case.variant and its thrust = m g.
  bool torque_plus_thrust = false;
};

struct [[nodiscard]] TiltDesignReport {
  TiltSweepOptions sweep_options;                 ///< as evaluated (variant and thrust resolved)
  TiltSweepReport sweep;
  std::vector<AttainableTiltSample> attainable;   ///< one per sweep sample
  std::vector<int> analysed_rotors;               ///< 0-based failed rotors analysed
  bool fault_tolerant_vertical = false;           ///< every analysed failure, theta = pi/2
  std::vector<PositiveKernelReport> vertical_kernel;  ///< per analysed rotor at pi/2
  double eval_theta = 1.5707963267948966;         ///< [rad] angle of the per-rotor figures
  std::string eval_theta_label;                   ///< "design" | "min_failure_thrust" | "vertical"
  std::vector<PositiveKernelReport> eval_kernel;  ///< per analysed rotor at eval_theta
  std::vector<MinThrustReport> eval_min_thrust;
  std::vector<AttainableSetReport> eval_attainable;
  std::optional<double> theta_singular;           ///< [rad] in (0, pi/2)
  std::string theta_singular_source;              ///< how it was found, or why there is none
  std::optional<size_t> best_attainable;          ///< index into attainable with the largest radius
};

/// Progress lines for a person (one per phase); the library never prints.
using ProgressFn = std::function<void(std::string_view)>;

/// Throws std::invalid_argument for an invalid airframe, option (naming it) or rotor index.
TiltDesignReport design_tilt(const Airframe& airframe, const TiltDesignOptions& options,
                             const ProgressFn& progress = {});

}  // namespace ftmr::analysis
