#pragma once
// "After losing these rotors, can it still hover - still, or spinning?" for any airframe the loader
// accepts and any failure set. Physics, frames and units: equilibrium/hover_model.hpp.
//
// Each failure set is classified four ways, the verdict being the best that exists:
//   1. controllable - hover with full attitude control: the positive-kernel LP of Giribet et al.
//      (analysis/fault_tolerance.hpp) on the healthy rotors' torque map passes AND a still hover
//      exists with a positive saturation margin (then every small torque is available around it);
//   2. still       - constant attitude, zero torque, |f| = m g within the rotor limits (the body
//      tilts until the thrust is vertical); best saturation margin and its tilt;
//   3. spinning    - relaxed hover (E1)-(E4): a steady spin about a world-vertical axis, either
//      sense, |Omega| <= max_rate, orbit radius <= max_orbit_radius; the saturation margin
//      min_i min(F_i - F_lo,i, F_hi,i - F_i) is maximised over the whole family (n, Omega, F) by
//      Ipopt and by NLopt SLSQP, from multi-start seeds (the best diverse points of an exact LP
//      scan over a grid of tilt directions and yaw rates, relaxed_hover_lp), and the two optima
//      must agree to agreement_tolerance;
//   4. none        - with the reason (which constraint cannot be met).
// Margins are in newtons of rotor thrust (k_i x command). No NaN is ever reported: every figure
// that does not exist is an empty optional with a reason.
//
// For a 4-rotor airframe that quad_fault_model accepts (Nam et al.'s symmetric quadrotor) with one
// rotor lost, the spinning result also carries the theta_PE = 0 optimum of optimise_phi_pe
// (optim/phi_pe_optimiser.hpp) and whether the wider family beats it.
#include <optional>
#include <string>
#include <vector>

#include "ftmr/analysis/fault_tolerance.hpp"
#include "ftmr/core/airframe.hpp"
#include "ftmr/equilibrium/hover_model.hpp"
#include "ftmr/equilibrium/verdict_robustness.hpp"

namespace ftmr::equilibrium {

/// Margin (fraction of the largest rotor limit max_i F_hi,i) at which the search for the least
/// yaw damping stops (HoverAfterFailureOptions::yaw_damping_*).
inline constexpr double kYawDampingMarginTolerance = 1e-3;

struct HoverAfterFailureOptions {
  /// rad/s, cap on the yaw rate |Omega| of a spinning hover (> 0). A vehicle without yaw drag
  /// (k_r = 0) often gains margin the faster it spins; its optimum then sits on this cap
  /// (rate_at_cap says so).
  double max_rate = 50.0;
  /// m, cap on the orbit radius of a spinning hover (> 0); at Omega -> 0 it forces the lateral
  /// force to vanish (the still hover).
  double max_orbit_radius = 1.0;
  /// Multi-start: NLopt runs from the `starts` best diverse seeds per sense of rotation (and for
  /// the still hover), Ipopt from the first `ipopt_starts` of them (an Ipopt solve costs 10-100 x
  /// an SLSQP solve here). Then each solver is restarted once from the other's best point if that
  /// is better (exchange), so that a disagreement means a solver rejects the other's optimum.
  /// 1 <= ipopt_starts <= starts <= 100.
  int starts = 6;
  int ipopt_starts = 2;
  /// N, the Ipopt and NLopt optima must agree to this (> 0).
  double agreement_tolerance = 1e-6;
  /// Solver tolerance (scaled) and iteration limit (NlpSettings: Ipopt iterations, NLopt
  /// evaluations).
  double solver_tolerance = 1e-9;
  int max_iterations = 300;
  /// Seed scan: tilts 0, max_tilt / scan_tilts, ..., max_tilt (rad) x scan_azimuths azimuths,
  /// scan_rates yaw rates per sense (uniform in (0, max_rate]).
  int scan_tilts = 5;
  double scan_max_tilt = 1.3962634015954636;  // 80 deg
  int scan_azimuths = 12;
  int scan_rates = 10;
  /// Positive-kernel LP options (controllable hover).
  analysis::PositiveKernelOptions kernel;
  /// Compare with optimise_phi_pe where quad_fault_model applies.
  bool compare_theta_pe_zero = true;
  /// Yaw-damping study (SpinningHover::yaw_damping, yaw_damping_study below). classify_failure
  /// runs it only for an airframe with no yaw damping at all (body drag_yaw = 0 and no rotor drag,
  /// Airframe::has_rotor_drag() false) and a verdict of spinning or none (a still hover does not
  /// move, so no damping changes it): the spinning search is repeated with the body yaw damping
  /// k_r (N m s/rad) set to yaw_damping_points values 0, K / (p - 1), ..., K on
  ///   K = yaw_damping_range * k_ref,   k_ref = m g max_i |A_tau[z, i]| / max_rate,
  /// (A_tau[z, i]: yaw torque per N of healthy rotor i, N m/N; k_ref is the damping whose torque
  /// at the rate cap equals the weight carried by the most yaw-effective rotor), and the least
  /// k_r with a spinning hover of margin >= 0 is searched (safeguarded false position) until its
  /// margin is <= kYawDampingMarginTolerance * max_i F_hi,i or the bracket is narrower than
  /// yaw_damping_tolerance * K. Each search is the classification's spinning search with
  /// `yaw_damping_starts` NLopt and `yaw_damping_ipopt_starts` Ipopt starts per sense (plus the
  /// exchange start; fewer than starts / ipopt_starts: the study runs ~20 searches per case).
  /// yaw_damping_points = 0 turns the study off, else in [3, 50]; yaw_damping_range in (0, 1000];
  /// yaw_damping_tolerance in [1e-6, 0.1]; 1 <= yaw_damping_starts <= 100,
  /// 0 <= yaw_damping_ipopt_starts <= yaw_damping_starts.
  int yaw_damping_points = 9;
  double yaw_damping_range = 4.0;
  double yaw_damping_tolerance = 1e-4;
  int yaw_damping_starts = 2;
  int yaw_damping_ipopt_starts = 0;
  /// Geometry-error robustness of controllable / still verdicts and the survival threshold
  /// (verdict_robustness.hpp, docs/verdict-robustness.md).
  VerdictRobustnessOptions robustness;

  /// true if the conditions above hold, else false and "<field>: expected ..., got ..." in *why
  /// (core/validation.hpp).
  bool IsValid(std::string* why) const;
};

enum class Verdict { kControllable, kStill, kSpinning, kNone };
/// "controllable", "still", "spinning", "none".
const char* to_string(Verdict v);

/// Outcome of one back-end over all its starts.
struct SolverSummary {
  std::string solver;        ///< "ipopt" or "nlopt-slsqp"
  int starts = 0;            ///< NLP solves run
  int converged = 0;         ///< of which converged to a point that passes the feasibility re-check
  std::optional<double> margin;  ///< N, best re-checked margin (seeds and exchange start)
  std::optional<double> margin_from_seeds;  ///< N, the same over the seeded starts only
  int iterations = 0;        ///< summed over the starts
  double time_ms = 0;        ///< summed over the starts
  std::string message;       ///< status of the best start (or of the last one)
};

struct ControllableHover {
  bool fault_tolerant = false;          ///< positive-kernel test passed (rank 3, t* > tolerance)
  analysis::KernelStatus status = analysis::KernelStatus::kNoKernel;
  std::optional<double> kernel_margin;  ///< t* of the LP (dimensionless, <= 1/m); empty if infeasible
  bool hover = false;                   ///< fault_tolerant and a still hover with margin > 0
  std::string reason;
};

struct StillHover {
  bool exists = false;
  std::optional<double> margin;     ///< N, best saturation margin
  std::optional<double> tilt;       ///< rad, angle between the thrust f and z_B at that point
  Eigen::VectorXd thrusts;          ///< N, all rotors (failed ones 0); empty if !exists
  Vec3 up = Vec3::UnitZ();          ///< world up seen in B (= f / |f|)
  double max_zero_torque_force = 0; ///< N, largest |A_f F| with zero torque within the limits
  std::string reason;               ///< why not (or a note)
  SolverSummary ipopt, nlopt;
  bool solvers_agree = false;
  double disagreement = 0;          ///< N, |margin_ipopt - margin_nlopt| (0 if either is missing)
};

/// Nam et al.'s theta_PE = 0 family (optimise_phi_pe), where it applies.
struct ThetaPeZero {
  bool applies = false;             ///< quad_fault_model accepted the airframe and failure
  std::optional<double> margin;     ///< N
  std::optional<double> phi_pe;     ///< rad
  std::string reason;
};

/// What sets a spinning result's margin (the reported hover's, or when none exists the best
/// point found): the vehicle (no cap of the search active), or the cap max_rate and/or
/// max_orbit_radius of HoverAfterFailureOptions (--max-rate, --max-orbit-radius): then the figure
/// is the cap's, not the vehicle's, and a higher cap may change it. kNotFound: no solver converged.
/// A yaw rate on its cap does not decide when the balances do not depend on the rate there
/// (upright, no yaw damping, no gyroscopic torque: any rate gives the same hover).
enum class SpinLimit { kNotFound, kVehicle, kRateCap, kRadiusCap, kRateAndRadiusCaps };
/// "not_found", "vehicle", "rate_cap", "radius_cap", "rate_and_radius_caps".
const char* to_string(SpinLimit l);

/// One point of the yaw-damping sweep: the spinning search with body drag_yaw = yaw_damping.
struct YawDampingPoint {
  double yaw_damping = 0;          ///< N m s/rad, k_r
  std::optional<double> margin;    ///< N, best margin found (< 0: no hover); empty if no solver converged
  double yaw_rate = 0;             ///< rad/s, of that point (0 if none)
  bool rate_at_cap = false;        ///< |yaw_rate| = max_rate
  bool exists = false;             ///< a spinning hover with margin >= 0 (within 1e-9 max F_hi)
};

/// The spinning verdict as a function of the body yaw damping k_r (options: yaw_damping_*).
struct YawDampingStudy {
  bool computed = false;
  std::string reason;                     ///< why not computed, or a note on the result
  double range_max = 0;                   ///< N m s/rad, K (upper end of the sweep)
  double reference = 0;                   ///< N m s/rad, k_ref
  std::vector<YawDampingPoint> sweep;     ///< k_r = 0, K / (p - 1), ..., K
  /// N m s/rad, the least k_r in [0, K] with a spinning hover of margin >= 0 (0 if one exists
  /// without damping): the upper end of a bracket whose lower end (bracket_below) has none, with
  /// margin_at_min <= margin_tolerance or a bracket narrower than yaw_damping_tolerance * K. Searched below the first sweep point that has one, so a window of hover
  /// narrower than the sweep step K / (p - 1) below it could be missed. Empty with min_reason if
  /// no sweep point has a hover.
  std::optional<double> min_yaw_damping;
  std::optional<double> margin_at_min;    ///< N, margin at min_yaw_damping (>= 0)
  std::optional<double> bracket_below;    ///< N m s/rad, lower end of the final bracket (no hover there)
  double margin_tolerance = 0;            ///< N, kYawDampingMarginTolerance * max_i F_hi,i
  std::string min_reason;
};

struct SpinningHover {
  bool exists = false;
  std::optional<double> margin;     ///< N, best saturation margin over the family
  Vec3 up = Vec3::UnitZ();          ///< n: world up seen in B
  double yaw_rate = 0;              ///< rad/s, Omega = psi_dot (> 0 counter-clockwise from above)
  Vec3 body_rate = Vec3::Zero();    ///< rad/s, w_B = Omega n
  double tilt = 0;                  ///< rad, angle between z_B and the world vertical
  Eigen::VectorXd thrusts;          ///< N, all rotors (failed ones 0); empty if no point found
  double orbit_radius = 0;          ///< m, |f_h| / (|Omega| sqrt(k_t^2 + m^2 Omega^2))
  double orbit_speed = 0;           ///< m/s
  int sense = 0;                    ///< +1 counter-clockwise, -1 clockwise (seen from above), 0 none
  bool rate_at_cap = false;         ///< |Omega| = max_rate at the optimum (or the best point found)
  bool radius_at_cap = false;       ///< orbit radius = max_orbit_radius there
  /// Rotor drag in the balances (equilibrium/drag_hover.hpp): then the CoM offset from the spin
  /// axis (m, B, perpendicular to up; |orbit_offset| = orbit_radius) and the rotor speeds
  /// omega_i = sqrt(F_i / k_w,i) (rad/s, all rotors, failed ones 0) are filled.
  bool rotor_drag = false;
  Vec3 orbit_offset = Vec3::Zero();
  Eigen::VectorXd rotor_speeds;
  std::optional<double> margin_ccw, margin_cw;  ///< N, best margin per sense (may be < 0)
  std::string reason_ccw, reason_cw;            ///< why margin_ccw / margin_cw is empty
  /// What sets the margin (the hover's, or the best point's when none exists; kNotFound if no
  /// solver converged). rate_at_cap and radius_at_cap above refer to the same point.
  SpinLimit decided_by = SpinLimit::kNotFound;
  YawDampingStudy yaw_damping;      ///< the verdict as a function of k_r (see the options)
  std::string reason;               ///< why not (or a note)
  SolverSummary ipopt, nlopt;
  bool solvers_agree = false;
  double disagreement = 0;          ///< N
  ThetaPeZero theta_pe_zero;
  bool beats_theta_pe_zero = false; ///< margin > theta_pe_zero.margin + agreement_tolerance
};

struct FailureCase {
  std::vector<int> failed;          ///< 0-based, sorted
  Verdict verdict = Verdict::kNone;
  std::string verdict_reason;
  ControllableHover controllable;
  StillHover still;
  SpinningHover spinning;
  VerdictRobustness robustness;     ///< controllable / still verdicts only (verdict_robustness.hpp)
};

struct HoverAfterFailureReport {
  std::string airframe;             ///< name
  int num_rotors = 0;
  double weight = 0;                ///< N
  HoverAfterFailureOptions options;
  std::vector<FailureCase> cases;
};

/// How a case counts in a survival headline (docs/verdict-robustness.md §7), with threshold_N =
/// survival_margin_fraction x the largest rotor thrust limit (survival_threshold):
///   kSurvived  a verdict other than none with margin > threshold_N, not fragile;
///   kBoundary  a verdict other than none with margin <= threshold_N (fragile or not);
///   kFragile   margin > threshold_N but fragile (controllable / still only: spinning verdicts are
///              not analysed for geometry error);
///   kLost      verdict none.
enum class Survival { kSurvived, kBoundary, kFragile, kLost };
/// "survived", "boundary", "fragile", "lost".
const char* to_string(Survival s);
/// N, options.survival_margin_fraction x max_i k_i command_max,i.
double survival_threshold(const Airframe& airframe, const VerdictRobustnessOptions& options);
/// The margin of the verdict (controllable / still: the still margin; spinning: the spinning
/// margin); empty for none.
std::optional<double> verdict_margin(const FailureCase& c);
Survival survival_class(const FailureCase& c, double threshold_N);
/// The robustness of c's verdict (controllable / still: verdict_robustness on c.still; else not
/// analysed, with the reason).
VerdictRobustness case_robustness(const Airframe& airframe, const FailureCase& c, const VerdictRobustnessOptions& options);

/// Every failure set of 1..max_failures rotors of an n-rotor airframe (0-based, sorted, by size then
/// lexicographically). Throws std::invalid_argument unless 1 <= max_failures < n.
std::vector<std::vector<int>> failure_sets(int num_rotors, int max_failures);

/// Classifies one failure set (0-based rotor indices). Throws std::invalid_argument for invalid
/// options, airframe or indices.
FailureCase classify_failure(const Airframe& airframe, const std::vector<int>& failed,
                             const HoverAfterFailureOptions& options = {});

/// The yaw-damping study of one failure set (see HoverAfterFailureOptions::yaw_damping_*),
/// whatever the airframe's own damping: its body drag_yaw is replaced by each swept value (rotor
/// drag, if any, is kept). computed = false with a reason if options.yaw_damping_points = 0 or no
/// healthy rotor makes yaw torque (k_ref = 0). Throws std::invalid_argument as classify_failure.
YawDampingStudy yaw_damping_study(const Airframe& airframe, const std::vector<int>& failed,
                                  const HoverAfterFailureOptions& options = {});

/// Classifies each failure set in turn.
HoverAfterFailureReport hover_after_failure(const Airframe& airframe, const std::vector<std::vector<int>>& sets,
                                            const HoverAfterFailureOptions& options = {});

}  // namespace ftmr::equilibrium
