#pragma once
// Reference-governor baseline of Nam et al. Section 5.3 (Table 4/5, their ref. [26]), implemented
// as the authors coded it (docs/authors-code.md A16), with
// the authors' phi/theta swap in the prediction model corrected (docs/authors-code.md A17; the
// defect on request: ReferenceGovernorOptions::authors_axis_swap). Offline/baseline component.
//
// Every governor period (default 10 ms) two small NLopt solves with a one-step horizon h
// (default 10 ms) on the faulty-quadrotor model (QuadFaultModel, paper frame P, state xp in P):
//
// (1) Roll choice (the authors' formulation): phi* = argmin_{phi in [roll_min, roll_max]}
//     |p_xy(t + h; phi) - w|^2, w the current waypoint. Prediction model: the translational
//     dynamics of eq. (3) with theta = 0, roll phi held over the horizon, yaw psi(tau) = psi_k +
//     r_k tau (current yaw and yaw rate), altitude-holding thrust u_f = m g / cos(phi), drag k_t:
//       p_xy(t + h) = p_free(h) + tan(phi) D,   p_free = p + v (1 - e^{-c h}) / c,  c = k_t / m,
//       D = response at h of  d_ddot = -c d_dot + g (sin psi(tau), -cos psi(tau)), d(0) = 0,
//     (D by RK4 with 8 substeps). The objective is scaled and shifted by |p_free - w|^2:
//       J1(phi) = (2 tan(phi) e0.D + tan^2(phi) |D|^2) / (|D| (|e0| + |D|)), e0 = p_free - w,
//     minimised by NLopt with its analytic gradient (dtan/dphi = 1 + tan^2).
//     (J1 is quadratic in tan(phi): the closed form tan(phi*) = clamp(-e0.D / |D|^2) is used
//     only as a test oracle; the baseline is the optimisation, as in the paper.)
// (2) Projection onto the set reachable in one step: inputs u = (u_f, u_p, u_q), semi-implicit
//     Euler over h of eq. (3) (body-rate dynamics with r held, then the Euler kinematics (2) at the
//     current angles, vertical dynamics):
//       p1 = p + h (-(I_z - I_y) q r + u_p) / I_x,  q1 = q + h (-(I_x - I_z) p r + u_q) / I_y,
//       phi1 = phi + h (p1 + q1 s_phi t_theta + r c_phi t_theta),  theta1 = theta + h (q1 c_phi - r s_phi),
//       vz1 = vz + h (-k_t vz - m g + c_phi c_theta u_f) / m,  z1 = z + h vz1,
//     minimise w_phi (phi1 - phi*)^2 + w_theta theta1^2 + w_z (z1 - z_d)^2 over
//       kCodeBox (the authors' set): u_f in [m g, 2 m g], u_p in [0, l m g]; u_q is not
//                 constrained there, bounded here by |u_q| <= 2 l F̄ to keep the box compact;
//       kExactRotorLimits (default): 0 <= F_i <= F̄ (i = 1..3, F4 = 0) with u = A F of eq. (5),
//                 solved directly in F (a box), so both sets are boxes (no NLopt constraints).
//     Which set the authors used: the coded box (docs/authors-code.md A16); the default here
//     is the exact rotor set. Both solves have bound constraints only, so the NLopt 2.7.1 SLSQP
//     defect worked around in maxmin_1d_nlopt.cpp (an iterate on an inequality boundary never
//     recorded as feasible, PR #514) cannot arise.
//     The projected roll command is phi1; phi1_dot = p1 + q1 s_phi t_theta + r c_phi t_theta.
//
// NLopt (LD_SLSQP default, or LN_COBYLA) stays private to the .cpp. The NLopt objects are
// created once in the constructor; nlopt_optimize itself allocates its work arrays (SLSQP and
// COBYLA malloc internally), so step() is NOT heap-allocation free, and it is not noexcept-
// critical real-time code. No exception escapes step(): NLopt errors become a status.
#include <memory>
#include <string>
#include <vector>

#include "ftmr/core/state.hpp"
#include "ftmr/planner/planner.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr {

enum class GovernorInputSet {
  kExactRotorLimits,  ///< 0 <= F_i <= F̄ (default)
  kCodeBox,           ///< u_f in [m g, 2 m g], u_p in [0, l m g] (authors' code)
};
const char* to_string(GovernorInputSet s) noexcept;

enum class GovernorMethod { kSlsqp, kCobyla };
const char* to_string(GovernorMethod m) noexcept;

struct ReferenceGovernorOptions {
  double period = 0.01;                    ///< s, > 0: governor update period (code: 10 ms)
  double horizon = 0.01;                   ///< s, > 0: one-step prediction horizon (code: 10 ms)
  double roll_min = 0.0;                   ///< rad, >= 0 (code: 0)
  double roll_max = 0.6981317007977318;    ///< rad, > roll_min, < pi/2 (code: 40 deg)
  GovernorInputSet input_set = GovernorInputSet::kExactRotorLimits;
  /// Reproduce the authors' defect (docs/authors-code.md A17): phi and theta swapped in the roll
  /// prediction, so the thrust's horizontal direction is g tan(phi) (cos psi, sin psi), the
  /// correct g tan(phi) (sin psi, -cos psi) of eq. (3) at theta = 0 turned by +90 deg. Default
  /// false (the corrected model); for reproducing Table 4's governor only.
  bool authors_axis_swap = false;
  GovernorMethod method = GovernorMethod::kSlsqp;
  double weight_roll = 1.0;                ///< 1/rad^2, > 0
  double weight_pitch = 1.0;               ///< 1/rad^2, >= 0
  double weight_altitude = 1.0;            ///< 1/m^2, >= 0
  double xtol = 1e-8;                      ///< > 0, NLopt xtol_abs in the scaled variables
  int max_evaluations = 200;               ///< >= 1 per solve
  /// true if valid, else false and "<key>: expected ..., got ..." in *why (core/validation.hpp).
  bool IsValid(std::string* why) const;
};

enum class GovernorStatus { kOk, kMaxEvaluations, kFailed };
const char* to_string(GovernorStatus s) noexcept;

struct GovernorSolveReport {
  GovernorStatus status = GovernorStatus::kOk;
  const char* message = "";   ///< static string (NLopt result name)
  int evaluations = 0;        ///< objective evaluations
  double solve_time_s = 0;    ///< s, steady_clock around the NLopt call
};

struct [[nodiscard]] RollChoice {
  double phi_star = 0;        ///< rad, in [roll_min, roll_max]
  double distance_sq = 0;     ///< m^2, predicted |p_xy(t+h) - w|^2 at phi_star
  GovernorSolveReport report;
};

struct [[nodiscard]] GovernorProjection {
  double u_f = 0, u_p = 0, u_q = 0;  ///< N, N m, N m: the projected inputs
  double F[3] = {0, 0, 0};           ///< N, rotor thrusts R1..R3 of eq. (5) for u
  double phi1 = 0, phi1_dot = 0;     ///< rad, rad/s: predicted roll after h (the command)
  double theta1 = 0, z1 = 0;         ///< rad, m
  double objective = 0;              ///< unscaled value of the projection objective
  GovernorSolveReport report;
};

/// One-step predictions of (2) for inputs (u_f, u_p, u_q).
struct GovernorOneStep {
  double phi1 = 0, phi1_dot = 0, theta1 = 0, z1 = 0;
};
GovernorOneStep governor_one_step(const QuadFaultModel& m, const State& xp, double u_f, double u_p,
                                  double u_q, double horizon) noexcept;

/// Predicted |p_xy(t + h) - w|^2 (m^2) of solve (1) for roll phi (rad); authors_axis_swap as in
/// ReferenceGovernorOptions.
double governor_predicted_distance_sq(const QuadFaultModel& m, const State& xp, const Waypoint& w,
                                      double phi, double horizon, bool authors_axis_swap = false) noexcept;

/// True if u lies in `set` within `tol` (N; N m divided by l): the constraint set of solve (2).
bool governor_input_admissible(const QuadFaultModel& m, GovernorInputSet set, double u_f, double u_p,
                               double u_q, double tol) noexcept;

/// Output of one governor period.
struct GovernorOutput {
  double phi_cmd = 0;          ///< rad, projected roll command (phi1)
  double phi_cmd_dot = 0;      ///< rad/s, its predicted rate
  double phi_star = 0;         ///< rad, unprojected choice of (1)
  int waypoint = 0;            ///< index of the waypoint aimed at
  GovernorStatus status = GovernorStatus::kOk;  ///< worst of the two solves
  int evaluations = 0;         ///< both solves
  double solve_time_s = 0;     ///< s, both solves (steady_clock)
};

class ReferenceGovernor {
 public:
  /// The route: `waypoints` (the last is the goal) and `switching_radius` (m, > 0: a waypoint
  /// is reached within this L1 distance; code 1.5 m), the route the planner flies
  /// (PlannerOptions::waypoints, switching_radius). Throws std::invalid_argument for bad
  /// options, an empty waypoint list or a non-positive radius.
  ReferenceGovernor(const QuadFaultModel& model, const ReferenceGovernorOptions& options,
                    std::vector<Waypoint> waypoints, double switching_radius);
  ~ReferenceGovernor();
  ReferenceGovernor(ReferenceGovernor&&) noexcept;
  ReferenceGovernor& operator=(ReferenceGovernor&&) noexcept;
  ReferenceGovernor(const ReferenceGovernor&) = delete;
  ReferenceGovernor& operator=(const ReferenceGovernor&) = delete;

  /// Solve (1) for target w.
  RollChoice choose_roll(const State& xp, const Waypoint& w) noexcept;
  /// Solve (2) for the roll target phi_star and altitude z_d.
  GovernorProjection project(const State& xp, double phi_star, double z_d) noexcept;
  /// One period: advance the waypoint (L1 <= switching_radius, not past the last), then (1), (2).
  GovernorOutput step(const State& xp, double z_d) noexcept;

  int waypoint_index() const noexcept;
  const ReferenceGovernorOptions& options() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftmr
