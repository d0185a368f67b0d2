#pragma once
// Robustness of a `controllable` or `still` hover-after-failure verdict to geometry error: the
// worst-case still-hover saturation margin when every healthy rotor's position and thrust axis may
// be off their nominal values inside a box. Derivation, soundness argument and limits:
// docs/verdict-robustness.md (cited below as "doc §n").
//
// The box (doc §1), for every healthy rotor i, body frame B (FLU, z up), SI units:
//   position  p_i' = p_i + dp,   |dp_x|, |dp_y|, |dp_z| <= position_error   (each coordinate: a box)
//   axis      a_i' = (a_i + t1 u1 + t2 u2) / |a_i + t1 u1 + t2 u2|,  |t1|, |t2| <= tan(axis_error)
//             with u1 = unit(a_i x e), e the coordinate axis least aligned with a_i, u2 = a_i x u1:
//             the axis tilts by at most axis_error in each of two perpendicular planes through a_i
//             (the set contains the cone of half-angle axis_error).
// Every position is relative to the centre of mass, so a centre-of-mass error is a common dp.
//
// What is computed (doc §2-§5): with the nominal still hover (F*, n*) and the 4 x m equality
// E F = d of the still hover at n* (zero torque, n* . f = m g),
//   1. first_order_margin: the robust margin of the affinely adjusted thrusts
//      F(xi) = F0 + sum_k xi_k D_k, E D_k = -(dE/dxi_k) F0, D_k minimum-norm, F0 a nominal still
//      hover at n* (chosen along the nominal kernel to maximise it); exact for the linearised
//      problem when the decision rule is optimal, a lower bound of it otherwise;
//   2. remainder: a rigorous bound of everything the linearisation leaves out (the axis
//      nonlinearity, the product of errors, the correction that restores E' F = d exactly, the
//      rescaling that makes the thrust exactly m g long at the new attitude);
//   3. worst_case_margin = first_order_margin - remainder: a CERTIFIED LOWER BOUND: every geometry
//      in the box has a still hover with at least this margin (doc §4);
//   4. found_margin: an UPPER BOUND on the still margin at the worst geometry found by a search of
//      box vertices (sign patterns of the first-order sensitivities, then a few fixed pseudo-random
//      vertices), from a relaxation LP (doc §5); the true worst case lies in
//      [worst_case_margin, found_margin].
// A verdict is fragile when it is not guaranteed inside the box: still when worst_case_margin < 0,
// controllable when worst_case_margin <= 0 or the torque map's rank 3 is not guaranteed (doc §6:
// with F_lo >= 0 a still hover with a positive margin is itself a positive kernel vector).
// lost_at_found says the verdict is PROVEN lost at the found geometry (found_margin < 0 for still,
// <= 0 for controllable).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"
#include "ftmr/equilibrium/hover_model.hpp"

namespace ftmr::equilibrium {

struct VerdictRobustnessOptions {
  /// false: no robustness analysis (every case "not analysed").
  bool enabled = true;
  /// m, the error of each body coordinate of each rotor position, in [0, 0.1] (CLI: mm).
  double position_error = 0.005;
  /// rad, the axis tilt error in each of two perpendicular planes, in [0, 0.1745] (10 deg; CLI: deg).
  double axis_error = 0.017453292519943295;  // 1 deg
  /// The headline's "survived" needs a margin above survival_margin_fraction x the largest rotor
  /// thrust limit of the airframe, in [0, 0.5] (default 1 %).
  double survival_margin_fraction = 0.01;
  /// Pseudo-random box vertices tried by the search after the sensitivity sign patterns, [0, 10000].
  int random_vertices = 16;

  bool IsValid(std::string* why) const;
};

struct VerdictRobustness {
  bool analysed = false;            ///< a controllable or still verdict was analysed
  std::string reason;               ///< why not analysed, or what limited the certificate
  double position_error = 0;        ///< m (copied from the options)
  double axis_error = 0;            ///< rad
  std::optional<double> nominal_margin;      ///< N, the still-hover margin analysed
  std::optional<double> first_order_margin;  ///< N, step 1 above
  std::optional<double> remainder;           ///< N, step 2 above (>= 0)
  std::optional<double> worst_case_margin;   ///< N, certified lower bound (step 3)
  std::optional<double> found_margin;        ///< N, upper bound at the worst geometry found (step 4)
  /// The geometry found: per healthy rotor (rows, airframe order of the healthy rotors) the
  /// offsets dp_x, dp_y, dp_z (m) and tilts t1, t2 (tan of the angle); empty if none.
  Eigen::MatrixXd found_offsets;
  std::vector<int> healthy;         ///< 0-based airframe index of each row of found_offsets
  int vertices_tried = 0;
  bool lost_at_found = false;       ///< the verdict is proven lost at the found geometry
  bool fragile = false;             ///< the verdict is not guaranteed inside the box
  std::string method;               ///< one line naming the method (doc reference)
};

/// Analyses the still hover `thrusts_all` (N, every rotor, failed ones 0) at world up direction
/// `up` (in B) of `airframe` with `failed` rotors lost, for the verdict `controllable` (true) or
/// `still` (false). Pure; throws std::invalid_argument for invalid options, airframe or indices.
VerdictRobustness verdict_robustness(const Airframe& airframe, const std::vector<int>& failed, bool controllable,
                                     const Eigen::VectorXd& thrusts_all, const Vec3& up,
                                     const VerdictRobustnessOptions& options = {});

/// A not-analysed result with `reason` (spinning / none verdicts, disabled analysis).
VerdictRobustness robustness_not_analysed(const VerdictRobustnessOptions& options, std::string reason);

/// The airframe with the healthy rotors' geometry perturbed: row r of `offsets` (dp_x, dp_y,
/// dp_z in m, t1, t2 dimensionless) applies to airframe rotor healthy[r] as in the box above.
Airframe perturbed_airframe(const Airframe& airframe, const std::vector<int>& healthy, const Eigen::MatrixXd& offsets);

/// The tangent basis (u1, u2) of an axis used by the box (see above).
std::pair<Vec3, Vec3> axis_tangent_basis(const Vec3& axis);

/// Upper bound on the still-hover margin of `model` (requires every F_lo >= 0): the LP
///   max s : A_tau F = 0, sum F >= m g, n_ref . A_f F <= m g, F_lo + s <= F <= F_hi - s
/// (every still hover with margin >= 0 satisfies these: |A_f F| = m g <= sum F for F >= 0 and
/// n_ref . A_f F <= |A_f F|). When its value is < 0 no still hover with margin >= 0 exists and the
/// negative margin is bounded by the largest of the same LPs over the sign patterns of F
/// (F_i <= 0 for i in a set N, >= 0 otherwise, sum_i +-F_i = sum |F_i| >= m g, s <= 0; doc §5).
/// Empty when no F satisfies any of them (then no still hover exists at all).
std::optional<double> still_margin_upper_bound(const HoverModel& model, const Vec3& n_ref);

}  // namespace ftmr::equilibrium
