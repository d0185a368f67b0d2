#pragma once
// Healthy (all rotors working) cascaded flight before a failure: the pre-failure flight of
// scenario II as the authors set it up (docs/authors-code.md A10): a cascaded controller flies
// toward a goal point with its roll / pitch commands limited to +-tilt_limit, and the rotor fails
// at the end of this flight. Offline tool (allocates); the failed run itself is
// control/closed_loop.hpp, started from HealthyFlightReport::final_state.
//
// Per step k (t_k = k dt, frame B of the airframe, z up, core/state.hpp):
//   outer (position -> attitude), heading frame of psi (as the position law of A9):
//     e_f = (x_g - x) cos psi + (y_g - y) sin psi,   v_f = v_x cos psi + v_y sin psi
//     e_l = (x_g - x) sin psi - (y_g - y) cos psi,   v_l = v_x sin psi - v_y cos psi
//     theta_d = clamp(K_p e_f - K_v v_f, -tilt_limit, tilt_limit)
//     phi_d   = clamp(K_p e_l - K_v v_l, -tilt_limit, tilt_limit),   psi_d = psi(0)
//   inner (attitude / altitude), exact inversion of the rigid body (sim/dynamics.hpp):
//     eta = [phi theta psi], eta_dot = E(phi, theta) w (eq. (2))
//     eta_ddot_d = K_P,att (eta_d - eta) - K_D,att eta_dot          (PD, Table 2 gains, A6)
//     w_dot_d    = E^-1 (eta_ddot_d - E_dot w)
//     tau_d      = I w_dot_d + w x (I w) + [0 0 k_r r]
//     f_d        = (m (g + K_P,z (z_d - z) - K_D,z v_z) + k_t v_z) / (cos phi cos theta)
//   allocation: commands u = pinv(W_4) [tau_d; f_d], W_4 the rows tau_x, tau_y, tau_z, f_z of
//     the airframe's effectiveness map (core/effectiveness.hpp; exact inverse for a quadrotor);
//     the simulator clips every rotor to its limits.
// With K_v = 0 the outer law is the A9 position law with K_p = 0.1 rad/m, clamped.
#include <optional>
#include <string>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/geometry2d.hpp"
#include "ftmr/core/state.hpp"

namespace ftmr {

struct HealthyFlightOptions {
  double duration = 5.0;                     ///< s, flight until the failure (A10: 5 s); > 0
  double dt = 1e-3;                          ///< s, simulator / controller step; 0 < dt <= duration
  Waypoint goal{10.0, 0.0};                  ///< m, the point flown toward (A10: (10, 0))
  std::optional<double> z_ref;               ///< m, altitude held; unset = z(0)
  double position_gain = 0.1;                ///< rad/m, K_p; > 0
  double velocity_gain = 0.0;                ///< rad/(m/s), K_v; >= 0
  double tilt_limit = 0.17453292519943295;   ///< rad, command limit (A10: 10 deg); in (0, pi/2)
  double kp_attitude = 10.0;                 ///< 1/s^2, roll, pitch and yaw; > 0 (A6)
  double kd_attitude = 10.0;                 ///< 1/s; > 0 (A6)
  double kp_altitude = 10.0;                 ///< 1/s^2; > 0 (A6)
  double kd_altitude = 1.0;                  ///< 1/s; > 0 (A6)
  /// true if valid, else false and "<key>: expected ..., got ..." in *why.
  bool IsValid(std::string* why) const;
};

enum class HealthyFlightStatus {
  kCompleted,          ///< flew the whole duration
  kCrashed,            ///< |phi| or |theta| >= 90 deg or z <= 0 at a sample (run stopped there)
  kSimulatorRejected,  ///< a non-finite command or state (run stopped there)
};
const char* to_string(HealthyFlightStatus s) noexcept;  ///< "completed", "crashed", "simulator_rejected"

struct [[nodiscard]] HealthyFlightReport {
  HealthyFlightStatus status = HealthyFlightStatus::kCompleted;
  std::string message;
  State final_state = State::Zero();  ///< frame B, at t_end_s (the failure)
  double t_end_s = 0;                 ///< s
  long steps = 0;
  double max_tilt_command_rad = 0;    ///< max over steps of max(|phi_d|, |theta_d|)
  double sat_time_s = 0;              ///< s, steps with a rotor command outside its limits
  explicit operator bool() const noexcept { return status == HealthyFlightStatus::kCompleted; }
};

/// Flies `airframe` with every rotor healthy from x0 at t = 0 for options.duration. Throws
/// std::invalid_argument for invalid options, a non-finite x0, an airframe the simulator rejects
/// or one whose rows tau_x, tau_y, tau_z, f_z do not have full rank (no four-axis control).
HealthyFlightReport fly_healthy(const Airframe& airframe, const State& x0, const HealthyFlightOptions& options);

}  // namespace ftmr
