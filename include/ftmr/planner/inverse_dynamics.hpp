#pragma once
// Inverse dynamics of an attitude/altitude reference (Nam et al. eqs. (2), (3), (5), (6); the
// NDI law (12) with zero tracking error, docs/papers.md Q7): the inputs u = [u_f u_p u_q] and
// rotor thrusts F1..F3 (F4 = 0, paper frame P of planner/quad_fault_model.hpp) that make the
// vehicle follow (phi, theta, z) and their first two derivatives exactly, given the yaw rate r
// (r is not an output of (9): callers integrate r_dot along the reference).
//
// With s = sin(phi), c = cos(phi), t = tan(theta), C = cos(theta):
//   q = (theta' + r s) / c,  p = phi' - (q s + r c) t                   (eq. (2) solved for p, q)
//   u_f = (m (z'' + g) + k_t z') / (c C)                                  (v_z' row of (3))
//   r'  = r0' + k u_p,  r0' = ((I_x - I_y) p q - k_r r + b u_f) / I_z,  k = -2 b / (l I_z)   (6)
//   theta'' = q' c - q s phi' - r' s - r c phi'  =>  q' = (theta'' + phi' (q s + r c) + r' s) / c
//   phi''   = p' + (q' s + r' c) t + E,  E = (q c - r s) phi' t + (q s + r c) theta' / C^2
//   =>  u_p (1/I_x + k t / c) = phi'' - (I_y - I_z) q r / I_x
//                               - t (s (theta'' + phi' (q s + r c)) + r0') / c - E
//   u_q = I_y q' + (I_x - I_z) p r,   p' = ((I_y - I_z) q r + u_p) / I_x
//   F2 = u_p / l,  F1 = (u_f - F2 - u_q / l) / 2,  F3 = (u_f - F2 + u_q / l) / 2   (inverse of (5))
// Singular when c / I_x = 2 b t / (l I_z) (the same condition as det(J h) = 0 of the NDI law).
// For theta = theta' = theta'' = 0 this is u_p = I_x phi'' + (I_z - I_y) r^2 tan(phi),
// q' = (r' s + r phi' / c) / c, u_q = I_y q' + (I_x - I_z) phi' r (the ASMP/PSMP case).
#include <array>

#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "ftmr/planner/reference.hpp"

namespace ftmr {

struct [[nodiscard]] ReferenceInverse {
  /// kOk; kInvalidInput if an argument is not finite or |phi|, |theta| >= pi/2; kInfeasible if
  /// the inversion is singular (see above). Figures are 0 unless kOk.
  PlanStatus status = PlanStatus::kInvalidInput;
  std::array<double, 3> u{{0, 0, 0}};  ///< [u_f u_p u_q]: N, N m, N m
  std::array<double, 3> F{{0, 0, 0}};  ///< N, rotor thrusts F1, F2, F3 (F4 = 0)
  double p = 0, q = 0;                 ///< rad/s, body rates implied by the reference and r
  double r_dot = 0;                    ///< rad/s^2, yaw acceleration (integrate for r)
  explicit operator bool() const noexcept { return status == PlanStatus::kOk; }
};

/// Inverse dynamics of one reference point at yaw rate r (rad/s). Pure, noexcept, no allocation.
ReferenceInverse reference_inverse_dynamics(const QuadFaultModel& q, const AttitudeReference& ref,
                                            double r) noexcept;

}  // namespace ftmr
