#pragma once
// Attitude Stabilizing Motion Planner (ASMP), Nam et al. Section 4.1, eqs. (24)-(29),
// Propositions 1-2, Lemma 2, Appendices C-E, with docs/papers.md Q5-Q7.
//
// Reference: theta_a = 0, z_d = z(t0), and the quintic (25)
//   phi_a(t) = sum_k a_k tau^k, tau = t - t0 in [0, T],
// with the full boundary conditions (26): phi_a(0) = phi0, phi_a'(0) = phi_dot0,
// phi_a''(0) = phi_ddot0, phi_a(T) = phi_PE, phi_a'(T) = phi_a''(T) = 0 (coefficients (27)).
// Outside [t0, t0 + T] the reference is held: phi0-side values are not extrapolated; for
// t > t0 + T it is phi_PE at rest.
#include <array>

#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/reference.hpp"

namespace ftmr {

/// Roll state at the start of the ASMP (rad, rad/s, rad/s^2).
struct RollInitial {
  double phi = 0, phi_dot = 0, phi_ddot = 0;
};

/// Quintic roll trajectory of eq. (25)/(27).
struct AsmpTrajectory {
  double t0 = 0;      ///< s, start time
  double T = 1;       ///< s, horizon T^A (> 0)
  double phi_pe = 0;  ///< rad, target phi_PE
  std::array<double, 6> a{{0, 0, 0, 0, 0, 0}};  ///< a_0..a_5 of eq. (25), in rad/s^k

  /// phi_a, phi_a', phi_a'' at time t (s); t < t0 gives the t0 values, t > t0 + T gives
  /// (phi_PE, 0, 0). No allocation, no exceptions.
  void eval(double t, double* phi, double* phi_dot, double* phi_ddot) const noexcept;
  /// Full reference: roll from eval(), theta = 0, z = z_d (constant altitude).
  AttitudeReference reference(double t, double z_d) const noexcept;
};

/// Coefficients (27) for horizon T > 0 (s). Not validated (T <= 0 gives non-finite values:
/// callers check T). noexcept, allocation free.
AsmpTrajectory make_asmp(double t0, double T, const RollInitial& init, double phi_pe) noexcept;

/// Critical times of Definition 1 (28), relative to t0 (s), found in closed form for any
/// initial rate/acceleration (docs/papers.md Q6): phi_a'' is a cubic in tau, so
///   t_c1 = argmax phi_a'' and t_c3 = argmin phi_a'' over [0, T] (endpoints or roots of the
///   quadratic phi_a'''), t_c2 = first zero of phi_a'' in (0, T) where it turns negative
///   (closed-form cubic roots); t_c2 = 0 if phi_a''(0) < 0 already, t_c2 = T if phi_a'' never
///   turns negative.
/// For a rest-to-rest quintic these are (3 - sqrt 3) T/6, T/2, (3 + sqrt 3) T/6 (Appendix E).
struct CriticalTimes {
  double tc1 = 0, tc2 = 0, tc3 = 0;       ///< s from t0
  double ddphi_max = 0, ddphi_min = 0;    ///< rad/s^2, phi_a''(tc1), phi_a''(tc3)
};
CriticalTimes critical_times(const AsmpTrajectory& traj) noexcept;

/// Result of the Proposition 2 / eq. (29) test.
struct [[nodiscard]] AsmpFeasibility {
  PlanStatus status = PlanStatus::kInvalidInput;
  const char* message = "";
  CriticalTimes tc;
  double phi_max = 0, phi_min = 0;  ///< rad, extrema of phi_a over [t0, t0 + T]
  double u_r_max = 0, u_r_min = 0;  ///< N m, bar u_r, underline u_r of Lemma 2 (|b| used)
  double u_p_max = 0;               ///< N m, bar u_p of Lemma 2
  double r_max = 0;                 ///< rad/s, sup of bar r(t) (aligned with sign(b))
  double r_low_tc2 = 0;             ///< rad/s, underline r at t_c2, clamped at 0 (docs/papers.md Q6)
  /// Left-hand sides of the three lines of (29) and their limits (feasible iff all hold):
  double line1 = 0, line1_limit = 0;  ///< phi_max <= acos(m g / (2 F_max))
  double line2 = 0, line2_limit = 0;  ///< I_x((I_z-I_y)/I_x r_max^2 tan(phi_max) + phi''(tc1)) <= l F_max
  double line3 = 0;                   ///< (I_z-I_y)/I_x r_low^2 tan(phi_min after tc2) + phi''(tc3) >= 0
  /// Line 3 before t_c2 where phi_a < 0 (rad/s^2, >= 0 required); 1 when phi_a >= 0 on [0, t_c2].
  double line3_neg = 1;
  explicit operator bool() const noexcept { return status == PlanStatus::kOk; }
};

/// Signed margin of the certificate (>= 0 iff f is kOk, for any f from asmp_feasibility with
/// valid inputs): the smallest of the margins of the conditions, each in its own unit (rad for
/// line 1, rad/s^2 for lines 2, 3 and the negative-roll part, rad/s for the Lemma 2 closure).
/// Continuous in T wherever the binding condition is; used as the root-finding function of the
/// horizon search (docs/asmp-horizon.md).
double asmp_margin(const QuadFaultModel& q, const AsmpFeasibility& f) noexcept;

/// Certified feasibility of `traj` per Lemma 2 / Proposition 2 (eq. (29)), generalised as
/// follows (each reduces to the printed formula for a rest-to-rest quintic from r(t0) = 0,
/// 0 <= phi0 <= phi_PE; why the printed one is not sound otherwise: docs/papers.md Q15):
///  * yaw-rate bounds solve (D.1) from the actual initial yaw rate r0 (rad/s):
///      r(t) bounds = u/k_r + (r0 - u/k_r) exp(-k_r (t - t0)/I_z), u = bar u_r or underline u_r;
///  * max|phi_a|, min|phi_a| and max phi_a are the true extrema of the quintic (not phi_PE);
///  * a negative lower bound on r is clamped at 0 before squaring (docs/papers.md Q6);
///  * line 3 uses min over [t_c2, T] of underline r^2 and of tan(phi_a), and if phi_a < 0
///    before t_c2 also requires (I_z-I_y)/I_x r_max^2 tan(min phi_a) + min phi_a'' >= 0 there.
/// Status kOk if all lines hold, kInfeasible (message names the line) otherwise.
AsmpFeasibility asmp_feasibility(const QuadFaultModel& q, const AsmpTrajectory& traj,
                                 double r0) noexcept;

/// Minimal horizon T^A.
struct [[nodiscard]] AsmpHorizon {
  PlanStatus status = PlanStatus::kInvalidInput;
  const char* message = "";
  double T = 0;  ///< s, minimal horizon (valid if status == kOk), to within `tol`
  int certificates = 0;  ///< full evaluations of the certificate (or of the inverse dynamics)
  int bounds = 0;        ///< interval-bound evaluations (HorizonMethod::kPruned only)
  /// The certificate at T (minimal_certified_horizon with status kOk: feasibility.status == kOk),
  /// so a re-plan need not evaluate it again.
  AsmpFeasibility feasibility;
  explicit operator bool() const noexcept { return status == PlanStatus::kOk; }
};

/// How minimal_certified_horizon searches (docs/asmp-horizon.md).
enum class HorizonMethod {
  /// Same geometric grid as kDenseGrid, but whole ranges of grid points are discarded by
  /// closed-form bounds of lines 1-3 of (29) over T-intervals (sound: a discarded T is never
  /// certified), so the first certified grid point is the dense search's; the bracket below it
  /// is then closed by Illinois regula falsi on asmp_margin() instead of bisection.
  kPruned,
  /// Reference: certificate at every grid point in increasing T, then bisection of the first
  /// feasible bracket (about 60 certificates for a typical state).
  kDenseGrid,
};

/// Options of the horizon searches.
struct HorizonSearch {
  double T_min = 0.05;  ///< s, shortest horizon tried (> 0)
  double T_max = 30.0;  ///< s, longest horizon tried (> T_min)
  int grid = 120;       ///< geometric grid points between T_min and T_max (>= 2)
  double tol = 1e-4;    ///< s, tolerance on T of the final bracket (> 0)
  HorizonMethod method = HorizonMethod::kPruned;  ///< certified search only (inverse dynamics: dense)
};

/// Minimal certified horizon: smallest T (on the geometric grid T_k = T_min (T_max/T_min)^(k/(grid-1)),
/// then refined to `tol` between the last infeasible and the first feasible grid point) with
/// asmp_feasibility() ok. search.method selects the pruned search (default) or the dense
/// reference; both find the same first feasible grid point (docs/asmp-horizon.md).
/// kInfeasible if no T in [T_min, T_max] is certified. The returned T is always certified.
/// The certified set is NOT an interval in general (e.g. phi0 = -10 deg -> phi_PE = 30 deg from
/// rest is certified only for T in [1.66, 2.06] s): a 16-point grid misses it, so the
/// grid stays fine (120 points, ratio 1.055) and no monotone bisection over [T_min, T_max] is used.
/// Cost: kDenseGrid about 60 certificate evaluations; kPruned a few interval bounds and about 5
/// certificates (bm_planner BM_HorizonSearch*, docs/asmp-horizon.md). noexcept and allocation free, but the REAL-TIME PATH is a fixed horizon
/// (PlannerOptions::asmp_horizon > 0: one make_asmp + one certificate per re-plan);
/// asmp_horizon = std::nullopt runs this search at every ASMP re-plan (event-triggered, not per step).
AsmpHorizon minimal_certified_horizon(const QuadFaultModel& q, double t0, const RollInitial& init,
                                      double phi_pe, double r0,
                                      const HorizonSearch& search = HorizonSearch{}) noexcept;

/// Inverse dynamics of the reference alone (docs/papers.md Q7): the rotor thrusts the NDI law
/// (12) needs to track (phi_a, theta = 0, z const) with zero tracking error, from
/// reference_inverse_dynamics() (planner/inverse_dynamics.hpp), with the yaw rate integrated by
/// RK4 from r0 along r' of that function (step <= dt), thrusts checked at every step.
struct [[nodiscard]] InverseDynamicsCheck {
  bool within_limits = true;   ///< 0 <= F_i <= F_max over [t0, t0 + T]
  double first_violation = 0;  ///< s from t0 of the first violation (if any)
  double max_excess = 0;       ///< N, largest max(0, -F_i, F_i - F_max)
  double r_end = 0;            ///< rad/s, yaw rate at t0 + T
};
InverseDynamicsCheck asmp_inverse_dynamics(const QuadFaultModel& q, const AsmpTrajectory& traj,
                                           double r0, double dt = 1e-3) noexcept;

/// The dense reference search (HorizonMethod::kDenseGrid whatever search.method says).
AsmpHorizon minimal_certified_horizon_dense(const QuadFaultModel& q, double t0, const RollInitial& init,
                                            double phi_pe, double r0,
                                            const HorizonSearch& search = HorizonSearch{}) noexcept;

/// Smallest horizon (the dense grid search of minimal_certified_horizon_dense) for which the inverse dynamics
/// of the reference stays within 0 <= F_i <= F_max: the horizon at which an NDI-tracked ASMP
/// reference first leaves U, the non-conservative counterpart of eq. (29).
AsmpHorizon minimal_inverse_dynamics_horizon(const QuadFaultModel& q, double t0,
                                             const RollInitial& init, double phi_pe, double r0,
                                             const HorizonSearch& search = HorizonSearch{},
                                             double dt = 1e-3) noexcept;

}  // namespace ftmr
