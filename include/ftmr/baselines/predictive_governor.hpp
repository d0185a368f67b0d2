#pragma once
// Predictive reference governor: a fair baseline in the spirit of the paper's ref. [26]
// (Chamseddine et al.: optimisation-based re-planning of the reference against actuator
// saturation), beside the authors' one-step governor (reference_governor.hpp, kept as coded).
// ftmr's own formulation (below), not a reimplementation of [26]. docs/results.md ("Reference
// governor") records how its settings were chosen and what it gives on scenario III.
//
// What is optimised. Every `period` T_s (the sampling period) the governor chooses the roll
// command sequence phi_c(t) for the next N = horizon_steps periods (horizon N T_s), piecewise
// constant in K = blocks blocks of (nearly) equal length (move blocking: period k = 0..N-1 flies
// block floor(k K / N)), so the decision vector is c in [roll_min, roll_max]^K
// (bound constraints only). It minimises
//   J(c) = |p_xy(N T_s) - w| - |p_xy(0) - w|                              (m: progress, < 0 is good)
//        + w_path  (1/M) sum_k (|p_xy(t_k) - w| - |p_xy(0) - w|)           (m: progress along the way)
//        + w_att (1/M) sum_k [(phi_k - phi_f,k)^2 + theta_k^2]                (attitude: NDI tracking error)
//        + w_alt (1/M) sum_k (z_k - z_d)^2                                   (altitude)
//        + w_sat   (1/M) sum_k e_k^2,   e_k = max_i max(F_i,cmd - F̄, -F_i,cmd)  (N: saturation excess)
// over the M = N T_s / model_step prediction samples t_k, w the current waypoint. A predicted
// crash (|phi| or |theta| >= 80 deg, or a non-finite state) replaces J by 1e3 (2 - m / M), m the
// samples flown before it (a later crash is better). Only the first period of the optimum is
// applied (receding horizon). Start of each solve: the best of the previous optimum shifted by
// one period (last value repeated) and the constant sequences roll_min, mid-interval, roll_max.
//
// Why these choices. The faulty quadrotor spins about its thrust axis (r ~ 5 rad/s), so a constant
// roll only orbits; progress needs a roll modulated in phase with the yaw, which a horizon
// shorter than about half a revolution cannot see (the one-step governor's failure mode,
// docs/results.md). A piecewise-constant sequence with few blocks keeps the problem small (K <= 16).
// The distance (not its square) gives the same pull at 40 m and at 2 m. Without the attitude
// term the optimum tilts the spinning vehicle to 60-70 deg of roll (more horizontal thrust), next
// to the crash; and a model step coarser than the simulator's (10 ms vs 5 ms) mispredicts the
// saturated roll-up from rest enough to crash (both seen from the scenarios' start at rest, docs/results.md). The rotor limits enter
// through the model (exact clipping); w_sat adds the "against saturation" preference of [26].
// The governor does not see the obstacles: like the authors' governor and the planner, it flies
// the waypoint route (collisions are deviations from it).
//
// Predictive model = the closed loop the simulator flies, in the paper frame P
// (planner/quad_fault_model.hpp): the roll-command filter of scenario/run.hpp
//   phi_f'' = wn^2 (phi_c - phi_f) - 2 wn phi_f'  (semi-implicit Euler at model_step),
// the reference (phi_f, phi_f', phi_f''; theta = 0; z = z_d), the NDI FTC (control/ndi_ftc.hpp,
// the same law and gains; a copy of its own, BSC filter restarted every prediction), the rotor
// thrusts clipped to 0 <= F_i <= F̄ (F4 = 0), the wrench [l F2, l (F3 - F1), b (F1 - F2 + F3);
// 0, 0, F1 + F2 + F3] of eq. (4)-(5), and the rigid-body dynamics of sim/dynamics.hpp (RK4,
// zero-order hold over model_step). With model_step equal to the simulator's step this is the
// simulated closed loop sample for sample (tests/baselines/predictive_governor_test.cpp).
//
// NLopt LN_COBYLA (derivative-free: the clipped model is not differentiable), deterministic.
// step() allocates inside NLopt and is not real-time code; no exception escapes it (a failed
// solve is a status, the command is then the warm-start value: never NaN).
#include <memory>
#include <string>
#include <vector>

#include "ftmr/control/ndi_ftc.hpp"
#include "ftmr/core/geometry2d.hpp"
#include "ftmr/core/state.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr {

struct PredictiveGovernorOptions {
  double period = 0.1;              ///< s, > 0: re-plan period = one period of the sequence (T_s)
  int horizon_steps = 10;           ///< N in [1, 400]: horizon N T_s
  int blocks = 5;                   ///< K in [1, min(N, 16)]: free roll values
  double model_step = 0.005;        ///< s, > 0, T_s / model_step an integer in [1, 1000] (III's step)
  double roll_min = 0.0;            ///< rad, in (-pi/2, roll_max) (authors' governor: 0)
  double roll_max = 0.6981317007977318;  ///< rad, < pi/2 (authors' governor: 40 deg)
  double weight_path = 0.5;         ///< >= 0, dimensionless
  double weight_attitude = 5.0;     ///< m/rad^2, >= 0: on the roll tracking error and the pitch
  double weight_altitude = 1.0;     ///< 1/m, >= 0
  double weight_saturation = 0.0;   ///< m/N^2, >= 0
  int max_evaluations = 60;         ///< >= 1 per solve
  double xtol = 1e-3;               ///< rad, > 0: COBYLA xtol_abs
  /// true if valid, else false and "<key>: expected ..., got ..." in *why (core/validation.hpp).
  bool IsValid(std::string* why) const;
  int substeps() const noexcept;    ///< round(period / model_step)
};

enum class PredictiveGovernorStatus { kOk, kMaxEvaluations, kFailed, kInvalidState };
const char* to_string(PredictiveGovernorStatus s) noexcept;

/// The roll-command filter state of the closed loop when the governor is called.
struct RollFilterState {
  double phi = 0, phi_dot = 0;  ///< rad, rad/s
};

/// One prediction over the horizon for a block sequence.
struct GovernorPrediction {
  State final_state = State::Zero();  ///< P frame, at N T_s (or at the crash)
  double objective = 0;               ///< J(c)
  double terminal_distance_m = 0;     ///< |p_xy(N T_s) - w|
  bool crashed = false;
};

struct PredictiveGovernorOutput {
  double phi_cmd = 0;                 ///< rad, roll command for the next period
  int waypoint = 0;                   ///< index of the waypoint aimed at
  PredictiveGovernorStatus status = PredictiveGovernorStatus::kOk;
  int evaluations = 0;
  double objective = 0;               ///< J at the optimum
  double predicted_distance_m = 0;    ///< |p_xy(N T_s) - w| at the optimum
};

class PredictiveGovernor {
 public:
  /// `controller`: the NDI FTC options flown; `filter_wn` (rad/s, > 0): the closed loop's
  /// roll-command filter; the route as for ReferenceGovernor. Throws std::invalid_argument for
  /// bad options, an empty route or a non-positive radius.
  PredictiveGovernor(const QuadFaultModel& model, const NdiFtcOptions& controller, double filter_wn,
                     const PredictiveGovernorOptions& options, std::vector<Waypoint> waypoints,
                     double switching_radius);
  ~PredictiveGovernor();
  PredictiveGovernor(PredictiveGovernor&&) noexcept;
  PredictiveGovernor& operator=(PredictiveGovernor&&) noexcept;
  PredictiveGovernor(const PredictiveGovernor&) = delete;
  PredictiveGovernor& operator=(const PredictiveGovernor&) = delete;

  /// The model's prediction from xp (P frame) and filter state f for blocks c[0..K) aimed at w.
  GovernorPrediction predict(const State& xp, const RollFilterState& f, double z_d, const Waypoint& w,
                             const double* c) const noexcept;
  /// One period: advance the waypoint (L1 <= switching_radius, not past the last), solve, shift.
  PredictiveGovernorOutput step(const State& xp, const RollFilterState& f, double z_d) noexcept;
  /// The current block sequence (after step(): the optimum), K values.
  const std::vector<double>& sequence() const noexcept;

  int waypoint_index() const noexcept;
  const PredictiveGovernorOptions& options() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftmr
