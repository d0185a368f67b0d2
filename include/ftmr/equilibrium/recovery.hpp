#pragma once
// Recoverability of a start state after the loss of rotor R4 (Nam et al.'s quadrotor, paper
// frame P, planner/quad_fault_model.hpp): is there ANY thrust history 0 <= F_i <= F_max, F4 = 0,
// that brings the vehicle from the start (at rest, roll phi0, pitch theta0) to a steady spinning
// hover without |phi| or |theta| reaching 90 deg, and how much altitude must it give up on the
// way? Independent of every controller: a draw the FTC loses although this analysis finds a
// recovery is a controller limitation; a draw whose minimal altitude loss exceeds its start
// altitude is a limit of the vehicle.
//
// Model: the 12-state dynamics of sim/dynamics.hpp (eq. (3), Euler's equation with I =
// diag(I_x, I_y, I_z)) with the faulty-quadrotor wrench of eq. (4): u_f = F1 + F2 + F3,
// u_p = l F2, u_q = l (F3 - F1), u_r = b (F1 - F2 + F3). Horizontal position, horizontal
// velocity and yaw do not enter the remaining equations (linear isotropic drag), so the analysis
// uses the reduced state y = [z, v_z, phi, theta, p, q, r]:
//   z' = v_z,  v_z' = u_f cos(phi) cos(theta) / m - g - k_t v_z / m
//   phi' = p + (q sin(phi) + r cos(phi)) tan(theta),  theta' = q cos(phi) - r sin(phi)
//   p' = (u_p - (I_z - I_y) q r) / I_x,  q' = (u_q - (I_x - I_z) p r) / I_y
//   r' = (u_r - k_r r - (I_y - I_x) p q) / I_z
// A steady spinning hover is a fixed point of this system (y' = 0: v_z = 0 and constant attitude
// and rates; the PE of Section 4 is the one with theta = 0): once there, the thrusts can be held
// forever, so reaching one within the horizon T implies it for every longer horizon.
//
// Optimal control problem (direct transcription, trapezoidal collocation on N equal intervals,
// thrusts piecewise linear): maximise the floor s subject to z_k >= s at every node, the
// dynamics, y_0 = start, |phi_k|, |theta_k| <= max_tilt, 0 <= F_k <= F_max, and y_N a fixed point
// with the last thrusts. The altitude loss z0 - s is independent of z0 (z enters nowhere else),
// so one solve answers "recoverable from which start altitude". Solved with Ipopt (exact
// Hessian, src/equilibrium/hover_nlp_ipopt.cpp) from a few starts; the result is a LOCAL optimum:
// a recovery found is a witness (its thrust history, re-simulable), a loss larger than the start
// altitude is the best one found, not a proof that none smaller exists.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr::equilibrium {

struct RecoveryOptions {
  double phi0 = 0;       ///< rad, start roll (paper frame), |phi0| < max_tilt
  double theta0 = 0;     ///< rad, start pitch, |theta0| < max_tilt
  double z0 = 3.0;       ///< m, start altitude (the ground is z = 0)
  /// s, horizon T; 0 = derived: 3 I_z / k_r + 1 s (three yaw time constants to spin up, plus a
  /// second for the attitude to settle).
  double horizon = 0;
  int intervals = 300;   ///< N, collocation intervals, in [20, 5000]
  /// rad, the attitude bound of the crash criterion (|phi|, |theta| >= 90 deg is a crash), kept
  /// slightly inside 90 deg where tan(theta) in phi' is singular. In (0, pi/2).
  double max_tilt = 1.5533430342749532;  ///< 89 deg
  double tolerance = 1e-8;   ///< Ipopt tol, in (0, 1e-3]
  int max_iterations = 3000; ///< Ipopt max_iter per start, >= 1
};

/// true if every field is in its documented range; otherwise *why names the field and condition.
bool IsValid(const RecoveryOptions& o, std::string* why);

enum class RecoveryStatus {
  kRecoverable,     ///< a thrust history reaches a steady hover with z > 0 throughout
  kNotRecoverable,  ///< the best history found loses more altitude than z0 (local optimum)
  kSolverFailed,    ///< no start converged to a feasible optimum (message says why)
  kInvalidInput,    ///< options or model out of range (message says which)
};
const char* to_string(RecoveryStatus s) noexcept;

struct [[nodiscard]] RecoveryReport {
  RecoveryStatus status = RecoveryStatus::kInvalidInput;
  std::string message;
  double altitude_loss = 0;   ///< m, z0 - min_k z_k of the best history (valid unless kSolverFailed/kInvalidInput)
  double min_altitude = 0;    ///< m, min_k z_k = z0 - altitude_loss
  double horizon = 0;         ///< s, T flown
  double phi_final = 0;       ///< rad, roll of the hover reached
  double theta_final = 0;     ///< rad
  double r_final = 0;         ///< rad/s, yaw rate of the hover reached
  double max_abs_tilt = 0;    ///< rad, max_k max(|phi_k|, |theta_k|)
  int starts = 0;             ///< starts tried
  std::string solver;         ///< back-end status of the best start
  /// The best history at the nodes t_k = k T / N: y_k = [z, v_z, phi, theta, p, q, r] and the
  /// thrusts [F1, F2, F3] (N; F4 = 0), linear between nodes.
  std::vector<double> t;
  std::vector<Eigen::Matrix<double, 7, 1>> y;
  std::vector<Eigen::Vector3d> F;
  explicit operator bool() const noexcept {
    return status == RecoveryStatus::kRecoverable || status == RecoveryStatus::kNotRecoverable;
  }
};

/// Reduced dynamics y' = f(y, F) above (F = [F1, F2, F3], N). Pure.
Eigen::Matrix<double, 7, 1> recovery_dynamics(const QuadFaultModel& q, const Eigen::Matrix<double, 7, 1>& y,
                                              const Eigen::Vector3d& F) noexcept;

/// The optimal-control problem above for the start in `o`. Never throws for solver outcomes.
RecoveryReport analyse_recovery(const QuadFaultModel& q, const RecoveryOptions& o);

}  // namespace ftmr::equilibrium
