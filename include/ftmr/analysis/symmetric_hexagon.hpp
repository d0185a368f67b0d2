#pragma once
// Closed forms of Giribet et al. for the symmetric hexagon: rotor i (1-based) at
// l (cos a_i, sin a_i, 0), a_i = (i-1) 60 deg, rotors 1,3,5 CW (s = +1), 2,4,6 CCW (s = -1),
// axis e_i = -cos(theta) d_i + sin(theta) z (docs/papers.md H1), T_i = k_f u_i,
// reaction torque s_i k_t u_i e_i. Used as cross-checks of the numeric analysis; the library
// itself never relies on them.
#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"

namespace ftmr::analysis {

struct HexagonParams {
  double arm_length = 0.275;       ///< l [m] (Table I)
  double k_f = 0.0667;             ///< thrust per command unit [N/%] (Table I)
  double k_t = 0.0346;             ///< reaction torque per command unit [N m/%] (Table I)
  bool IsValid(std::string* why) const;  ///< all finite and > 0, else false and the field in *why
};

/// Airframe with the hexagon geometry above at tilt theta [rad]; body from Table I
/// (m = 1.4 kg, I = diag(0.06, 0.06, 0.12)), moment_ratio = k_t / k_f, commands 0..100 %.
Airframe make_symmetric_hexagon(const HexagonParams& p, double theta);

/// Eq. (2): A(theta), 3 x 6, printed entries.
Eigen::Matrix<double, 3, 6> eq2_torque_map(const HexagonParams& p, double theta);

/// Eq. (3): det(A~_2 A~_2^T) = 27/4 k_t^2 s^2 [c(2 theta)(k_t^2 - l^2 k_f^2) + l^2 k_f^2 + k_t^2]^2.
double eq3_determinant(const HexagonParams& p, double theta);

/// alpha = k_t / (sqrt(3) l k_f tan(theta)) (below eq. (5)).
double eq5_alpha(const HexagonParams& p, double theta);

/// Eqs. (4)-(5): w in N(A~_2) with w_2 = 1 and free w_4 (columns = rotors 1,3,4,5,6).
Eigen::Matrix<double, 5, 1> eq45_kernel_vector(const HexagonParams& p, double theta, double w4);

/// Singular angle theta_s in (0, pi/2): tan(theta_s) = k_t / (sqrt(3) l k_f) (alpha = 1,
/// Remark 2 with docs/papers.md H9); pi - theta_s is its mirror.
double singular_angle(const HexagonParams& p);

/// Remark 1: ||c_i|| = 1/(6 s) sqrt(((s^2 (l^2 k_f^2 + 4 k_t^2) + k_t^2 c^2) / (l^2 k_f^2 k_t^2 s^2 + k_t^4 c^2)).
double remark1_row_norm(const HexagonParams& p, double theta);

/// Lemma 3: v_min = k_f q_max sqrt(...) (same radicand as remark1_row_norm) [N].
double lemma3_min_thrust(const HexagonParams& p, double theta, double q_max);

/// Lemma 4 proof: N (5 entries) for the failure of rotor 1, remaining rotors 2..6 in order [%/N].
Eigen::Matrix<double, 5, 1> lemma4_N(const HexagonParams& p, double theta);

}  // namespace ftmr::analysis
