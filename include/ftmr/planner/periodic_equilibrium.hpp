#pragma once
// Periodic equilibrium (PE) of the quadrotor of Nam et al. after losing rotor R4, with
// theta_PE = 0 (Section 4, eqs. (18)-(21), Appendix B), in the paper frame P
// (planner/quad_fault_model.hpp). All functions are pure, noexcept and allocation free.
//
// At the PE (phi = phi_PE, theta = 0, p = 0, constant q, r, z):
//   theta_dot = q cos(phi) - r sin(phi) = 0      =>  q_PE = r_PE tan(phi_PE)
//   p_dot = 0                                    =>  u_p = (I_z - I_y) r_PE^2 tan(phi_PE)
//   q_dot = 0 (p = 0)                            =>  u_q = 0, i.e. F1 = F3
//   v_z_dot = 0                                  =>  u_f = m g / cos(phi_PE)
//   r_dot = 0, eq. (6)                           =>  k_r r_PE = b (u_f - 2 u_p / l)   (B.1)-(B.4)
// (B.4) is solved in the cancellation-free form (docs/papers.md Q4)
//   r_PE = sgn(b) * 2 c / (k + sqrt(k^2 + 4 a c)),  a = 2 (I_z - I_y) tan(phi)/l, k = k_r/|b|,
//   c = m g / cos(phi),
// which equals eq. (21) for phi != 0 and b m g / k_r at phi = 0 without a branch.
#include <array>

#include "ftmr/planner/quad_fault_model.hpp"

namespace ftmr {

/// Outcome of a planner computation. Messages are static strings (no allocation).
enum class PlanStatus {
  kOk,
  kInfeasible,    ///< physically impossible or outside a certified bound (see message)
  kInvalidInput,  ///< non-finite or out-of-domain argument (see message)
};

/// Human-readable name of a status ("ok", "infeasible", "invalid_input").
const char* to_string(PlanStatus s) noexcept;

/// The PE for one roll angle. Every figure is finite whenever status == kOk; when the
/// vehicle cannot hover or phi is infeasible the figures are still filled in where they are
/// defined (for diagnostics) but the status says kInfeasible.
struct [[nodiscard]] PeriodicEquilibrium {
  PlanStatus status = PlanStatus::kInvalidInput;
  const char* message = "";
  double phi = 0;          ///< rad, phi_PE (theta_PE = 0)
  double p = 0;            ///< rad/s, body rate p at the PE (always 0)
  double q = 0;            ///< rad/s, q_PE = r_PE tan(phi_PE)
  double r = 0;            ///< rad/s, r_PE, eq. (21) (sign of b)
  double psi_dot = 0;      ///< rad/s, eq. (20): r_PE (tan phi sin phi + cos phi) = r_PE / cos phi
  double radius = 0;       ///< m, eq. (19): g tan(phi) / psi_dot^2 (drag neglected)
  double radius_drag = 0;  ///< m, exact orbit with translational drag:
                           ///<   m g tan(phi) / (|psi_dot| sqrt(k_t^2 + m^2 psi_dot^2))
  double speed = 0;        ///< m/s, horizontal speed on the drag-corrected orbit = |psi_dot| radius_drag
  double period = 0;       ///< s, eq. (19): 2 pi / |psi_dot|
  double u_f = 0;          ///< N, m g / cos(phi)
  double u_p = 0;          ///< N m, (I_z - I_y) r^2 tan(phi)
  double u_q = 0;          ///< N m, 0
  double u_r = 0;          ///< N m, b (u_f - 2 u_p / l) = k_r r
  std::array<double, 3> F{{0, 0, 0}};  ///< N, rotor thrusts F1, F2, F3 by eq. (5); F4 = 0
  double margin = 0;       ///< N, min_i min(F_i, F_max - F_i): saturation margin (Remark 4)
  explicit operator bool() const noexcept { return status == PlanStatus::kOk; }
};

/// Signed PE yaw rate r_PE(phi) (rad/s), cancellation-free root of (B.4). Returns 0 if the
/// quadratic has no real root (then periodic_equilibrium() reports kInfeasible).
double pe_yaw_rate(const QuadFaultModel& q, double phi) noexcept;
/// The same from tan(phi) and cos(phi) (pe_yaw_rate(q, phi) is this with std::tan(phi),
/// std::cos(phi): bit-identical), for callers that hold them already (design_psmp).
double pe_yaw_rate_tc(const QuadFaultModel& q, double tan_phi, double cos_phi) noexcept;

/// PE for phi_PE (rad), theta_PE = 0. Status kInfeasible if no PE exists (k_r <= 0 or b == 0) or
/// if a rotor thrust leaves [0, F_max] at this phi_PE (docs/papers.md Q2; 2 F_max < m g alone
/// does not make every phi_PE infeasible, see PeRange); kInvalidInput if phi is not finite or
/// |phi| >= pi/2.
PeriodicEquilibrium periodic_equilibrium(const QuadFaultModel& q, double phi_pe) noexcept;

/// Allowable phi_PE range.
struct [[nodiscard]] PeRange {
  PlanStatus status = PlanStatus::kInvalidInput;
  const char* message = "";
  /// Exact range (docs/papers.md Q2): the first connected set [phi_min, phi_max] of phi in
  /// [0, pi/2) on which 0 <= F_i <= F_max (i = 1..3) holds at the PE; ends found by bisection to
  /// 1e-14 rad. phi_min = 0 whenever phi_PE = 0 is feasible (F1 = F3 = m g / 2 <= F_max). A
  /// vehicle with 2 F_max < m g can still have a PE: at phi_PE > 0 the rotor opposite the lost one
  /// carries F2 = u_p / l > 0 and F1 = F3 = (m g / cos(phi) - F2) / 2 can dip below F_max; then
  /// phi_min > 0 (limiting_constraint_min = 11).
  double phi_min = 0, phi_max = 0;
  /// true if no further feasible phi exists in (phi_max, pi/2) (checked on a 4000-point grid).
  bool connected = true;
  /// Which constraint ends the range at phi_max: 1..3 = rotor F1..F3, +10 for the upper limit
  /// F_max, +0 for the lower limit 0 (e.g. 12 = F2 reaches F_max); 20 if no PE yaw rate exists
  /// beyond phi_max ((B.4) has no real root: possible only with I_z < I_y); 0 if phi_max is the
  /// end of the domain.
  int limiting_constraint = 0;
  /// Same code for the constraint violated just below phi_min (2 = F2 >= 0 when phi_min = 0).
  int limiting_constraint_min = 2;
  /// Diagnosis when status == kInfeasible because of the rotor limits: the phi_PE with the largest
  /// saturation margin min_i min(F_i, F_max - F_i) found (grid + golden-section refinement), that
  /// margin (< 0, N) and the code of the constraint that sets it. 0 otherwise.
  double best_phi = 0, best_margin = 0;
  int best_limiting_constraint = 0;
  /// Paper, eq. (29) first line (with (22)): 0 <= phi_PE <= acos(m g / (2 F_max)); phi_max_paper
  /// = 0 when 2 F_max < m g (the printed condition then admits no phi_PE).
  double phi_min_paper = 0, phi_max_paper = 0;
  explicit operator bool() const noexcept { return status == PlanStatus::kOk; }
};

/// Allowable phi_PE range; status kInfeasible if no phi_PE in [0, pi/2) admits a PE within the
/// rotor limits (then best_* say how close the best phi_PE comes).
PeRange pe_phi_range(const QuadFaultModel& q) noexcept;

}  // namespace ftmr
