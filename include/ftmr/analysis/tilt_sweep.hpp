#pragma once
// Tilt-angle sweep and design recommendations (Giribet et al. Sec. III-C/D, Example 2, Figs. 4-6;
// docs/papers.md H8, H10, H11, H12), for any airframe: every rotor axis is set to
// a_i(theta) = -cos(theta) d_i + sin(theta) z_B (core::with_uniform_tilt), theta in radians.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ftmr/analysis/fault_tolerance.hpp"
#include "ftmr/analysis/min_thrust.hpp"
#include "ftmr/analysis/worst_case_torque.hpp"
#include "ftmr/core/airframe.hpp"

namespace ftmr::analysis {

struct TiltSweepOptions {
  double theta_min = 1.0471975511965976;  ///< [rad], default 60 deg; finite, in (0, pi)
  double theta_max = 2.0943951023931957;  ///< [rad], default 120 deg; finite, in (0, pi), > theta_min
  double theta_step = 0.008726646259971648;  ///< [rad], default 0.5 deg; > 0 and <= theta_max - theta_min
  /// Failed rotor to analyse (0-based); std::nullopt = every single failure (default).
  std::optional<int> failed_rotor;
  /// Torque bound q_max [N m] used for min thrust and f (overrides min_thrust.q_max and
  /// worst_case.q_max). Default 0.01 (Example 2). Finite and > 0. For the kTorqueAndThrust
  /// variant a worst_case.thrust <= 0 means "use m g".
  double q_max = 0.01;
  bool compute_worst_case_torque = true;  ///< f(theta): one global NLopt search per theta and rotor, the expensive part
  PositiveKernelOptions kernel;
  MinThrustOptions min_thrust;            ///< q_max ignored (see q_max)
  WorstCaseTorqueOptions worst_case;      ///< q_max ignored (see q_max)
  /// Angles are refined (bisection / golden section) to this tolerance [rad]. Default 1e-9, > 0.
  /// Branch edges and singular angles are where the tolerance-based classification switches
  /// (e.g. n_tolerance, margin_tolerance), so they can sit ~1e-8..1e-3 rad from the exact point.
  double refine_tolerance = 1e-9;
  bool IsValid(std::string* why) const;  ///< else false and the field in *why (core/validation.hpp)
};

/// One failed rotor at one angle.
struct FailureSample {
  int failed_rotor = -1;
  KernelStatus kernel_status = KernelStatus::kNoKernel;
  std::optional<double> kernel_margin;       ///< t*
  std::optional<double> condition_number;    ///< of A~_j
  MinThrustStatus min_thrust_status = MinThrustStatus::kRankDeficient;
  std::optional<double> min_thrust;          ///< Lemma 4 v_min [N]
  std::optional<WorstCaseStatus> worst_case_status;  ///< empty if not computed
  std::optional<double> worst_case_f;        ///< f [command units]
  std::optional<double> hover_max_command;   ///< max_i (n_i m g + q_max ||m_i||) [command units]
  std::optional<double> hover_min_command;   ///< min_i (n_i m g - q_max ||m_i||) [command units]
};

struct TiltSample {
  double theta = 0.0;                        ///< [rad]
  double thrust_loss = 0.0;                  ///< 1 - sin(theta)
  MinThrustStatus nominal_status = MinThrustStatus::kRankDeficient;
  std::optional<double> nominal_min_thrust;  ///< Lemma 3 v_min [N]
  bool nominal_fault_tolerant = false;       ///< positive kernel of the full A (Theorem 1)
  std::vector<FailureSample> failures;       ///< one per analysed failed rotor
  bool all_fault_tolerant = false;           ///< every analysed failure passes the LP test
  std::optional<double> min_kernel_margin;   ///< min over failures of t* (empty if some LP infeasible)
  std::optional<double> worst_min_thrust;    ///< max over failures of v_min (empty if any not finite)
  /// kFinite iff worst_min_thrust is set; otherwise the status of the first analysed failure whose
  /// v_min is not finite (kUnbounded or kRankDeficient), i.e. why worst_min_thrust is empty.
  MinThrustStatus worst_min_thrust_status = MinThrustStatus::kFinite;
  std::optional<double> worst_f;             ///< max over failures of f (empty if any not finite / not computed)
  /// Empty if f was not computed; kFinite iff worst_f is set; otherwise the status of the first
  /// analysed failure whose f is not finite (kUnbounded or kRankDeficient).
  std::optional<WorstCaseStatus> worst_f_status;
  std::optional<double> worst_hover_max_command;  ///< max over failures of hover_max_command
};

/// An interval of angles on which every analysed single failure has a finite v_min.
struct Branch {
  double lower = 0.0;   ///< [rad]
  double upper = 0.0;   ///< [rad]
  bool adjacent_to_vertical = false;  ///< the branch ends at pi/2 (between theta_s and 90 deg, or its mirror)
  std::string label;    ///< e.g. "(47.4 deg, 90 deg): between the singular angle and vertical"
};

struct Recommendation {
  bool found = false;
  double theta = 0.0;                ///< [rad] (refined)
  std::optional<double> value;       ///< the optimised quantity at theta (N or command units)
  std::optional<Branch> branch;      ///< which branch theta lies on
  std::string note;                  ///< how it was found, or why not
};

enum class SweepStatus {
  kOk,                 ///< a design angle exists and hover commands stay <= command_max there
  kNoAngleWorks,       ///< no swept angle gives v_min <= m g for every single failure (docs/papers.md H12)
  kExceedsCommandMax,  ///< a design angle exists but the worst-case hover command exceeds command_max there
};
const char* to_string(SweepStatus s);

struct [[nodiscard]] TiltSweepReport {
  SweepStatus status = SweepStatus::kNoAngleWorks;
  std::string message;
  double weight = 0.0;                           ///< m g [N]
  std::vector<TiltSample> samples;
  /// Angles where some analysed failure loses the positive kernel or the rank (refined by
  /// bisection on the LP status / golden section on the margin), inside the swept range [rad].
  /// A non-tolerant interval narrower than 1e-6 rad is reported as its midpoint, a wider one by
  /// its refined ends; an end of a wide interval that reaches the sweep edge is not reported (the
  /// tolerance is lost outside the sweep, at an unknown angle). So an airframe that is not fault
  /// tolerant at any swept angle (e.g. a quadrotor) has no singular angles.
  std::vector<double> singular_angles;
  bool symmetric_hexagon = false;                ///< airframe recognised as the paper's hexagon layout
  std::optional<double> closed_form_singular_angle;  ///< theta_s in (0, pi/2) (symmetric hexagon only)
  std::vector<Branch> branches;                  ///< finite-v_min intervals within the sweep
  Recommendation min_failure_thrust;             ///< argmin of worst_min_thrust, branch adjacent to vertical
  Recommendation min_worst_case_torque;          ///< argmin of worst_f (grid point)
  /// Design angle: theta closest to pi/2 with worst_min_thrust <= m g (refined boundary).
  Recommendation design;
  std::optional<bool> design_within_command_max; ///< hover u <= command_max at the design angle
  std::optional<double> design_max_command;      ///< worst-case hover command there [command units]
};

/// Called after each swept angle with (angles done, angles in all), from the calling thread.
using SweepProgressFn = std::function<void(long done, long total)>;

/// Throws std::invalid_argument for an invalid airframe, bad option (naming it) or rotor index.
TiltSweepReport tilt_sweep(const Airframe& airframe, const TiltSweepOptions& options = {},
                           const SweepProgressFn& progress = {});

}  // namespace ftmr::analysis
