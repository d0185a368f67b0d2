#pragma once
// Do two descriptions of one vehicle agree? Rotor-by-rotor comparison of imported rotor sets
// (docs/importers.md "Consistency check"): position, axis, spin, relative thrust, moment ratio,
// and the rotor drag constants where both descriptions have them.
#include <optional>
#include <string>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/import/convert.hpp"

namespace ftmr::import {

enum class RotorMatching {
  kByNumber,    ///< rotor k of A with rotor k of B (PX4 index k drives Gazebo motor k in SITL)
  kByPosition,  ///< nearest positions first (greedy over all pairs by distance)
};

struct ConsistencyOptions {
  RotorMatching matching = RotorMatching::kByNumber;
  double position_tolerance_m = 0.01;     ///< |p_A - p_B| allowed, m (> 0)
  double axis_tolerance_rad = 0.0174533;  ///< angle between the axes allowed, rad (1 deg; > 0)
  double thrust_tolerance = 0.02;         ///< |relative thrust A - B| allowed (> 0, fraction of the largest)
  double moment_ratio_tolerance_m = 0.002;  ///< |c_A - c_B| allowed, m (> 0)
  /// Rotor drag constants (drag_coefficient, rolling_moment_coefficient, motor_constant), each:
  /// |x_A - x_B| / max(|x_A|, |x_B|) allowed (> 0; fraction). Compared only where both rotors have drag.
  double drag_tolerance = 0.01;

  /// False and "<field>: expected a finite value > 0, got <v>" in *why if invalid.
  bool IsValid(std::string* why) const;
};

struct RotorComparison {
  int index_a = -1, index_b = -1;  ///< 0-based, into the two rotor lists
  std::string label_a, label_b;
  Vec3 position_a = Vec3::Zero(), position_b = Vec3::Zero();
  double position_difference_m = 0;
  double axis_angle_rad = 0;
  Spin spin_a = Spin::kCW, spin_b = Spin::kCW;
  double relative_thrust_a = 0, relative_thrust_b = 0;
  double moment_ratio_a = 0, moment_ratio_b = 0;
  bool reversible_a = false, reversible_b = false;    ///< thrust of both signs (command_min < 0)
  std::optional<RotorDragConstants> drag_a, drag_b;  ///< nullopt: that description has no rotor drag
  /// |k q_a - q_b| (q: the position perpendicular to the axis) with k = ConsistencyReport::uniform_scale
  /// (set only where that is).
  std::optional<double> scaled_position_difference_m;
  int nearest_b = -1;                     ///< index of B's rotor nearest to position_a
  std::vector<std::string> differences;   ///< beyond tolerance, e.g. "position: 0.0495 m > 0.01 m"
};

struct ConsistencyReport {
  RotorMatching matching = RotorMatching::kByNumber;
  ConsistencyOptions options;
  int rotors_a = 0, rotors_b = 0;
  std::vector<RotorComparison> rotors;      ///< one per matched pair, in A's order
  std::vector<std::string> differences;     ///< vehicle-level (rotor counts differ)
  int rotors_differing = 0;                 ///< pairs with at least one difference
  int drag_compared = 0;                    ///< pairs whose rotor drag was compared (both have it)
  /// Set when the positions differ but agree up to one factor where they act: with q = p - (p.a) a
  /// the part of a rotor position perpendicular to its axis a (the mean of the pair's axes; the
  /// moment arm p x a depends on q only), k = sum(q_a . q_b) / sum(|q_a|^2) (least squares over
  /// the matched pairs), |k - 1| > 0.01 and every |k q_a - q_b| within the position tolerance.
  /// The position differences are then not counted (PX4's allocation is scale-free); every other
  /// difference still is.
  std::optional<double> uniform_scale;
  /// No difference beyond tolerance (positions compared after uniform_scale where that is set).
  bool consistent() const { return differences.empty() && rotors_differing == 0; }
};

/// Compares rotor set `a` with `b`. Throws std::invalid_argument for invalid options.
[[nodiscard]] ConsistencyReport compare_rotors(const std::vector<ImportedRotor>& a, const std::vector<ImportedRotor>& b,
                                               const ConsistencyOptions& options = {});

/// --px4 with --sdf without --check: one airframe of both descriptions (docs/importers.md I8).
struct MergeResult {
  Airframe airframe;                       ///< PX4's rotor order, spins and reversibility; the model's rest
  ConsistencyReport comparison;            ///< PX4 (a) against the model (b), as compare_rotors
  std::vector<std::string> disagreements;  ///< every difference, with which side was used
};

/// Rotor i of the result is PX4's CA_ROTORi with the geometry (position, axis), max thrust, moment
/// ratio and rotor drag of the model rotor paired with it (options.matching), PX4's spin and
/// CA_R_REV; mass and inertia are the model's. ImportError when the rotor counts differ, or the
/// result fails the gate of airframe_from_sdf.
MergeResult merge_px4_with_sdf(const Px4Geometry& px4, const SdfModel& model, const AirframeLabel& label,
                               const ConsistencyOptions& options = {});

}  // namespace ftmr::import
