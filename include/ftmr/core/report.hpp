#pragma once
// Airframe summary: effectiveness, conditioning and single-rotor-failure hover feasibility.
//
// The "hover map" of an airframe is the 4 x n matrix B = [tau_x; tau_y; tau_z; f_z] (rows 0..2 and
// 5 of effectiveness(), per command unit; the B(theta) of Giribet et al. eq. (6)). Lateral forces
// f_x, f_y are NOT constrained by the hover check (a tilted-rotor vehicle trades them against a
// small attitude change; they are reported in the full 6 x n matrix).
//
// Hover check: does a command u with command_min_i <= u_i <= command_max_i (healthy rotors; a failed
// rotor is removed) satisfy B u = [0, 0, 0, m g] (zero torque, thrust equal to the weight)?
// Solved exactly (up to `tolerance`) as a linear feasibility problem:
//   1. u0 = B^+ b (SVD). If |B u0 - b| > tol * max(1, |b|): b is not in range(B), kNotAttainable.
//   2. The solution set is u0 + N z, N an orthonormal kernel basis (k = cols - rank columns).
//   3. k = 0: unique solution, attainable iff it is within bounds.
//      k >= 1: the set {z : lo <= u0 + N z <= hi} is a bounded polytope; it is non-empty iff it has a
//      vertex, i.e. a point where k linearly independent bound constraints are active. All
//      C(cols, k) 2^k such choices are enumerated (at most ~4.3e4 for 12 rotors, one failure); if
//      more than `max_vertex_candidates` would be needed the status is kUnknown (never guessed).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ftmr/core/airframe.hpp"

namespace ftmr {

struct ReportOptions {
  /// Relative rank tolerance: singular values <= rank_tolerance * sigma_max count as zero. > 0.
  double rank_tolerance = 1e-9;
  /// Feasibility tolerance of the hover check, relative to max(1, |b|) for the equality and to
  /// max(1, command range) for the bounds. > 0.
  double tolerance = 1e-9;
  /// Cap on vertex candidates enumerated by the hover check (>= 1); beyond it: kUnknown.
  long max_vertex_candidates = 2'000'000;

  /// Returns true if valid; else false and "<key>: expected ..., got ..." in *why.
  bool IsValid(std::string* why) const;
};

enum class HoverStatus {
  kAttainable,     ///< a command within limits gives zero torque and f_z = m g (command stored)
  kNotAttainable,  ///< proven: no such command (reason says which step proved it)
  kUnknown,        ///< not decided (enumeration cap reached)
};
const char* to_string(HoverStatus s);

struct HoverCheck {
  HoverStatus status = HoverStatus::kUnknown;
  std::string reason;
  /// Commands of ALL n rotors (failed ones 0) when kAttainable; empty otherwise.
  Eigen::VectorXd command;
  /// max |B u - b| of the stored command (kAttainable) or of the least-squares u0 (otherwise).
  double residual = 0.0;
};

/// Row of the single-rotor-failure table.
struct RotorFailureCase {
  int failed_rotor = -1;             ///< 0-based index of the failed rotor
  int rank_hover_map = 0;            ///< rank of the 4 x (n-1) hover map
  int rank_torque_map = 0;           ///< rank of the 3 x (n-1) torque map
  double min_singular_value = 0.0;   ///< smallest of the min(4, n-1) singular values of the hover map
  HoverCheck hover;
};

struct AirframeReport {
  std::string name;
  std::string source;
  int num_rotors = 0;
  double weight = 0.0;               ///< m g, N
  WrenchMap effectiveness;           ///< 6 x n, rows [tau; f]
  Eigen::VectorXd singular_values;   ///< of the 4 x n hover map, descending
  int rank_hover_map = 0;
  bool condition_number_defined = false;  ///< false if the hover map is rank deficient
  double condition_number = 0.0;     ///< sigma_max / sigma_min; meaningful only if defined
  HoverCheck nominal_hover;          ///< no failure
  std::vector<RotorFailureCase> single_failures;  ///< one per rotor
};

/// 4 x cols hover map [tau_x; tau_y; tau_z; f_z] of a 6 x cols wrench map.
Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors> hover_map(const WrenchMap& W);

/// Numerical rank: number of singular values > rank_tolerance * sigma_max (0 for a zero matrix).
int numerical_rank(const Eigen::MatrixXd& M, double rank_tolerance);

/// Hover feasibility for `airframe` with the rotors in `failed` removed (see top of file).
/// Throws std::invalid_argument for invalid options.
[[nodiscard]] HoverCheck check_hover(const Airframe& airframe, RotorMask failed, const ReportOptions& options = {});

/// Full summary of one airframe. Throws std::invalid_argument for invalid options or airframe.
[[nodiscard]] AirframeReport analyse_airframe(const Airframe& airframe, const ReportOptions& options = {});

/// Loads every `*.toml` in `directory` (sorted by file name) and analyses it. Throws
/// std::invalid_argument naming the directory if it is not a readable directory or holds no
/// .toml file, and AirframeError (naming the file) for a bad airframe file.
[[nodiscard]] std::vector<AirframeReport> analyse_directory(const std::string& directory,
                                                            const ReportOptions& options = {});

}  // namespace ftmr
