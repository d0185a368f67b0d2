#pragma once
// Rigid-body multirotor dynamics: eq. (1)-(3) of Nam et al., generalised to a full body wrench
// and a full (symmetric positive definite) inertia.
//
// State (core/state.hpp): x = [x y z | v_x v_y v_z | phi theta psi | p q r]
//   p_WB_W = [x y z]          m,     CoM position in W (z up)
//   v_WB_W = [v_x v_y v_z]    m/s,   CoM velocity in W
//   [phi theta psi]           rad,   ZYX Euler angles of R_WB = Rz(psi) Ry(theta) Rx(phi), eq. (1)
//   w_WB_B = [p q r]          rad/s, body rates in B (FLU)
// Input: body wrench_B = [tau_x tau_y tau_z f_x f_y f_z] (N m, N) about the CoM, in B
// (the row order of core/effectiveness.hpp).
//
// Equations (g = gravity, k_t = drag_translational, k_r = drag_yaw):
//   d/dt p_WB_W = v_WB_W
//   m d/dt v_WB_W = R_WB f_B - m g e_z - k_t v_WB_W                      (eq. (3), left column)
//   d/dt [phi theta psi] = E(phi, theta) w_WB_B                          (eq. (2))
//   I d/dt w_WB_B = tau_B - w_WB_B x (I w_WB_B) - [0 0 k_r r]            (Euler's equation)
// With rotor drag (the overloads taking a RotorDragModel) [tau_B; f_B] gains the drag wrench of
// sim/rotor_drag.hpp, evaluated at the state's velocities.
// With f_B = [0 0 u_f], tau_B = [u_p u_q u_r] and I = diag(I_x, I_y, I_z), I_x = I_y, the last
// line is exactly the right column of eq. (3). For I_x != I_y Euler's equation has the extra
// term -(I_y - I_x) p q / I_z in r-dot, which eq. (3) omits (it assumes I_x = I_y).
// E(phi, theta) is singular at cos(theta) = 0 (gimbal lock); the derivative is then not finite.
#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"
#include "ftmr/core/state.hpp"
#include "ftmr/sim/rotor_drag.hpp"

namespace ftmr {

/// Immutable rigid-body parameters of the plant. Construct from an airframe Body; the inverse
/// inertia is precomputed once.
class PlantParams {
 public:
  /// Unit mass, identity inertia, g = 9.81, no drag.
  PlantParams();
  /// From an airframe body. Throws std::invalid_argument naming the field if mass, gravity or
  /// inertia is not finite/positive (definite), or a drag coefficient is negative/not finite.
  explicit PlantParams(const Body& body);

  double mass() const noexcept { return mass_; }                              ///< kg
  const Mat3& inertia() const noexcept { return inertia_; }                   ///< kg m^2, B
  const Mat3& inertia_inverse() const noexcept { return inertia_inverse_; }   ///< 1/(kg m^2)
  double gravity() const noexcept { return gravity_; }                        ///< m/s^2
  double drag_translational() const noexcept { return drag_translational_; }  ///< k_t, N s/m
  double drag_yaw() const noexcept { return drag_yaw_; }                      ///< k_r, N m s/rad

 private:
  double mass_;
  Mat3 inertia_;
  Mat3 inertia_inverse_;
  double gravity_;
  double drag_translational_;
  double drag_yaw_;
};

/// R_WB = Rz(psi) Ry(theta) Rx(phi), eq. (1) of Nam et al. (maps B coordinates to W). rad.
Mat3 rotation_WB(double phi, double theta, double psi) noexcept;

/// E(phi, theta) of eq. (2): [phi_dot theta_dot psi_dot] = E w_WB_B. rad.
Mat3 euler_rate_matrix(double phi, double theta) noexcept;

/// dx/dt of the 12-state model above for a body wrench [tau_B; f_B] held at `wrench_B`.
State derivative(const PlantParams& plant, const State& x, const Vec6& wrench_B) noexcept;

/// The same with rotor drag (sim/rotor_drag.hpp) added to the wrench: the drag wrench of the
/// state's own hub velocities at the rotor speeds `omega` (held over the step like the wrench).
State derivative(const PlantParams& plant, const State& x, const Vec6& wrench_B, const RotorDragModel& drag,
                 const RotorSpeeds& omega) noexcept;

/// One classical fourth-order Runge-Kutta step of length dt (s) with the wrench held constant.
State rk4_step(const PlantParams& plant, const State& x, const Vec6& wrench_B, double dt) noexcept;
/// The same with rotor drag (rotor speeds held over the step, the drag re-evaluated per stage).
State rk4_step(const PlantParams& plant, const State& x, const Vec6& wrench_B, const RotorDragModel& drag,
               const RotorSpeeds& omega, double dt) noexcept;

}  // namespace ftmr
