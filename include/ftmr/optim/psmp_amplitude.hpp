#pragma once
// Optimal PSMP amplitude a (Nam et al., Remark 5: large a = fast, small a = more margin).
//
// Reference (30)/(33) from the PE at phi_PE (planner/psmp.hpp, PsmpPlan::reference):
//   phi_d(tau) = phi_PE + a (cos(omega tau) - 1),  theta_d = 0,  z_d const,  tau = t - t_p >= 0,
// omega = psi_dot_PSMP (eq. 34), PSMP means phi_PSMP = phi_PE - a, r_PSMP = r_PE(phi_PSMP),
// psi_dot_PSMP by eq. (20) (taken from periodic_equilibrium(q, phi_PE - a)).
//
// Rotor thrusts along the reference (psmp_reference_thrusts) are the NDI inversion (12) of the
// reference with zero tracking error, planner/inverse_dynamics.hpp (reference_inverse_dynamics,
// the same function the planner's asmp_inverse_dynamics uses). With theta = theta' = theta'' = 0:
//   p = phi',  q = r tan(phi),  u_f = m g / cos(phi),  u_p = I_x phi'' + (I_z - I_y) r^2 tan(phi),
//   r' = (-k_r r + b (u_f - 2 u_p / l)) / I_z          (integrated by RK4 from r(t_p) = r_PE),
//   q' = (r' sin(phi) + r phi' / cos(phi)) / cos(phi),  u_q = I_y q' + (I_x - I_z) p r,
//   F2 = u_p / l,  F1 = (u_f - F2 - u_q / l) / 2,  F3 = (u_f - F2 + u_q / l) / 2
// ((I_x - I_y) p q / I_z is added to r' when I_x != I_y).
// The PSMP saturation margin of amplitude a is
//   M_PSMP(a) = min over tau in [0, periods * 2 pi/|omega|] and i = 1..3 of min(F_i, F_max - F_i).
//
// Objective (psmp_amplitude):
//  * a_bound  = the largest a > 0 with  a <= A35(a), A35 = corrected bound (35)
//    (docs/papers.md Q10, planner psmp_amplitude_bound) evaluated at the PSMP means of that a; found by a scan
//    of a in (0, phi_PE] and bisection on A35(a) - a.
//  * a_margin = sup { a in (0, a_bound] : M_PSMP(a') >= margin for every a' in (0, a] }, the
//    fastest amplitude that keeps `margin` newtons from both thrust limits along the whole
//    reference (scan of scan_points amplitudes, then bisection to `tolerance`).
//  * Without a required travel time: a_opt = a_margin (fastest admissible), travel time
//    = distance / |v_PSMP(a_opt)| with the first-order mean speed (F.7) m g a / (2 k_t cos^2 phi_PE).
//  * With a required travel time T: a_opt = a_required = 2 k_t cos^2(phi_PE) distance / (m g T)
//    (eq. (34) with t_f - t_p = T), the smallest amplitude that arrives in time by (F.7), i.e. the
//    most margin; status kTooSlow if a_required > a_margin.
// (F.7) is first order in a: closed-loop speeds can be noticeably lower (docs/papers.md Q11).
#include <array>
#include <optional>
#include <string>

#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr {

struct PsmpThrustOptions {
  int periods = 10;            ///< PSMP periods evaluated from t_p (>= 1): transient of r included
  int steps_per_period = 400;  ///< RK4 steps per period (>= 20); thrusts checked at every node

  /// True if valid; otherwise false and "<key>: expected ..., got ..." in *why (may be null).
  bool IsValid(std::string* why) const;
};

struct [[nodiscard]] PsmpThrustProfile {
  bool ok = false;             ///< false if the PE at phi_PE or phi_PE - a does not exist
  std::string message;
  double omega = 0;            ///< rad/s, psi_dot_PSMP used as omega_p
  double duration = 0;         ///< s, evaluated span from t_p
  double min_margin = 0;       ///< N, M_PSMP(a)
  double t_min_margin = 0;     ///< s from t_p where it occurs
  std::array<double, 3> F_min{{0, 0, 0}}, F_max{{0, 0, 0}};  ///< N, extrema of F_1..F_3
  double r_min = 0, r_max = 0; ///< rad/s, extrema of the yaw rate
};

/// Rotor thrusts along the PSMP reference of amplitude a >= 0 (rad) at phi_pe (rad).
/// Throws std::invalid_argument for invalid options or non-finite / negative a.
PsmpThrustProfile psmp_reference_thrusts(const QuadFaultModel& q, double phi_pe, double a,
                                         const PsmpThrustOptions& options = {});

struct PsmpAmplitudeOptions {
  double margin = 1.0;                ///< N, required saturation margin along the PSMP (>= 0)
  double distance = 10.0;             ///< m, distance to fly (> 0)
  std::optional<double> travel_time;  ///< s, required travel time (> 0) if set
  int scan_points = 200;              ///< amplitudes scanned before bisection (>= 10)
  double tolerance = 1e-7;            ///< rad, bisection tolerance on a (in (0, 1e-3])
  PsmpThrustOptions thrusts;

  /// True if valid; otherwise false and "<key>: expected ..., got ..." in *why (may be null).
  bool IsValid(std::string* why) const;
};

enum class PsmpAmplitudeStatus {
  kOk,
  kInvalidPe,           ///< phi_PE is not an allowable PE
  kNoBound,             ///< no a > 0 satisfies the corrected (35)
  kMarginUnattainable,  ///< even a -> 0 (the PE itself) has less than `margin` newtons
  kTooSlow,             ///< required travel time needs a > a_margin
};
const char* to_string(PsmpAmplitudeStatus s);

struct [[nodiscard]] PsmpAmplitudeReport {
  PsmpAmplitudeStatus status = PsmpAmplitudeStatus::kInvalidPe;
  std::string message;
  double phi_pe = 0;             ///< rad
  double margin_pe = 0;          ///< N, saturation margin at the PE (a = 0)
  double a_bound = 0;            ///< rad, largest a with a <= A35(a), corrected (35)
  double a_margin = 0;           ///< rad, largest a keeping `margin` along the PSMP (<= a_bound)
  double margin_at_a_margin = 0; ///< N, M_PSMP(a_margin)
  bool travel_time_requested = false;
  double a_required = 0;         ///< rad, (34) for the requested travel time (0 if none)
  double a_opt = 0;              ///< rad, chosen amplitude (see header comment)
  double margin_at_a_opt = 0;    ///< N, M_PSMP(a_opt)
  double mean_speed = 0;         ///< m/s, (F.7) at a_opt
  double travel_time = 0;        ///< s, distance / mean_speed (0 if a_opt = 0)
  double omega = 0;              ///< rad/s, psi_dot_PSMP at a_opt
  int thrust_evaluations = 0;    ///< psmp_reference_thrusts calls
  explicit operator bool() const { return status == PsmpAmplitudeStatus::kOk; }
};

/// Solves the amplitude problem above. Throws std::invalid_argument for invalid options.
PsmpAmplitudeReport psmp_amplitude(const QuadFaultModel& q, double phi_pe,
                                   const PsmpAmplitudeOptions& options = {});

/// A35(a): corrected bound (35) at the PSMP means of amplitude a (rad); -1 if the PE at
/// phi_pe - a does not exist.
double psmp_bound_at(const QuadFaultModel& q, double phi_pe, double a);

}  // namespace ftmr
