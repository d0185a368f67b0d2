#pragma once
// Hover after rotor failure: the steady states of the simulator's model (sim/dynamics.hpp) for an
// airframe with a set of rotors lost. Pure Eigen; no solver header.
//
// Frames and units (core/conventions.hpp): B is the body frame (FLU, z up) at the centre of mass,
// W the world frame (z up); SI units (N, N m, kg m^2, rad, rad/s). All thrusts here are rotor
// thrusts F_i = k_i u_i in N, whatever the airframe's command unit.
//
// Healthy rotors (m of them, airframe order) give, per N of thrust,
//   A_f   (3 x m): column i = a_i                             (force in B)
//   A_tau (3 x m): column i = p_i x a_i + s_i c_i a_i         (torque about the CoM in B)
// (core/effectiveness.hpp divided by k_i), and the rotor limits F_lo,i = k_i cmd_min,i,
// F_hi,i = k_i cmd_max,i.
//
// Relaxed hover (a steady spin about a world-vertical axis; Nam et al.'s periodic equilibrium
// generalised to any airframe, any attitude). Unknowns:
//   n      the world up direction e_z^W seen in B, |n| = 1 (n = third row of R_WB; with ZYX
//          Euler angles n = (-sin theta, sin phi cos theta, cos phi cos theta));
//   Omega  yaw rate about the world vertical, rad/s (> 0: counter-clockwise seen from above);
//          the body rate is w_B = Omega n, constant in B, and psi_dot = Omega;
//   F      the m healthy-rotor thrusts, N.
// dynamics.hpp, I w_dot = tau - w x (I w) - [0 0 k_r r], with w_dot = 0, and a constant
// altitude (m v_z_dot = (R_WB f_B)_z - m g = n . f_B - m g = 0) give
//   (E1) A_tau F = Omega^2 n x (I n) + k_r Omega n_z e_z            torque balance in B
//   (E2) n . (A_f F) = m g                                        vertical force
//   (E3) n . n = 1.
// The rest of the force, f_h = A_f F - (n . A_f F) n, is horizontal in W and turns with the body at
// rate Omega. With m v_dot = f_h(t) - k_t v the steady velocity is V = f_h / (k_t + i m Omega)
// (complex notation in the horizontal plane), so the CoM circles at speed
// |f_h| / sqrt(k_t^2 + m^2 Omega^2) on the radius
//   R = |f_h| / (|Omega| sqrt(k_t^2 + m^2 Omega^2))                 (Omega != 0).
//   (E4) R <= R_max, written without division (and with (E2): |f_h|^2 = |A_f F|^2 - (m g)^2) as
//        |A_f F|^2 - (m g)^2 <= R_max^2 Omega^2 (k_t^2 + m^2 Omega^2);
// at Omega = 0 it forces f_h = 0, i.e. the still hover.
// Still hover: Omega = 0, A_tau F = 0, A_f F = m g n, so |A_f F| = m g; the body tilts until the
// thrust is vertical; tilt = angle between f = A_f F and z_B.
// Saturation margin: min_i min(F_i - F_lo,i, F_hi,i - F_i), N.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ftmr/core/airframe.hpp"
#include "ftmr/core/eigen_types.hpp"

namespace ftmr::equilibrium {

/// The data of one failure set, in thrust units.
struct HoverModel {
  int num_rotors = 0;            ///< rotors of the airframe (healthy + failed)
  std::vector<int> healthy;      ///< airframe index (0-based) of each column, increasing
  Eigen::Matrix<double, 3, Eigen::Dynamic> A_tau;  ///< N m per N, 3 x m
  Eigen::Matrix<double, 3, Eigen::Dynamic> A_f;    ///< N per N (unit axes), 3 x m
  Eigen::VectorXd F_lo, F_hi;    ///< N, rotor limits
  Mat3 inertia = Mat3::Identity();  ///< kg m^2, B
  double mass = 1, gravity = 9.81;  ///< kg, m/s^2
  double k_t = 0, k_r = 0;          ///< N s/m, N m s/rad (dynamics.hpp)
  double arm = 1;                   ///< m, largest rotor distance from the CoM (scaling only)

  int m() const { return static_cast<int>(healthy.size()); }
  double weight() const { return mass * gravity; }  ///< N
};

/// Model of `airframe` with the rotors in `failed` (0-based, any order) removed. Throws
/// std::invalid_argument if the airframe is invalid, an index is out of range or repeated, or no
/// rotor is left.
HoverModel make_hover_model(const Airframe& airframe, const std::vector<int>& failed);

/// Right-hand side of (E1): Omega^2 n x (I n) + k_r Omega n_z e_z, N m.
Vec3 torque_demand(const HoverModel& model, const Vec3& n, double Omega);

/// min_i min(F_i - F_lo,i, F_hi,i - F_i), N.
double saturation_margin(const HoverModel& model, const Eigen::VectorXd& F);

/// Horizontal force magnitude |f_h| = |A_f F - (n . A_f F) n| (n normalised), N.
double horizontal_force(const HoverModel& model, const Vec3& n, const Eigen::VectorXd& F);

/// Orbit radius with drag, |f_h| / (|Omega| sqrt(k_t^2 + m^2 Omega^2)), m; 0 when f_h = 0;
/// +infinity when Omega = 0 and f_h != 0 (no steady orbit: the vehicle drifts).
double orbit_radius(const HoverModel& model, const Vec3& n, double Omega, const Eigen::VectorXd& F);

/// ZYX roll and pitch (rad) of an attitude whose world up direction seen in B is n (yaw = 0):
/// theta = asin(-n_x), phi = atan2(n_y, n_z). Returns (phi, theta).
Eigen::Vector2d roll_pitch_from_up(const Vec3& n);

// ---------------------------------------------------------------------------------------------
// Exact max-min LP:  maximise s  subject to  E F = d,  F_lo + s <= F <= F_hi - s.
// F = F0 + N z with F0 = E^+ d and N an orthonormal kernel basis (k columns); the optimum of the
// LP in (z, s) is a vertex where k + 1 of the 2 m affine functions F_i - F_lo,i, F_hi,i - F_i
// equal s; every C(2m, k + 1) choice is solved and checked (enumeration, no simplex, no
// tolerance-dependent pivoting). A bounded LP: s <= min_i (F_hi,i - F_lo,i) / 2.

enum class LpStatus {
  kOk,            ///< optimum found (margin may be negative: the equalities hold, a limit does not)
  kInconsistent,  ///< E F = d has no solution (least-squares residual above tolerance)
  kTooLarge,      ///< more than max_candidates vertex candidates: not decided
};
const char* to_string(LpStatus s);

struct MarginLp {
  LpStatus status = LpStatus::kInconsistent;
  double margin = 0;        ///< N, the optimal s (kOk only)
  Eigen::VectorXd F;        ///< N, an optimal thrust vector (kOk only)
  double residual = 0;      ///< max |E F - d| of the returned F (or of E^+ d when inconsistent)
  int kernel_dimension = 0; ///< k
};

/// The LP above. `tolerance` is relative: equality residual <= tolerance * (1 + |d|_inf).
MarginLp max_margin_lp(const Eigen::MatrixXd& E, const Eigen::VectorXd& d, const Eigen::VectorXd& F_lo,
                       const Eigen::VectorXd& F_hi, long max_candidates = 2'000'000, double tolerance = 1e-10);

/// Relaxed hover at FIXED (n, Omega): (E1) and (E2) as the equality E F = d (E = [A_tau; n^T A_f],
/// d = [torque_demand; m g]), (E4) ignored. n is normalised first.
MarginLp relaxed_hover_lp(const HoverModel& model, const Vec3& n, double Omega, long max_candidates = 2'000'000);

/// Still hover at FIXED up direction n: A_tau F = 0, A_f F = m g n.
MarginLp still_hover_lp(const HoverModel& model, const Vec3& n, long max_candidates = 2'000'000);

/// Yaw rates Omega in [-max_rate, max_rate] for which (E1)-(E2) have a solution F at fixed n.
/// If [A_tau; n^T A_f] has rank 4 every Omega does (any_rate = true). Otherwise each left-null
/// vector y of it gives a quadratic y . d(Omega) = 0 whose common real roots are returned (sorted).
struct ConsistentRates {
  bool any_rate = false;
  std::vector<double> rates;
};
ConsistentRates consistent_rates(const HoverModel& model, const Vec3& n, double max_rate);

/// Zero-torque thrust polytope P0 = {F : A_tau F = 0, F_lo <= F <= F_hi}: the largest |A_f F| over
/// it (attained at a vertex; exact enumeration of the C(m, k) 2^k vertex candidates, k = dim ker
/// A_tau). A still hover can exist only if this is >= m g.
struct ZeroTorqueReach {
  LpStatus status = LpStatus::kOk;  ///< kTooLarge if the enumeration was not done
  int kernel_dimension = 0;         ///< dim ker A_tau (0: zero torque forces F = 0)
  bool nonempty = false;            ///< P0 has a point (a vertex was found)
  double max_force = 0;             ///< N, max |A_f F| over P0 (0 if empty)
  Eigen::VectorXd F;                ///< the maximising vertex
};
ZeroTorqueReach zero_torque_reach(const HoverModel& model, long max_candidates = 2'000'000);

}  // namespace ftmr::equilibrium
