#pragma once
// Spinning hover of an airframe with rotor drag (core/airframe.hpp Rotor, sim/rotor_drag.hpp).
// Derivation: docs/rotor-drag.md, "Spinning hover with rotor drag".
//
// Frames and units as hover_model.hpp (B body FLU z up, SI, thrusts F_i in N). In a steady spin at
// yaw rate Omega about a world-vertical axis the whole body rotates rigidly about that axis: with
// n the world up direction seen in B and d the CoM position relative to the axis (in B, d . n = 0,
// |d| = orbit radius), every body point x moves at Omega n x (d + x), so
//   CoM velocity  v_c = Omega n x d,   CoM acceleration  -Omega^2 d,
//   hub velocity  v_i = Omega n x (d + p_i),   v_perp,i = (I - a_i a_i^T) v_i,
//   rotor speed   omega_i = sqrt(F_i / k_w,i),
//   drag          D_i = -c_d,i omega_i v_perp,i,   M_i = -c_roll,i omega_i v_perp,i.
// Newton and Euler (w = Omega n constant in B) give six balances in B:
//   (R_f)   A_f F + sum_i D_i - k_t v_c - m g n + m Omega^2 d = 0
//   (R_tau) A_tau F + sum_i (p_i x D_i + M_i) - Omega^2 n x (I n) - k_r Omega n_z e_z = 0
// with n . n = 1 and n . d = 0. Without rotor drag (R_f) is (E2) plus the orbit of hover_model.hpp
// (|d| = |f_h| / (|Omega| sqrt(k_t^2 + m^2 Omega^2))) and (R_tau) is (E1).
//
// At fixed (n, Omega) and fixed rotor speeds the balances are linear in (F, d); eliminating d
// leaves four equations E F = e and the exact max-min LP of hover_model.hpp. The rotor speeds are
// then updated from F (fixed point): drag_hover_lp. The whole family is searched by DragHoverNlp
// (Ipopt and NLopt SLSQP, from drag_hover_lp seeds), as the drag-free relaxed hover.
#include <string>

#include <Eigen/Core>

#include "ftmr/core/airframe.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"
#include "ftmr/equilibrium/hover_model.hpp"
#include "ftmr/equilibrium/hover_nlp.hpp"

namespace ftmr::equilibrium {

/// Rotor drag of the healthy rotors of a HoverModel (columns in the model's order).
struct HoverDrag {
  bool any = false;                                ///< some healthy rotor has a drag term
  Eigen::Matrix<double, 3, Eigen::Dynamic> p;      ///< hub positions, m, B
  Eigen::Matrix<double, 3, Eigen::Dynamic> a;      ///< unit axes, B
  Eigen::VectorXd c_d, c_roll;                     ///< N s/m per rad/s, N s per rad/s
  Eigen::VectorXd inv_k_w;                         ///< 1 / k_w, rad^2/(N s^2); 0 without a drag term
  bool reversible = false;                         ///< a healthy rotor has F_lo < 0 (not modelled with drag)

  /// omega_i = sqrt(max(F_i, 0) / k_w,i), rad/s.
  double speed(int i, double F) const;
};
HoverDrag make_hover_drag(const Airframe& airframe, const HoverModel& model);

/// Residuals [R_tau; R_f] (N m, N) of the balances above at (n, Omega, F, d); n is used as given.
Vec6 drag_hover_residual(const HoverModel& model, const HoverDrag& drag, const Vec3& n, double Omega,
                         const Eigen::VectorXd& F, const Vec3& d);

/// The fixed-point LP at fixed (n, Omega): margin-maximal F with its orbit offset d.
struct DragLp {
  LpStatus status = LpStatus::kInconsistent;
  double margin = 0;     ///< N (kOk)
  Eigen::VectorXd F;     ///< N (kOk)
  Vec3 d = Vec3::Zero(); ///< m, B, CoM relative to the spin axis
  int iterations = 0;    ///< fixed-point passes
  bool converged = false;  ///< rotor speeds settled (max change <= 1e-9 of the largest speed)
};
DragLp drag_hover_lp(const HoverModel& model, const HoverDrag& drag, const Vec3& n, double Omega,
                     int max_iterations = 30, long max_candidates = 2'000'000);

/// maximise sigma over x = [n (3), w = Omega / W, u (m) = sqrt(F / F_hi), zeta (3) = d / arm,
/// sigma = s / T]; rows [R_tau / (m g arm) (3), R_f / (m g) (3), n.n - 1, n . zeta | |zeta|^2 <=
/// (R_max / arm)^2, F - F_lo - s >= 0 (m), F_hi - F - s >= 0 (m)] (F = F_hi u^2, rows in units of T).
/// Every row is a polynomial of degree <= 4 in x; the Jacobian is by central differences (step
/// 1e-6 on O(1) variables: error ~1e-11), the Hessian of the Lagrangian by second differences
/// (step 1e-4: error ~1e-8), both checked against each other in tests/equilibrium/drag_hover_test.cpp.
class DragHoverNlp final : public HoverNlp {
 public:
  /// Throws std::invalid_argument unless rate_lo <= rate_hi are finite, max_orbit_radius > 0 and
  /// every healthy rotor has F_lo >= 0 and F_hi > 0.
  DragHoverNlp(const HoverModel& model, const HoverDrag& drag, double rate_lo, double rate_hi,
               double max_orbit_radius);
  Eigen::VectorXd pack(const Vec3& n, double Omega, const Eigen::VectorXd& F, const Vec3& d, double s) const;
  void unpack(const Eigen::VectorXd& x, Vec3* n, double* Omega, Eigen::VectorXd* F, Vec3* d, double* s) const;
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override;
  void jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const override;
  void hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& H) const override;
  /// Index of sigma and the number of variables that the equalities depend on (n, w, u, zeta).
  int num_state_variables() const { return num_variables() - 1; }

 private:
  const HoverModel& model_;
  const HoverDrag& drag_;
  double R_, W_, T_, L_;
};

/// Spinning hover with rotor drag: the counterpart of the drag-free search in
/// hover_after_failure.cpp (seed scan by drag_hover_lp, Ipopt + NLopt multi-start, exchange,
/// re-check of the balances to 1e-9 after a Newton polish). Fills SpinningHover including
/// orbit_offset and rotor_speeds.
SpinningHover solve_spinning_with_drag(const HoverModel& model, const HoverDrag& drag,
                                       const HoverAfterFailureOptions& options);

}  // namespace ftmr::equilibrium
