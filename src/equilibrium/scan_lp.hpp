#pragma once
// Internal (not installed): the seed scan's exact LPs with their set-up done once per direction.
//
// At a fixed up direction n the scan solves, for many right-hand sides d (yaw rates Omega, and
// the yaw-damping study's k_r), the LP of max_margin_lp (hover_model.hpp)
//     max s  s.t.  E F = d,  F_lo + s <= F <= F_hi - s,   E = [A_tau; n^T A_f]  (4 x h).
// With F = F0 + N z (F0 = E^+ d, N an orthonormal kernel basis, k = h - rank E columns) it is
//     max s  s.t.  s <= a_j + b_j . z  (j < 2h),   a = [F0 - F_lo; F_hi - F0],  b = [N; -N],
// whose dual is   min sum_j lambda_j a_j  s.t.  lambda >= 0, sum_j lambda_j = 1, sum_j lambda_j b_j = 0.
// The dual's feasible set depends on n only. A basis J (k + 1 rows, S_J = [b_J, -1] invertible)
// is dual feasible iff lambda_J = S_J^-T (0, ..., 0, -1) >= 0; its primal point solves
// S_J (z, s) = -a_J and has s = lambda_J . a_J. Any basis that is dual feasible and whose point is
// primal feasible is optimal (weak duality), and one exists (the LP is feasible and bounded:
// rows j and h + j give s <= (a_j + a_{h+j}) / 2). So the dual-feasible bases are enumerated once
// per direction (the same k+1-subsets max_margin_lp enumerates per call) and every d costs one
// dot product per basis plus the primal check of the smallest. k <= 1 and oversized enumerations
// are handed to max_margin_lp itself (its closed form / its kTooLarge status).
#include <Eigen/Core>
#include <Eigen/SVD>
#include <memory>
#include <vector>

#include "ftmr/equilibrium/hover_after_failure.hpp"
#include "ftmr/equilibrium/hover_model.hpp"

namespace ftmr::equilibrium::detail {

/// The LP above at one direction; thread-compatible (const after construction).
class DirectionLp {
 public:
  /// `n` is normalised; `max_candidates` as max_margin_lp's (kTooLarge beyond it).
  DirectionLp(const HoverModel& m, const Vec3& n, long max_candidates);

  /// max_margin_lp(E, d, F_lo, F_hi, max_candidates): the same optimum value; the same point where
  /// the optimum is unique (ties between optimal vertices may pick another optimal vertex).
  MarginLp solve(const Eigen::VectorXd& d) const;

  const Vec3& raw() const { return raw_; }  ///< the direction as given
  const Vec3& n() const { return n_; }      ///< normalised
  int rank() const { return rank_; }        ///< rank of E (threshold 1e-10, as consistent_rates)

 private:
  Vec3 raw_, n_;
  Eigen::MatrixXd E_;
  Eigen::VectorXd lo_, hi_;
  long max_candidates_;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_;
  int rank_ = 0, k_ = 0;
  bool enumerated_ = false;       ///< false: solve() calls max_margin_lp
  bool too_large_ = false;
  Eigen::MatrixXd N_;             ///< h x k kernel basis (as max_margin_lp's)
  /// Dual-feasible bases, in the enumeration order: rows idx_[b * (k+1) + i], multipliers
  /// lambda_ (same layout), primal solution map inv_ (b-th (k+1) x (k+1) block, row-major).
  std::vector<int> idx_;
  std::vector<double> lambda_, inv_;
  int bases_ = 0;
};

/// The scan's DirectionLp for each direction of scan_directions(o) (and of the 3 x finer grid,
/// built on first use). Depends on the rotor geometry and limits only, so one cache serves every
/// search of a failure set (the classification and every point of its yaw-damping study).
class ScanLpCache {
 public:
  ScanLpCache(const HoverModel& m, const HoverAfterFailureOptions& o, long max_candidates);
  const std::vector<DirectionLp>& coarse() const { return coarse_; }
  const std::vector<DirectionLp>& fine() const;  ///< scan_tilts, scan_azimuths x 3

 private:
  HoverModel m_;
  HoverAfterFailureOptions o_;
  long max_candidates_;
  std::vector<DirectionLp> coarse_;
  mutable std::unique_ptr<std::vector<DirectionLp>> fine_;
};

}  // namespace ftmr::equilibrium::detail
