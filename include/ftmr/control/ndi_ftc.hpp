#pragma once
// Nonlinear-dynamic-inversion fault-tolerant controller (NDI FTC) of Nam et al., Section 2.3,
// for the quadrotor that has lost rotor R4 (planner/quad_fault_model.hpp, paper frame P).
//
// Reduced subsystem (9), X = [phi theta p q r z v_z] in P, input u = [u_f u_p u_q]:
//   X_dot = f(X) + h(X) u,   u_r = b (u_f - 2 u_p / l)                         (eq. (6))
// Outputs y = [phi theta z], y_dot = L(X) (eq. (10), docs/papers.md Q1):
//   phi_dot   = p + q sin(phi) tan(theta) + r cos(phi) tan(theta)
//   theta_dot = q cos(phi) - r sin(phi)            (the print has sin(theta): erratum)
//   z_dot     = v_z
// so y_ddot = J f + J h u with J = dL/dX (eq. (11)). The NDI law (12)
//   u = (J h)^-1 (nu - J f)
// makes y_ddot = nu exactly (when u is applied unclipped). The virtual control nu (eq. (13),
// Table A.6) is one of, per output j with e = y_d - y, e_dot = y_d_dot - y_dot:
//   PD : nu = y_d_ddot + K_D e_dot + K_P e
//   SMC: nu = y_d_ddot + lambda e_dot + K sw(s),
//        paper (Table A.6):                      s = e_dot + lambda e, sw = sign
//        authors' code (docs/authors-code.md A7): s = e + lambda e_dot, sw = tanh(s / boundary_layer)
//   BSC: command-filtered backstepping (Table A.6 "nu = y^_d_ddot + K e^_dot + e"):
//        alpha = y_d_dot + c1 e                 virtual (velocity) control
//        alpha_c, alpha_c_dot from the filter  alpha_c = omega / (s + omega) alpha
//        nu = alpha_c_dot + K (alpha_c - y_dot) + e
//        (with an ideal filter: e_ddot + (c1 + K) e_dot + (1 + c1 K) e = 0). On the first call
//        after construction/reset() the filter starts at alpha_c = alpha (alpha_c_dot = 0), so
//        nu then lacks the y_d_ddot feed-forward.
// f includes the exact Euler term (I_x - I_y) p q / I_z in r_dot (zero for I_x = I_y, eq. (3)).
//
// Frames: the State is in the airframe body frame B (core/state.hpp); P = B rotated about z_B by
// QuadFaultModel::yaw_offset. The controller converts the state to P (Euler angles of
// R_WP = R_WB Rz(yaw_offset), rates R_PB w_B). AttitudeReference is in P.
// Saturation: with ThrustAllocation::kUnclipped (default, the paper's) the reported thrusts are the
// commanded ones (the plant clips); kLimitAware keeps them within the limits (see there).
#include <array>
#include <string>

#include <Eigen/Core>

#include "ftmr/core/eigen_types.hpp"
#include "ftmr/core/state.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "ftmr/planner/reference.hpp"

namespace ftmr {

using Vec4 = Eigen::Vector4d;

// ---------------------------------------------------------------- gains (options structs)

/// PD virtual control, Table A.6 row 1. Defaults: Table 2 (K_P,phi theta = K_D,phi theta = 10,
/// K_P,z = 10, K_D,z = 1), identical to the authors' code (docs/authors-code.md A6).
struct PdGains {
  double kp_attitude = 10.0;  ///< 1/s^2, K_P for phi and theta; > 0
  double kd_attitude = 10.0;  ///< 1/s,   K_D for phi and theta; > 0
  double kp_altitude = 10.0;  ///< 1/s^2, K_P,z; > 0
  double kd_altitude = 1.0;   ///< 1/s,   K_D,z; > 0
  bool IsValid(std::string* why) const;
};

enum class SmcSurface {
  kPaper,  ///< s = e_dot + lambda e (Table A.6)
  kCode,   ///< s = e + lambda e_dot (authors' Simulink code, docs/authors-code.md A7)
};
enum class SmcSwitch {
  kSign,  ///< sign(s), sign(0) = 0 (Table A.6)
  kTanh,  ///< tanh(s / boundary_layer) (authors' code; no chattering)
};

/// SMC virtual control, Table A.6 row 2. Gains: Table 2 (K = 10, lambda = 0.5 attitude;
/// K = 3, lambda = 1 altitude), the same in the authors' code. Default surface/switch: the
/// paper's; `reference_code()` gives the authors' choice.
struct SmcGains {
  double k_attitude = 10.0;       ///< rad/s^2, K_SMC,phi theta; > 0
  double lambda_attitude = 0.5;   ///< 1/s (kPaper) or s (kCode), lambda_SMC,phi theta; > 0
  double k_altitude = 3.0;        ///< m/s^2, K_SMC,z; > 0
  double lambda_altitude = 1.0;   ///< lambda_SMC,z; > 0
  SmcSurface surface = SmcSurface::kPaper;
  SmcSwitch switching = SmcSwitch::kSign;
  double boundary_layer = 1.0;    ///< units of s; tanh(s / boundary_layer); > 0 (kTanh only)
  bool IsValid(std::string* why) const;
  /// Paper: s = e_dot + lambda e, sign.
  static SmcGains paper() { return SmcGains{}; }
  /// Authors' code: s = e + lambda e_dot, tanh(s) (boundary layer 1).
  static SmcGains reference_code() {
    SmcGains g;
    g.surface = SmcSurface::kCode;
    g.switching = SmcSwitch::kTanh;
    return g;
  }
};

/// Command-filtered backstepping, Table A.6 row 3. K: Table 2 (K_BSC = 4 attitude, 1 altitude).
/// c1 = 22 and the filter 100/(s + 100) are from the authors' code (docs/authors-code.md A8;
/// not in the paper). The filter state lives in NdiFtc, not here.
struct BscGains {
  double k_attitude = 4.0;      ///< 1/s, K_BSC,phi theta; > 0
  double k_altitude = 1.0;      ///< 1/s, K_BSC,z; > 0
  double c1_attitude = 22.0;    ///< 1/s, virtual-control gain (code); > 0
  double c1_altitude = 22.0;    ///< 1/s, virtual-control gain (code); > 0
  double filter_bandwidth = 100.0;  ///< rad/s, omega of omega/(s + omega) (code); > 0
  /// true (code, Table A.6 hats): alpha_c, alpha_c_dot from the filter. false: ideal
  /// backstepping with the exact alpha_dot = y_d_ddot + c1 e_dot and alpha_c = alpha, giving
  /// exactly e_ddot + (c1 + K) e_dot + (1 + c1 K) e = 0 when unsaturated.
  bool use_command_filter = true;
  bool IsValid(std::string* why) const;
};

enum class VirtualControl { kPD, kSMC, kBSC };

/// What the controller does with a command outside the rotor limits 0 <= F_i <= F_max.
enum class ThrustAllocation {
  /// The paper's and the authors' code: the NDI thrusts are passed on unclipped and the plant
  /// clips each rotor on its own. When the collective demand exceeds what the rotors give (e.g.
  /// m g / cos(phi) > 2 F_max at a large start roll) both neighbour rotors clip at F_max and the
  /// pitch torque l (F3 - F1) they were to make is lost.
  kUnclipped,
  /// Limit-aware: when the NDI thrusts leave [0, F_max], the thrusts within the limits whose
  /// output accelerations y_ddot = J f + J h u(F) are closest to the virtual control nu in the
  /// weighted norm diag(1, 1, altitude_weight) (roll, pitch in rad/s^2, altitude in m/s^2): a
  /// 3-variable box-constrained least-squares problem solved exactly by enumerating its 27
  /// active sets. The plant's clipping, by contrast, keeps no output at all when both
  /// neighbour rotors clip.
  /// Identical to kUnclipped whenever the NDI thrusts are within the limits.
  kLimitAware,
};
const char* to_string(ThrustAllocation a) noexcept;  ///< "unclipped", "limit_aware"

/// Name "PD", "SMC", "BSC".
const char* to_string(VirtualControl law) noexcept;

struct NdiFtcOptions {
  VirtualControl law = VirtualControl::kPD;
  PdGains pd;
  SmcGains smc;
  BscGains bsc;
  /// Relative singularity threshold of J h: singular if |det(J h)| <= tol * prod of its row
  /// norms (Hadamard bound; J h is singular when cos(phi) cos(theta) = 0 or
  /// cos(phi) / I_x = 2 b tan(theta) / (l I_z)). In (0, 1).
  double singular_tolerance = 1e-9;
  ThrustAllocation allocation = ThrustAllocation::kUnclipped;  ///< default: the paper's
  /// Weight of the altitude row relative to roll and pitch in kLimitAware (rad/s^2 per m/s^2).
  /// In (0, 1]. Default 1 (measured, docs/vehicle-defaults.md: 1e-3, "attitude first", sinks the
  /// vehicles with 2 F_max near m g to the ground after a failure in flight).
  double altitude_weight = 1.0;
  bool IsValid(std::string* why) const;
};

// ---------------------------------------------------------------- pure building blocks

/// Reduced state (9) in the paper frame P plus the P-frame yaw (not controlled).
struct PaperFrameState {
  double phi = 0, theta = 0, psi = 0;  ///< rad, ZYX Euler angles of R_WP
  double p = 0, q = 0, r = 0;          ///< rad/s, body rates in P
  double z = 0, v_z = 0;               ///< m, m/s (world, up)
};

/// State in B -> P (exact for yaw_offset = 0: a copy).
PaperFrameState to_paper_frame(const QuadFaultModel& model, const State& x) noexcept;

/// Output derivatives L(X) = [phi_dot theta_dot z_dot] of eq. (10) (corrected second row).
Vec3 output_rates(const PaperFrameState& X) noexcept;

/// J f and J h of eq. (11)-(12): y_ddot = jf + jh u.
struct NdiTerms {
  Vec3 jf = Vec3::Zero();
  Mat3 jh = Mat3::Zero();
};
NdiTerms ndi_terms(const QuadFaultModel& model, const PaperFrameState& X) noexcept;

/// Eq. (5): [u_f u_p u_q] from [F1 F2 F3] (N -> N, N m, N m).
Vec3 reduced_inputs(const QuadFaultModel& model, const Vec3& F) noexcept;
/// Inverse of eq. (5): F2 = u_p / l, F1 = (u_f - u_p/l - u_q/l)/2, F3 = (u_f - u_p/l + u_q/l)/2.
Vec3 rotor_thrusts(const QuadFaultModel& model, const Vec3& u) noexcept;
/// Eq. (6): u_r = b (u_f - 2 u_p / l).
double yaw_torque(const QuadFaultModel& model, const Vec3& u) noexcept;

// ---------------------------------------------------------------- controller

enum class NdiStatus {
  kOk,
  kSingular,      ///< J h singular (see NdiFtcOptions::singular_tolerance)
  kInvalidInput,  ///< non-finite state/reference or dt <= 0
};
const char* to_string(NdiStatus s) noexcept;

struct [[nodiscard]] NdiOutput {
  NdiStatus status = NdiStatus::kOk;
  /// [u_f u_p u_q] (N, N m, N m), paper frame. When status != kOk: the hover fallback
  /// [m g, 0, 0] (never NaN).
  Vec3 u = Vec3::Zero();
  double u_r = 0;                ///< N m, eq. (6)
  Vec3 nu = Vec3::Zero();        ///< virtual control [phi_ddot theta_ddot z_ddot] commanded
  Vec3 error = Vec3::Zero();     ///< e = y_d - y, [rad rad m]
  Vec3 error_rate = Vec3::Zero();  ///< e_dot = y_d_dot - L(X)
  Vec4 thrust_paper = Vec4::Zero();     ///< N, commanded F1..F4 (F4 = 0), unclipped
  Vec4 thrust_airframe = Vec4::Zero();  ///< N, the same by airframe rotor index
  /// N, ThrustAllocation::kLimitAware only: how far the NDI thrusts of eq. (12) left
  /// [0, F_max] before the allocation, max_i max(F_i - F_max, -F_i) (0 when inside, and always 0
  /// with kUnclipped, whose demand the plant's clipping excess measures). The closed loop counts
  /// it as saturation: the NDI law was not realised.
  double demand_excess = 0;
  explicit operator bool() const noexcept { return status == NdiStatus::kOk; }
};

/// NDI FTC (eq. (12)) with a selectable virtual control. compute() is noexcept and
/// allocation-free. Stateful only for the BSC command filter.
class NdiFtc {
 public:
  /// Throws std::invalid_argument naming the key if the options or the model are invalid
  /// (m, g, l, I_x, I_y, I_z, F_max > 0; k_t, k_r >= 0; b finite, b != 0; airframe_rotor a
  /// permutation of 0..3).
  NdiFtc(const QuadFaultModel& model, const NdiFtcOptions& options = NdiFtcOptions{});

  /// One control step at state x (frame B) for reference ref (frame P). dt (s) is the time
  /// since the previous call (used only by the BSC filter; it must be > 0). The first call after
  /// construction/reset() initialises the BSC filter at the current virtual control.
  NdiOutput compute(const State& x, const AttitudeReference& ref, double dt) noexcept;

  /// Forget the BSC filter state.
  void reset() noexcept { filter_initialised_ = false; }

  const QuadFaultModel& model() const noexcept { return model_; }
  const NdiFtcOptions& options() const noexcept { return options_; }

 private:
  QuadFaultModel model_;
  NdiFtcOptions options_;
  Vec3 filter_alpha_ = Vec3::Zero();  ///< BSC filtered virtual control alpha_c per output
  bool filter_initialised_ = false;
};

/// true for a usable model, else false and "<key>: expected ..., got ..." in *why
/// (ValidateOrThrow(model, "QuadFaultModel"), core/validation.hpp).
bool IsValid(const QuadFaultModel& model, std::string* why);

}  // namespace ftmr
