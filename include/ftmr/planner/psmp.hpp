#pragma once
// Position Stabilizing Motion Planner (PSMP), Nam et al. Section 4.2, eqs. (30)-(35),
// Propositions 3-4, Appendices F-G, with docs/papers.md Q8-Q10.
//
//   phi_d(t) = phi_PE                                      t < t_p
//            = phi_PE + a [cos(omega_p (t - t_p)) - 1]      t >= t_p          (30), (33)
//   theta_d = 0, z_d = const.
// Mean over one period T_PSMP = 2 pi/|omega_p| (Definition 2 with the 1/T factor, docs/papers.md Q9):
//   phi_PSMP = phi_PE - a;  r_PSMP = r_PE(phi_PSMP) (eq. (21)), psi_dot_PSMP by eq. (20).
#include <limits>

#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/reference.hpp"

namespace ftmr {

/// Parameters of one PSMP leg.
struct [[nodiscard]] PsmpPlan {
  PlanStatus status = PlanStatus::kInvalidInput;
  const char* message = "";
  double phi_pe = 0;        ///< rad
  double a = 0;             ///< rad, amplitude of (33)
  double omega = 0;         ///< rad/s, omega_p = psi_dot_PSMP (signed like r_PE), eq. (34)
  double t_p = 0;           ///< s, switching time, eq. (34) with atan2 and psi_dot_PE (docs/papers.md Q8)
  double heading = 0;       ///< rad, atan2(y_d - y, x_d - x): desired mean direction
  double phi_psmp = 0;      ///< rad, phi_PE - a
  double r_psmp = 0;        ///< rad/s
  double psi_dot_psmp = 0;  ///< rad/s
  double a_max = 0;         ///< rad, bound (35) with the corrected sign (docs/papers.md Q10)
  double a_max_printed = 0; ///< rad, (35) as printed (beta2 - I_x psi_dot^2); +inf shown as 0 if <= 0
  double mean_speed = 0;    ///< m/s, (F.7): m g a / (2 k_t cos^2 phi_PE)
  double distance = 0;      ///< m, |(x_d, y_d) - (x, y)| at planning time
  explicit operator bool() const noexcept { return status == PlanStatus::kOk; }

  /// phi_d and derivatives at t (theta_d = 0, z = z_d). noexcept, allocation free.
  AttitudeReference reference(double t, double z_d) const noexcept;
};

/// Amplitude bound (35): a <= min((l F_max - beta1)/(I_x psi_dot^2), beta1/(beta2 + I_x psi_dot^2)),
/// beta1 = (I_z - I_y) r^2 tan(phi), beta2 = 2 (I_z - I_y) r^2 sec^2(phi), at (phi, r, psi_dot)
/// = PSMP means. `printed` selects the printed sign (beta2 - I_x psi_dot^2) for comparison
/// (returns +inf when that denominator is <= 0, i.e. no bound).
double psmp_amplitude_bound(const QuadFaultModel& q, double phi_psmp, double r_psmp,
                            double psi_dot_psmp, bool printed = false) noexcept;

/// Mean-velocity magnitude (F.7), m/s.
double psmp_mean_speed(const QuadFaultModel& q, double phi_pe, double a) noexcept;

/// Designs a PSMP leg from time t0 at position (x, y) with yaw psi, flying at the PE `pe`
/// toward (x_d, y_d):
///   heading = atan2(y_d - y, x_d - x); psi(t) = psi + psi_dot_PE (t - t0) until t_p;
///   t_p = earliest time >= t_earliest with psi(t_p) = heading + pi/2 (mod 2 pi)   (34, docs/papers.md Q8);
///   a   = 2 k_t cos^2(phi_PE) d / (m g duration)  (34 with t_f - t_p = duration), then
///   a   = min(a, amplitude_fraction * a_max, max_amplitude)  (35, docs/papers.md Q10), a_max at
///         phi_PSMP = phi_PE - a (eight fixed-point passes, since psi_dot_PSMP depends on a);
///         max_amplitude (rad, > 0, +inf = none) is an extra cap (PlannerOptions::max_amplitude);
///   omega_p = frequency_factor * psi_dot_PSMP  (34 with frequency_factor = 1).
/// duration <= 0 means "as fast as allowed": a = amplitude_fraction * a_max.
/// fixed_amplitude > 0 (rad) replaces the amplitude rule: a = fixed_amplitude whatever (34),
/// amplitude_fraction and max_amplitude say; a_max is still evaluated at that a but not enforced
/// (the authors' code, docs/authors-code.md A1: a = 0.02 rad, omega_p = 1.0004 psi_dot_PSMP).
/// kInfeasible if the bound is <= 0 (designed amplitude only) or the PSMP mean state is infeasible.
/// `free_amplitude` (optional, from psmp_free_amplitude for the same q, pe and amplitude_fraction) skips
/// the fixed-point passes when the leg's a (34, with max_amplitude) limits none of them: the
/// plan is the same, bit for bit.
struct PsmpFreeAmplitude;
PsmpPlan design_psmp(const QuadFaultModel& q, const PeriodicEquilibrium& pe, double t0, double x,
                     double y, double psi, double x_d, double y_d, double t_earliest, double duration,
                     double amplitude_fraction,
                     double max_amplitude = std::numeric_limits<double>::infinity(),
                     double fixed_amplitude = 0.0, double frequency_factor = 1.0,
                     const PsmpFreeAmplitude* free_amplitude = nullptr) noexcept;

/// The fixed-point passes of design_psmp without the leg's limit (34) (a_req = +inf): the
/// amplitude the bound (35) alone sets at this PE and fraction, and the largest a the passes
/// used. A leg whose a_req is >= a_used_max takes exactly this result (min(a_req, x) = x at
/// every pass), so a planner computes it once (Planner, at construction) instead of per leg.
struct PsmpFreeAmplitude {
  bool valid = false;        ///< the passes ended with an amplitude (else design_psmp iterates)
  double phi_pe = 0;         ///< rad, the PE it was computed for
  double frac = 0;           ///< the amplitude_fraction it was computed for
  double a_used_max = 0;     ///< rad, largest a of the passes
  double a = 0, phi_psmp = 0, r_psmp = 0, psi_dot_psmp = 0, a_max = 0, a_max_printed = 0;  ///< as PsmpPlan
};
PsmpFreeAmplitude psmp_free_amplitude(const QuadFaultModel& q, const PeriodicEquilibrium& pe,
                                      double amplitude_fraction) noexcept;

}  // namespace ftmr
