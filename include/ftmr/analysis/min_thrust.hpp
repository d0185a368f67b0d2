#pragma once
// Minimum vertical thrust for a non-negative pseudo-inverse allocation
// (Giribet et al., Sec. III-D, eqs. (6)-(11), Lemmas 3-4), for any airframe.
//
// B is the 4 x m map u -> [tau_x tau_y tau_z f_z] (eq. (6): rows 0-2 and 5 of the effectiveness
// matrix; per command unit, so f_z is in N when u is in command units). With rotor j failed its
// column is removed (B~_j). The allocation u0 = B~+ [q; v] = M q + N v (eq. (9), [M N] = B~+,
// M is m x 3, N is m x 1) is non-negative for every ||q|| <= q_max iff
//     n_i v >= q_max ||m_i||   for every healthy rotor i          (eq. (10))
// i.e. v >= v_min = q_max * max_i ||m_i|| / n_i                   (eq. (11); Lemma 3 nominal).
// v is the total vertical thrust f_z in N. If some row has n_i <= 0 and ||m_i|| > 0, or n_i < 0,
// no finite thrust works: status kUnbounded (never inf/NaN), limiting_rotor names the rotor.
// The pseudo-inverse is always computed numerically (SVD on bounded-size Eigen types, no heap
// allocation in the WrenchMap overloads).
#include <optional>
#include <string>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"

namespace ftmr::analysis {

enum class MinThrustStatus {
  kFinite,        ///< v_min exists (min_thrust set)
  kUnbounded,     ///< some n_i <= 0 (relative tolerance) with ||m_i|| > 0, or n_i < 0: no thrust works
  kRankDeficient, ///< rank(B~) < 4: [q; v] not reachable for every q, pseudo-inverse allocation inexact
};
const char* to_string(MinThrustStatus s);

struct MinThrustOptions {
  /// Torque bound q_max [N m] (default 0.01, Giribet et al. Example 2). Must be finite and > 0.
  double q_max = 0.01;
  /// Singular value counts toward rank(B~) iff sigma > rank_tolerance * sigma_max. Default 1e-9, in (0, 1).
  double rank_tolerance = 1e-9;
  /// n_i <= n_tolerance * max_k |n_k| is treated as n_i <= 0 (at the singular angle and at
  /// theta = pi/2 the exact n_i is 0 but rounds to ~1e-17). Default 1e-9, in [0, 1).
  double n_tolerance = 1e-9;
  bool IsValid(std::string* why) const;  ///< else false and the field in *why (core/validation.hpp)
};

struct [[nodiscard]] MinThrustReport {
  MinThrustStatus status = MinThrustStatus::kRankDeficient;
  std::string message;
  int failed_rotor = -1;           ///< 0-based, -1 = nominal (Lemma 3)
  int rank = 0;                    ///< numerical rank of B~ (4 needed)
  std::optional<double> min_thrust;///< v_min [N of total vertical thrust f_z]; empty unless kFinite
  int limiting_rotor = -1;         ///< rotor attaining the max in eq. (11), or the rotor with n_i <= 0
  /// N column of B~+ [command units per N], one entry per rotor of the airframe (n entries,
  /// indexed by rotor; the failed rotor's entry is 0).
  RotorVec n;
  /// ||m_i|| row norms of M [command units per N m], same indexing as n (failed rotor: 0).
  RotorVec m_row_norms;
};

/// Hot path: W = 6 x n effectiveness of the airframe (all rotors), failed_rotor 0-based or -1.
/// Reported per-rotor vectors have n entries (failed rotor's entry 0). Throws std::invalid_argument
/// for a bad options field or rotor index (so only call it with validated input in real time).
MinThrustReport min_vertical_thrust(const WrenchMap& W, int failed_rotor, const MinThrustOptions& options = {});

/// Convenience: effectiveness of `airframe` (already tilted as wanted), failed_rotor nullopt = nominal.
MinThrustReport min_vertical_thrust(const Airframe& airframe, std::optional<int> failed_rotor,
                                    const MinThrustOptions& options = {});

/// Fraction of vertical thrust lost by tilting every rotor to theta [rad] (docs/papers.md H8):
/// 1 - sin(theta). theta = pi/2 (vertical) gives 0; 73 deg gives 0.0437.
double thrust_loss(double theta);

enum class HoverStatus {
  kWithinLimits,      ///< command_min_i <= u_i <= command_max_i for every ||q|| <= q_max
  kExceedsCommandMax, ///< some worst-case u_i > command_max_i
  kNegativeCommand,   ///< some worst-case u_i < command_min_i (thrust m g below v_min)
  kRankDeficient,     ///< B~ rank < 4
};
const char* to_string(HoverStatus s);

/// Hover at v = m g with the pseudo-inverse allocation u = B~+ [q; m g] for every ||q|| <= q_max:
///   max_i u_i = max_i (n_i m g + q_max ||m_i||),  min_i u_i = min_i (n_i m g - q_max ||m_i||).
struct [[nodiscard]] HoverCheckReport {
  HoverStatus status = HoverStatus::kRankDeficient;
  std::string message;
  int failed_rotor = -1;
  double weight = 0.0;                   ///< m g [N]
  std::optional<double> max_command;     ///< worst-case max_i u_i [command units]
  std::optional<double> min_command;     ///< worst-case min_i u_i [command units]
  int max_rotor = -1;                    ///< rotor attaining max_command
  int min_rotor = -1;                    ///< rotor attaining min_command
  bool within_limits() const { return status == HoverStatus::kWithinLimits; }
};
/// Uses airframe.weight() and each rotor's command_min/command_max. Options as min_vertical_thrust.
HoverCheckReport hover_command_check(const Airframe& airframe, std::optional<int> failed_rotor,
                                     const MinThrustOptions& options = {});

}  // namespace ftmr::analysis
