// The seed scan's LPs with their set-up done once per direction (scan_lp.hpp: the dual-basis
// derivation).
#include "scan_lp.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "ftmr/core/numerics.hpp"
#include "search_detail.hpp"

namespace ftmr::equilibrium::detail {
namespace {

using numerics::binomial;
using numerics::next_combination;

constexpr double kRankTol = 1e-10;     // as hover_model.cpp
constexpr double kResidualTol = 1e-10; // max_margin_lp's default tolerance
constexpr double kDualTol = 1e-12;     // lambda_j >= -kDualTol (sum lambda = 1)
constexpr int kMaxBasis = kMaxRotors + 1;  // k + 1 <= h + 1

using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxBasis, kMaxBasis>;



Eigen::MatrixXd equality_rows(const HoverModel& m, const Vec3& n) {
  Eigen::MatrixXd E(4, m.m());
  E.topRows<3>() = m.A_tau;
  E.row(3) = n.transpose() * m.A_f;
  return E;
}

}  // namespace

DirectionLp::DirectionLp(const HoverModel& m, const Vec3& n_in, long max_candidates)
    : raw_(n_in),
      n_(n_in.normalized()),
      E_(equality_rows(m, n_)),
      lo_(m.F_lo),
      hi_(m.F_hi),
      max_candidates_(max_candidates),
      svd_(E_, Eigen::ComputeFullU | Eigen::ComputeFullV) {
  svd_.setThreshold(kRankTol);
  const int h = m.m();
  rank_ = static_cast<int>(svd_.rank());
  k_ = h - rank_;
  if (k_ <= 1) return;  // max_margin_lp's closed forms
  if (binomial(2 * h, k_ + 1) > static_cast<double>(max_candidates)) {
    too_large_ = true;
    return;
  }
  if (k_ + 1 > kMaxBasis) return;
  N_ = svd_.matrixV().rightCols(k_);
  // Rows of b = [N; -N]; enumerate the (k+1)-subsets in max_margin_lp's order.
  const int kk = k_ + 1, rows = 2 * h;
  auto b_row = [&](int j, int c) { return j < h ? N_(j, c) : -N_(j - h, c); };
  std::vector<int> idx(static_cast<size_t>(kk));
  for (int i = 0; i < kk; ++i) idx[static_cast<size_t>(i)] = i;
  SmallMat S(kk, kk);
  do {
    for (int i = 0; i < kk; ++i) {
      const int j = idx[static_cast<size_t>(i)];
      for (int c = 0; c < k_; ++c) S(i, c) = b_row(j, c);
      S(i, k_) = -1.0;
    }
    const Eigen::FullPivLU<SmallMat> lu(S);
    if (!lu.isInvertible()) continue;
    const SmallMat inv = lu.inverse();
    // lambda = S^-T (0, ..., 0, -1): minus the last row of S^-1.
    bool dual = true;
    for (int i = 0; i < kk; ++i)
      if (!(-inv(k_, i) >= -kDualTol)) dual = false;
    if (!dual) continue;
    for (int i = 0; i < kk; ++i) {
      idx_.push_back(idx[static_cast<size_t>(i)]);
      lambda_.push_back(-inv(k_, i));
    }
    for (int r = 0; r < kk; ++r)
      for (int c = 0; c < kk; ++c) inv_.push_back(inv(r, c));
    ++bases_;
  } while (next_combination(idx, rows));
  enumerated_ = bases_ > 0;
}

MarginLp DirectionLp::solve(const Eigen::VectorXd& d) const {
  if (!enumerated_) return max_margin_lp(E_, d, lo_, hi_, max_candidates_);
  MarginLp out;
  const Eigen::VectorXd F0 = svd_.solve(d);
  out.residual = (E_ * F0 - d).cwiseAbs().maxCoeff();
  const double dscale = 1.0 + d.cwiseAbs().maxCoeff();
  if (out.residual > kResidualTol * dscale) {
    out.status = LpStatus::kInconsistent;
    return out;
  }
  out.kernel_dimension = k_;
  const int h = static_cast<int>(lo_.size()), kk = k_ + 1;
  Eigen::VectorXd a(2 * h);
  a.head(h) = F0 - lo_;
  a.tail(h) = hi_ - F0;
  // s of every dual-feasible basis; the smallest whose point is primal feasible is the optimum.
  std::vector<double> s(static_cast<size_t>(bases_));
  for (int b = 0; b < bases_; ++b) {
    double v = 0;
    for (int i = 0; i < kk; ++i)
      v += lambda_[static_cast<size_t>(b * kk + i)] * a[idx_[static_cast<size_t>(b * kk + i)]];
    s[static_cast<size_t>(b)] = v;
  }
  const double feas = 1e-12 * std::max(1.0, (hi_ - lo_).cwiseAbs().maxCoeff());
  Eigen::VectorXd z(k_), F(h);
  for (int tries = 0; tries < bases_; ++tries) {
    int best = -1;
    for (int b = 0; b < bases_; ++b)
      if (best < 0 || s[static_cast<size_t>(b)] < s[static_cast<size_t>(best)]) best = b;
    if (!(s[static_cast<size_t>(best)] < std::numeric_limits<double>::infinity())) break;
    const double* inv = &inv_[static_cast<size_t>(best * kk * kk)];
    const int* J = &idx_[static_cast<size_t>(best * kk)];
    for (int c = 0; c < k_; ++c) {  // (z, s) = S^-1 (-a_J)
      double v = 0;
      for (int i = 0; i < kk; ++i) v -= inv[c * kk + i] * a[J[i]];
      z[c] = v;
    }
    F.noalias() = F0 + N_ * z;
    const double sb = s[static_cast<size_t>(best)];
    const double g = std::min((F - lo_).minCoeff(), (hi_ - F).minCoeff());
    if (g >= sb - feas) {
      out.status = LpStatus::kOk;
      out.F = F;
      out.margin = g;
      out.residual = (E_ * out.F - d).cwiseAbs().maxCoeff();
      return out;
    }
    s[static_cast<size_t>(best)] = std::numeric_limits<double>::infinity();
  }
  return max_margin_lp(E_, d, lo_, hi_, max_candidates_);  // round-off left no candidate: enumerate
}

ScanLpCache::ScanLpCache(const HoverModel& m, const HoverAfterFailureOptions& o, long max_candidates)
    : m_(m), o_(o), max_candidates_(max_candidates) {
  for (const Vec3& n : scan_directions(o)) coarse_.emplace_back(m, n, max_candidates);
}

const std::vector<DirectionLp>& ScanLpCache::fine() const {
  if (!fine_) {
    HoverAfterFailureOptions f = o_;
    f.scan_tilts = 3 * o_.scan_tilts;
    f.scan_azimuths = 3 * o_.scan_azimuths;
    fine_ = std::make_unique<std::vector<DirectionLp>>();
    for (const Vec3& n : scan_directions(f)) fine_->emplace_back(m_, n, max_candidates_);
  }
  return *fine_;
}

}  // namespace ftmr::equilibrium::detail
