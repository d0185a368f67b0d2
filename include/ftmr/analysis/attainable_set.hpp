#pragma once
// Attainable torque set at a required thrust (the "hover slice" of the attainable wrench set).
//
// Math. Let the healthy rotors (after removing the failed ones) have torque map A_tau (3 x m,
// N m per command unit), z-force row a (1 x m, N per command unit, row f_z of effectiveness())
// and command box  l <= u <= h  (Rotor::command_min / command_max). The attainable wrench set
// { [A_tau; a] u : u in box } is a zonotope in R^4. Its slice at the required thrust v,
//
//     T(v) = { tau = A_tau u  :  a u = v,  l <= u <= h }           (a convex 3-D polytope),
//
// is the set of body torques the vehicle can produce while its z-force stays exactly v
// (v = m g at hover). Lateral forces f_x, f_y are left free, as in Giribet et al. (eq. (6)).
//
// Computation. Every vertex of the polytope P = { u in box : a u = v } lies on an edge of the
// box (a vertex of P has m - 1 active bounds; m - 1 active bounds define a box edge). So the
// candidate points are the crossings of the hyperplane a u = v with the m 2^(m-1) box edges
// (plus box vertices lying on it); their images A_tau u contain every vertex of T(v), and
// T(v) = conv(images). The hull is computed with CGAL::convex_hull_3 (Epick kernel: exact
// predicates); coplanar hull triangles are merged into polytope facets {tau : n.tau <= b}
// (n unit outward normal, b offset, both in N m).
//
// Figures reported:
//   radius   = min over facets of b  (signed distance of the hover torque tau = 0 from each
//              facet plane, positive inside) = radius of the largest ball centred at 0 inside
//              T(v). radius <= 0 means tau = 0 is not an interior point: some small torques
//              cannot be produced at this thrust (for the standard hexacopter after a failure
//              tau = 0 lies on a facet: radius 0 up to rounding, Giribet et al. Sec. III-A).
//   support  h(d) = max { d.tau : tau in T(v) }  (max over vertices).
//   reach    r(d) = max { t >= 0 : t d in T(v) } = min over facets with n.d > 0 of b / (n.d)
//              (only defined when 0 is in T(v)).
//
// Cost: m 2^(m-1) candidates (80 for a hexacopter with one failure, 192 nominal, 24 576 for
// m = 12) plus one 3-D hull (measured times: docs/results.md).
#include <optional>
#include <string>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"

namespace ftmr::analysis {

/// Options of attainable_torque_set(). Defaults are valid.
struct AttainableSetOptions {
  /// Required body z-force v in N. A negative value (the default, -1) means the hover weight
  /// m g of the airframe. Must be finite.
  double required_thrust = -1.0;
  /// Relative tolerance used to merge coplanar hull triangles into one facet and to decide
  /// whether tau = 0 lies on the boundary (|radius| <= boundary_tolerance * torque_scale,
  /// torque_scale = largest |column| of A_tau times the largest command span). In (0, 1e-3].
  double boundary_tolerance = 1e-9;

  /// True if every field is valid; otherwise false and a message naming the field in *why.
  bool IsValid(std::string* why) const;
};

enum class AttainableStatus {
  kOk,                   ///< tau = 0 is an interior point: radius > 0
  kHoverOnBoundary,      ///< |radius| within tolerance: tau = 0 attainable, no margin
  kHoverNotAttainable,   ///< radius < 0: tau = 0 is outside T(v)
  kThrustNotAttainable,  ///< v outside [min a u, max a u] over the box: T(v) is empty
  kDegenerate,           ///< T(v) is not full-dimensional (rank-deficient map or v at an end)
};

/// Short name ("ok", "hover_on_boundary", ...) for logs and JSON.
const char* to_string(AttainableStatus status);

/// A facet {tau : normal.tau <= offset} of T(v).
struct TorqueFacet {
  Vec3 normal = Vec3::Zero();  ///< unit outward normal
  double offset = 0.0;         ///< N m (signed distance of the origin, positive inside)
};

/// Result of attainable_torque_set(). All numbers finite; when status is kThrustNotAttainable or
/// kDegenerate the geometry fields are empty/zero (radius 0).
struct [[nodiscard]] AttainableSetReport {
  AttainableStatus status = AttainableStatus::kDegenerate;
  std::string message;
  double required_thrust = 0.0;  ///< N, the v actually used
  /// N m: min facet offset (signed; < 0 when tau = 0 is outside). 0 when status has no hull.
  double radius = 0.0;
  /// Unit outward normal of the facet nearest to tau = 0 (the weakest torque direction).
  Vec3 closest_facet_normal = Vec3::Zero();
  std::vector<Vec3> vertices;       ///< polytope vertices, N m
  std::vector<TorqueFacet> facets;  ///< merged facets (one per distinct plane)
  /// N m: supports h(+e_k) = max tau_k and h(-e_k) = -min tau_k over T(v): the largest positive
  /// and negative torque component about body axis k at thrust v (other components free).
  Vec3 max_torque_positive = Vec3::Zero();
  Vec3 max_torque_negative = Vec3::Zero();
  /// N m: pure-axis reach r(+e_k), r(-e_k) (torque about axis k alone). 0 unless 0 is in T(v).
  Vec3 axis_reach_positive = Vec3::Zero();
  Vec3 axis_reach_negative = Vec3::Zero();
  int num_candidates = 0;  ///< box-edge crossings fed to the hull

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_facets() const { return static_cast<int>(facets.size()); }
  /// True iff tau = 0 is an interior point.
  bool ok() const { return status == AttainableStatus::kOk; }
};

/// Generic form: torque map A (3 x m), z-force row a (m), box [lo, hi] (m each), thrust v (N).
/// Throws std::invalid_argument for mismatched sizes, non-finite entries, lo >= hi or invalid
/// options (message names the argument and the condition).
AttainableSetReport attainable_torque_set(const TorqueMap& A, const RotorVec& a, const RotorVec& lo,
                                          const RotorVec& hi, double required_thrust,
                                          const AttainableSetOptions& options = {});

/// T(v) for `airframe` with the rotors in `failed` removed (failed = 0: nominal). v from options
/// (default m g). Throws std::invalid_argument for an invalid airframe, a mask naming rotors that
/// do not exist, or invalid options.
AttainableSetReport attainable_torque_set(const Airframe& airframe, RotorMask failed,
                                          const AttainableSetOptions& options = {});

/// Nominal variant (no failure): same as attainable_torque_set(airframe, 0, options).
AttainableSetReport attainable_torque_set_nominal(const Airframe& airframe,
                                                  const AttainableSetOptions& options = {});

/// h(d) = max over the report's vertices of d.tau (N m). 0 if the report has no vertices.
double support(const AttainableSetReport& report, const Vec3& d);

/// r(d) = max { t >= 0 : t d in T } from the facets (N m per unit |d|); 0 if tau = 0 is not in T
/// (status other than kOk / kHoverOnBoundary) or d = 0.
double reach(const AttainableSetReport& report, const Vec3& d);

/// T(m g) along a uniform-tilt sweep (core with_uniform_tilt, theta in rad), for the tilt-design tool.
struct AttainableTiltSample {
  double theta = 0.0;  ///< rad
  /// Status of the analysed failure with the smallest radius, or the first failure without a
  /// hull (kThrustNotAttainable / kDegenerate), which then decides.
  AttainableStatus status = AttainableStatus::kDegenerate;
  /// N m: min over the analysed failures of the radius (signed, see AttainableSetReport);
  /// empty if some failure has no hull.
  std::optional<double> radius;
  int worst_rotor = -1;  ///< 0-based failed rotor attaining `radius` (or without a hull)
  AttainableStatus nominal_status = AttainableStatus::kDegenerate;
  std::optional<double> nominal_radius;  ///< N m, no failure; empty if no hull
};

/// One sample per theta (rad, each in (0, pi)); failed_rotor 0-based or std::nullopt (= every
/// single failure). Throws std::invalid_argument for an invalid airframe, a rotor without arm,
/// a rotor index outside [0, n), or a theta outside (0, pi).
std::vector<AttainableTiltSample> attainable_tilt_sweep(const Airframe& airframe, const std::vector<double>& thetas,
                                                        std::optional<int> failed_rotor,
                                                        const AttainableSetOptions& options = {});

/// Outcome of a linear program over the box slice (second, independent computation of T(v)).
struct [[nodiscard]] TorqueLpResult {
  bool feasible = false;  ///< false: the LP is infeasible (value 0)
  double value = 0.0;     ///< optimum (N m)
  RotorVec u;             ///< an optimal command vector (size m), empty if infeasible
};

/// Support by linear programming: max d^T A u  s.t.  a u = v, lo <= u <= hi
/// (CGAL exact LP solver, Gmpzf arithmetic). Same argument checks as attainable_torque_set().
TorqueLpResult support_lp(const TorqueMap& A, const RotorVec& a, const RotorVec& lo,
                          const RotorVec& hi, double required_thrust, const Vec3& d);

/// Reach by linear programming: max t  s.t.  A u = t d, a u = v, lo <= u <= hi, t free.
/// t may come out negative (0 not in T but the line through 0 along d meets T); infeasible when
/// that line misses T. Rounded input data can move a boundary origin outside by ~1e-17, which is
/// why t is not constrained to t >= 0 here (compare with reach() within a tolerance).
TorqueLpResult reach_lp(const TorqueMap& A, const RotorVec& a, const RotorVec& lo,
                        const RotorVec& hi, double required_thrust, const Vec3& d);

}  // namespace ftmr::analysis
