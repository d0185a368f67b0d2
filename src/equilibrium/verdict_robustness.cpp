// Robustness of a controllable / still verdict to geometry error (verdict_robustness.hpp).
// Every step cites docs/verdict-robustness.md ("doc §n").
#include "ftmr/equilibrium/verdict_robustness.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "ftmr/core/format.hpp"
#include "ftmr/core/numerics.hpp"
#include "ftmr/core/validation.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"

namespace ftmr::equilibrium {
namespace {

using numerics::next_combination;

constexpr double kRankTol = 1e-10;
constexpr double kMaxAxisError = 0.17453292519943295;  // 10 deg


/// max s subject to E F = d and C F + gamma s <= b (every row), by vertex enumeration in the
/// kernel coordinates F = F0 + N z (as max_margin_lp, hover_model.hpp). Empty if infeasible or the
/// enumeration is too large. The rows must bound s above (the box rows do).
std::optional<double> max_s_lp(const Eigen::MatrixXd& E, const Eigen::VectorXd& d, const Eigen::MatrixXd& C,
                               const Eigen::VectorXd& gamma, const Eigen::VectorXd& b) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(kRankTol);
  const Eigen::VectorXd F0 = svd.solve(d);
  const double dscale = 1.0 + d.cwiseAbs().maxCoeff();
  if ((E * F0 - d).cwiseAbs().maxCoeff() > 1e-10 * dscale) return std::nullopt;
  const int m = static_cast<int>(E.cols());
  const int k = m - static_cast<int>(svd.rank());
  const Eigen::MatrixXd N = svd.matrixV().rightCols(k);
  const int rows = static_cast<int>(C.rows());
  // Row j: A_j . x <= r_j with x = (z, s).
  Eigen::MatrixXd A(rows, k + 1);
  A.leftCols(k) = C * N;
  A.col(k) = gamma;
  const Eigen::VectorXd r = b - C * F0;
  const double feas = 1e-11 * (1.0 + r.cwiseAbs().maxCoeff());
  double combos = 1;
  for (int i = 1; i <= k + 1; ++i) combos = combos * (rows - (k + 1) + i) / i;
  if (combos > 2e6) return std::nullopt;
  std::vector<int> idx(static_cast<size_t>(k + 1));
  for (int i = 0; i <= k; ++i) idx[static_cast<size_t>(i)] = i;
  std::optional<double> best;
  Eigen::MatrixXd S(k + 1, k + 1);
  Eigen::VectorXd rhs(k + 1);
  do {
    for (int i = 0; i <= k; ++i) {
      S.row(i) = A.row(idx[static_cast<size_t>(i)]);
      rhs[i] = r[idx[static_cast<size_t>(i)]];
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(S);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd x = lu.solve(rhs);
    if (best && !(x[k] > *best)) continue;
    if (((A * x - r).array() <= feas).all()) best = x[k];
  } while (next_combination(idx, rows));
  return best;
}

/// The still-hover equality of doc §2 at up direction n: E = [A_tau; n^T A_f] (4 x m).
Eigen::MatrixXd still_rows(const HoverModel& m, const Vec3& n) {
  Eigen::MatrixXd E(4, m.m());
  E.topRows<3>() = m.A_tau;
  E.row(3) = n.transpose() * m.A_f;
  return E;
}

std::string num(double v) { return format_number(v); }

}  // namespace

bool VerdictRobustnessOptions::IsValid(std::string* why) const {
  auto bad = [why](const std::string& key, const std::string& cond, double got) {
    return InvalidBecause(why, key + ": expected " + cond + ", got " + format_number(got));
  };
  if (!(position_error >= 0 && position_error <= 0.1))
    return bad("position_error", "a value in [0, 0.1] m", position_error);
  if (!(axis_error >= 0 && axis_error <= kMaxAxisError))
    return bad("axis_error", "a value in [0, 0.1745] rad (10 deg)", axis_error);
  if (!(survival_margin_fraction >= 0 && survival_margin_fraction <= 0.5))
    return bad("survival_margin_fraction", "a value in [0, 0.5]", survival_margin_fraction);
  if (random_vertices < 0 || random_vertices > 10000) return bad("random_vertices", "in [0, 10000]", random_vertices);
  return true;
}

std::pair<Vec3, Vec3> axis_tangent_basis(const Vec3& axis) {
  const Vec3 a = axis.normalized();
  int e = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(a[i]) < std::abs(a[e])) e = i;
  const Vec3 u1 = a.cross(Vec3::Unit(e)).normalized();
  return {u1, a.cross(u1)};
}

Airframe perturbed_airframe(const Airframe& airframe, const std::vector<int>& healthy, const Eigen::MatrixXd& off) {
  if (off.rows() != static_cast<Eigen::Index>(healthy.size()) || off.cols() != 5)
    throw std::invalid_argument("perturbed_airframe: offsets must be (healthy rotors) x 5");
  Airframe out = airframe;
  for (size_t r = 0; r < healthy.size(); ++r) {
    const int i = healthy[r];
    if (i < 0 || i >= airframe.num_rotors()) throw std::invalid_argument("perturbed_airframe: rotor index out of range");
    Rotor& rot = out.rotors[static_cast<size_t>(i)];
    const auto [u1, u2] = axis_tangent_basis(rot.axis_B);
    const Eigen::Index ri = static_cast<Eigen::Index>(r);
    rot.position_B += Vec3(off(ri, 0), off(ri, 1), off(ri, 2));
    rot.axis_B = (rot.axis_B.normalized() + off(ri, 3) * u1 + off(ri, 4) * u2).normalized();
  }
  return out;
}

std::optional<double> still_margin_upper_bound(const HoverModel& m, const Vec3& n_ref_in) {
  const int h = m.m();
  const Vec3 n_ref = n_ref_in.normalized();
  const double mg = m.weight();
  const Eigen::MatrixXd E = m.A_tau;
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(3);
  // Rows: box (2h); the force row sum_i e_i F_i (+ gamma s) >= m g with e_i = +-1; n_ref . A_f F
  // <= m g; for the sign-pattern LPs (doc §5) also e_i F_i >= 0 and s <= 0.
  // mode 0: e = 1, no sign rows (margin >= 0); mode 1: sign pattern `neg` (bit i: F_i <= 0);
  // mode 2: e = 1 with sum F - 2 h s >= m g (every pattern at once, for many rotors).
  auto solve = [&](int mode, unsigned neg) {
    const int rows = 2 * h + 2 + (mode == 0 ? 0 : 1) + (mode == 1 ? h : 0);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(rows, h);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(rows), b = Eigen::VectorXd::Zero(rows);
    for (int i = 0; i < h; ++i) {
      C(i, i) = -1;  // -F_i + s <= -F_lo,i
      g[i] = 1;
      b[i] = -m.F_lo[i];
      C(h + i, i) = 1;  // F_i + s <= F_hi,i
      g[h + i] = 1;
      b[h + i] = m.F_hi[i];
    }
    int r = 2 * h;
    for (int i = 0; i < h; ++i) C(r, i) = (mode == 1 && ((neg >> i) & 1u)) ? 1.0 : -1.0;  // -sum e_i F_i <= -m g
    g[r] = mode == 2 ? 2.0 * h : 0.0;
    b[r++] = -mg;
    C.row(r) = n_ref.transpose() * m.A_f;  // n_ref . f <= m g
    b[r++] = mg;
    if (mode != 0) {
      g[r] = 1;  // s <= 0
      b[r++] = 0;
    }
    if (mode == 1)
      for (int i = 0; i < h; ++i) C(r++, i) = ((neg >> i) & 1u) ? 1.0 : -1.0;  // e_i F_i >= 0
    return max_s_lp(E, d, C, g, b);
  };
  const std::optional<double> first = solve(0, 0u);
  if (first && *first >= 0) return first;
  // No still hover with margin >= 0 (or none satisfies the relaxation): bound the negative margin.
  std::optional<double> best;
  if (h <= 10) {
    for (unsigned neg = 0; neg < (1u << h); ++neg) {
      const std::optional<double> v = solve(1, neg);
      if (v && (!best || *v > *best)) best = v;
    }
  } else {
    best = solve(2, 0u);
  }
  if (!best) return std::nullopt;
  return std::min(*best, 0.0);
}

VerdictRobustness robustness_not_analysed(const VerdictRobustnessOptions& o, std::string reason) {
  VerdictRobustness r;
  r.position_error = o.position_error;
  r.axis_error = o.axis_error;
  r.reason = std::move(reason);
  return r;
}

VerdictRobustness verdict_robustness(const Airframe& af, const std::vector<int>& failed, bool controllable,
                                     const Eigen::VectorXd& thrusts_all, const Vec3& up,
                                     const VerdictRobustnessOptions& o) {
  ValidateOrThrow(o, "VerdictRobustnessOptions");
  const HoverModel m = make_hover_model(af, failed);
  if (thrusts_all.size() != m.num_rotors || !thrusts_all.allFinite() || !up.allFinite() || !(up.norm() > 0))
    throw std::invalid_argument("verdict_robustness: the still hover must give every rotor's thrust and a direction");
  VerdictRobustness out = robustness_not_analysed(o, "");
  out.healthy = m.healthy;
  out.method =
      "first-order affinely adjusted thrusts + rigorous second-order remainder (certified lower bound); "
      "vertex search with a relaxation LP (upper bound); docs/verdict-robustness.md";
  const int h = m.m();
  if ((m.F_lo.array() < 0).any()) {
    out.reason = "a rotor's lower thrust limit is negative: the relaxation and the positive-kernel argument of "
                 "docs/verdict-robustness.md need F_min >= 0";
    return out;
  }
  out.analysed = true;
  const double mg = m.weight();
  const Vec3 n = up.normalized();
  Eigen::VectorXd Fs(h);
  for (int c = 0; c < h; ++c) Fs[c] = thrusts_all[m.healthy[static_cast<size_t>(c)]];
  out.nominal_margin = saturation_margin(m, Fs);

  // Geometry of the healthy rotors (doc §1): p_i, a_i, sigma_i = s_i c_i, tangent basis.
  const double dp = o.position_error, T = std::tan(o.axis_error), tau = std::sqrt(2.0) * T;
  std::vector<Vec3> p(static_cast<size_t>(h)), a(static_cast<size_t>(h)), u1(static_cast<size_t>(h)),
      u2(static_cast<size_t>(h));
  std::vector<double> sigma(static_cast<size_t>(h));
  for (int c = 0; c < h; ++c) {
    const Rotor& r = af.rotors[static_cast<size_t>(m.healthy[static_cast<size_t>(c)])];
    const size_t cc = static_cast<size_t>(c);
    p[cc] = r.position_B;
    a[cc] = r.axis_B.normalized();
    sigma[cc] = spin_sign(r.spin) * r.moment_ratio;
    std::tie(u1[cc], u2[cc]) = axis_tangent_basis(a[cc]);
  }

  // Search first needs nothing but the first-order sensitivities; both use E (doc §2).
  const Eigen::MatrixXd E = still_rows(m, n);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(4);
  d[3] = mg;
  // Generators g_k (doc §2): 5 per healthy rotor, column c, per unit xi_k.
  const int K = 5 * h;
  Eigen::MatrixXd G(4, K);
  for (int c = 0; c < h; ++c) {
    const size_t cc = static_cast<size_t>(c);
    for (int e = 0; e < 3; ++e) {
      G.col(5 * c + e).head<3>() = dp * Vec3::Unit(e).cross(a[cc]);
      G(3, 5 * c + e) = 0;
    }
    const Vec3 uj[2] = {u1[cc], u2[cc]};
    for (int j = 0; j < 2; ++j) {
      G.col(5 * c + 3 + j).head<3>() = T * (p[cc].cross(uj[j]) + sigma[cc] * uj[j]);
      G(3, 5 * c + 3 + j) = T * n.dot(uj[j]);
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svdE(E, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svdE.singularValues();
  const bool full_row_rank = h >= 4 && sv.size() == 4 && sv[3] > kRankTol * std::max(1.0, sv[0]);
  Eigen::MatrixXd Hk, Epinv;  // m x K: H_k = -E^+ g_k (doc §3); E^+ (m x 4)
  if (full_row_rank) {
    Epinv = svdE.matrixV() * sv.cwiseInverse().asDiagonal() * svdE.matrixU().transpose();
    Hk = -Epinv * G;
  }
  // F0 along the kernel of the 6-row nominal still hover (doc §3), maximising the robust margin.
  Eigen::MatrixXd E6(6, h);
  E6.topRows<3>() = m.A_tau;
  E6.bottomRows<3>() = m.A_f;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd6(E6, Eigen::ComputeFullV);
  svd6.setThreshold(kRankTol);
  const int k6 = h - static_cast<int>(svd6.rank());
  auto spread = [&](const Eigen::VectorXd& F0) {  // S_j = sum_k |F0_c(k)| |H_kj|
    Eigen::VectorXd S = Eigen::VectorXd::Zero(h);
    for (int k = 0; k < K; ++k) S += std::abs(F0[k / 5]) * Hk.col(k).cwiseAbs();
    return S;
  };
  auto robust_margin = [&](const Eigen::VectorXd& F0) {
    const Eigen::VectorXd S = spread(F0);
    return std::min((F0 - m.F_lo - S).minCoeff(), (m.F_hi - F0 - S).minCoeff());
  };
  Eigen::VectorXd F0 = Fs;
  if (full_row_rank && k6 == 1) {
    const Eigen::VectorXd N = svd6.matrixV().rightCols(1);
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    for (int i = 0; i < h; ++i) {
      if (std::abs(N[i]) < 1e-14) continue;
      const double t1 = (m.F_lo[i] - Fs[i]) / N[i], t2 = (m.F_hi[i] - Fs[i]) / N[i];
      lo = std::max(lo, std::min(t1, t2));
      hi = std::min(hi, std::max(t1, t2));
    }
    if (std::isfinite(lo) && std::isfinite(hi) && hi > lo) {
      // robust_margin is concave in t (affine minus convex): golden section is exact up to tol.
      const auto best = numerics::golden_section_max([&](double t) { return robust_margin(Fs + N * t); }, lo, hi,
                                                     1e-12 * std::max(1.0, hi - lo));
      if (best.value > robust_margin(Fs)) F0 = Fs + N * best.x;
    }
  }

  // ---- certified lower bound (doc §3-§4), entrywise
  if (!full_row_rank) {
    out.reason = "no certificate: the still-hover equality [A_tau; n^T A_f] of the " + std::to_string(h) +
                 " healthy rotors does not have full row rank 4 (a rank-deficient nominal still hover: a small "
                 "geometry error adds an independent equation, doc §6)";
  } else {
    const double s_aff = robust_margin(F0);
    const Eigen::VectorXd S = spread(F0);
    Eigen::MatrixXd D(h, K);
    for (int k = 0; k < K; ++k) D.col(k) = F0[k / 5] * Hk.col(k);
    // Entrywise bounds per column (doc §4, (B1)-(B2)); q >= |w|^2.
    const double q = tau * tau;
    auto crossb = [](const Vec3& X, const Vec3& Y) {  // |(x cross y)_r| <= this when |x| <= X, |y| <= Y
      return Vec3(X.y() * Y.z() + X.z() * Y.y(), X.z() * Y.x() + X.x() * Y.z(), X.x() * Y.y() + X.y() * Y.x());
    };
    Eigen::MatrixXd Cb(4, h), NL(4, h);
    double tq2 = 0;
    const Vec3 DP = Vec3::Constant(dp), an = n.cwiseAbs();
    for (int c = 0; c < h; ++c) {
      const size_t cc = static_cast<size_t>(c);
      const Vec3 A = a[cc].cwiseAbs(), P = p[cc].cwiseAbs();
      const Vec3 W = T * (u1[cc].cwiseAbs() + u2[cc].cwiseAbs());  // |w_c|
      const Vec3 dA = W + A * (q / 2);                              // |(a' - a)_c|
      const Vec3 Ap = A + dA;                                       // |a'_c|
      const Vec3 nlA = (A + W) * (q / 2);                           // |(a' - a - w)_c|
      const Vec3 ct = crossb(DP, Ap) + crossb(P, dA) + std::abs(sigma[cc]) * dA;
      Cb.col(c).head<3>() = ct;
      Cb(3, c) = std::min(an.dot(dA), tau);
      NL.col(c).head<3>() = crossb(DP, dA) + crossb(P, nlA) + std::abs(sigma[cc]) * nlA;
      NL(3, c) = an.dot(nlA);
      const double ctn = std::min(ct.norm(), std::sqrt(3.0) * dp + (p[cc].norm() + std::abs(sigma[cc])) * tau);
      tq2 += ctn * ctn;
    }
    // (B3) residual of E' F(xi) = d, entrywise, with the round-off of the nominal equalities.
    Eigen::Vector4d rb = (E * F0 - d).cwiseAbs();
    for (int k = 0; k < K; ++k) rb += (E * D.col(k) + F0[k / 5] * G.col(k)).cwiseAbs();
    rb += NL * F0.cwiseAbs() + Cb * S;
    // Correction eta = -E^+ (I + dE E^+)^{-1} rho: E' eta = -rho. |dE E^+| <= B = Cb |E^+|; with
    // spectral radius of B < 1, |(I + dE E^+)^{-1} rho| <= (I - B)^{-1} rb (a nonnegative Neumann
    // series) and |eta| <= |E^+| (I - B)^{-1} rb.
    const Eigen::MatrixXd Pabs = Epinv.cwiseAbs();  // m x 4
    const Eigen::Matrix4d B = Cb * Pabs;
    const double radius = Eigen::EigenSolver<Eigen::Matrix4d>(B, false).eigenvalues().cwiseAbs().maxCoeff();
    // Rank 3 of the perturbed torque map (controllable, doc §6): sigma_3(A_tau) > |dA_tau|_F.
    Eigen::JacobiSVD<Eigen::MatrixXd> svdT(Eigen::MatrixXd(m.A_tau));
    const Eigen::VectorXd st = svdT.singularValues();
    const bool rank_robust = st.size() == 3 && st[2] > std::sqrt(tq2);
    if (!(radius < 1)) {
      out.reason = "no certificate: the box is too large for the bound (spectral radius of |dE| |E^+| bound = " +
                   num(radius) + " >= 1)";
    } else {
      const Eigen::Vector4d yb = (Eigen::Matrix4d::Identity() - B).partialPivLu().solve(rb);
      const Eigen::VectorXd eta = Pabs * yb.cwiseMax(0.0);  // |eta_j| <= eta_j
      const Eigen::VectorXd Fbar = F0.cwiseAbs() + S + eta;
      double lower = std::numeric_limits<double>::infinity();
      for (int j = 0; j < h; ++j)
        lower = std::min({lower, F0[j] - m.F_lo[j] - S[j] - eta[j], m.F_hi[j] - F0[j] - S[j] - eta[j]});
      // (B4) horizontal force at the corrected point; P = I - n n^T.
      const Eigen::Matrix3d Pn = Eigen::Matrix3d::Identity() - n * n.transpose();
      const Eigen::MatrixXd PAf = Pn * m.A_f;
      Eigen::JacobiSVD<Eigen::MatrixXd> svdA(PAf);
      double H = (PAf * F0).norm() + svdA.singularValues()[0] * eta.norm();
      for (int k = 0; k < K; ++k) H += (PAf * D.col(k)).norm();
      for (int c = 0; c < h; ++c) H += std::min(tau, 2.0) * Fbar[c];  // |(a' - a)| |F1_i|
      const double one_minus_lambda = 1.0 - mg / std::hypot(mg, H);
      const double lb = lower - one_minus_lambda * Fbar.maxCoeff();
      out.first_order_margin = s_aff;
      out.remainder = std::max(0.0, s_aff - lb);
      out.worst_case_margin = lb;
      if (controllable && !rank_robust) {
        out.reason = "the rank 3 of the torque map is not guaranteed in the box (sigma_3 = " +
                     num(st.size() == 3 ? st[2] : 0.0) + " <= " + num(std::sqrt(tq2)) + ")";
        out.fragile = true;
      }
    }
  }

  // ---- search for the worst geometry (doc §5): sign patterns, then pseudo-random vertices.
  std::vector<Eigen::VectorXd> patterns;
  if (full_row_rank) {
    Eigen::MatrixXd D(h, K);
    for (int k = 0; k < K; ++k) D.col(k) = F0[k / 5] * Hk.col(k);
    const Eigen::VectorXd S = spread(F0);
    std::vector<std::pair<double, int>> sides;  // (robust slack, j or h + j)
    for (int j = 0; j < h; ++j) {
      sides.push_back({F0[j] - m.F_lo[j] - S[j], j});
      sides.push_back({m.F_hi[j] - F0[j] - S[j], h + j});
    }
    std::sort(sides.begin(), sides.end());
    for (size_t q = 0; q < std::min<size_t>(4, sides.size()); ++q) {
      const int j = sides[q].second % h;
      const double sgn = sides[q].second < h ? -1.0 : 1.0;  // lower side: push F_j down
      Eigen::VectorXd xi(K);
      for (int k = 0; k < K; ++k) xi[k] = D(j, k) >= 0 ? sgn : -sgn;
      patterns.push_back(xi);
    }
  }
  std::mt19937_64 rng(20261221);
  for (int v = 0; v < o.random_vertices; ++v) {
    Eigen::VectorXd xi(K);
    for (int k = 0; k < K; ++k) xi[k] = (rng() >> 63) ? 1.0 : -1.0;
    patterns.push_back(xi);
  }
  std::optional<double> found;
  for (const Eigen::VectorXd& xi : patterns) {
    Eigen::MatrixXd off(h, 5);
    for (int c = 0; c < h; ++c) {
      for (int e = 0; e < 3; ++e) off(c, e) = dp * xi[5 * c + e];
      for (int j = 0; j < 2; ++j) off(c, 3 + j) = T * xi[5 * c + 3 + j];
    }
    ++out.vertices_tried;
    const HoverModel mp = make_hover_model(perturbed_airframe(af, m.healthy, off), failed);
    const std::optional<double> u = still_margin_upper_bound(mp, n);
    // No F satisfies the relaxation at any margin: no still hover exists at that geometry (-inf).
    const double val = u ? *u : -std::numeric_limits<double>::infinity();
    if (!found || val < *found) {
      found = val;
      out.found_offsets = off;
    }
  }
  if (found && std::isfinite(*found)) out.found_margin = found;
  const double tol = 1e-9 * std::max(1.0, m.F_hi.cwiseAbs().maxCoeff());
  if (found) out.lost_at_found = controllable ? *found <= tol : *found < -tol;
  if (found && !std::isfinite(*found) && out.reason.empty())
    out.reason = "at the found geometry no thrusts satisfy even the relaxation: no still hover exists there";
  const bool guaranteed =
      out.worst_case_margin && (controllable ? *out.worst_case_margin > tol : *out.worst_case_margin >= -tol);
  out.fragile = out.fragile || !guaranteed;
  return out;
}

}  // namespace ftmr::equilibrium

// ---- survival headline (hover_after_failure.hpp; doc §7)

namespace ftmr::equilibrium {

const char* to_string(Survival s) {
  switch (s) {
    case Survival::kSurvived: return "survived";
    case Survival::kBoundary: return "boundary";
    case Survival::kFragile: return "fragile";
    case Survival::kLost: return "lost";
  }
  return "lost";
}

double survival_threshold(const Airframe& a, const VerdictRobustnessOptions& o) {
  double limit = 0;
  for (const Rotor& r : a.rotors) limit = std::max(limit, r.thrust_coefficient * r.command_max);
  return o.survival_margin_fraction * limit;
}

std::optional<double> verdict_margin(const FailureCase& c) {
  switch (c.verdict) {
    case Verdict::kControllable:
    case Verdict::kStill: return c.still.margin;
    case Verdict::kSpinning: return c.spinning.margin;
    case Verdict::kNone: return std::nullopt;
  }
  return std::nullopt;
}

Survival survival_class(const FailureCase& c, double threshold) {
  const std::optional<double> margin = verdict_margin(c);
  if (c.verdict == Verdict::kNone || !margin) return Survival::kLost;
  if (!(*margin > threshold)) return Survival::kBoundary;
  if (c.robustness.analysed && c.robustness.fragile) return Survival::kFragile;
  return Survival::kSurvived;
}

VerdictRobustness case_robustness(const Airframe& a, const FailureCase& c, const VerdictRobustnessOptions& o) {
  if (!o.enabled) return robustness_not_analysed(o, "robustness analysis disabled");
  if (c.verdict != Verdict::kControllable && c.verdict != Verdict::kStill)
    return robustness_not_analysed(o, std::string("not analysed for a ") + to_string(c.verdict) +
                                          " verdict (controllable and still verdicts only)");
  return verdict_robustness(a, c.failed, c.verdict == Verdict::kControllable, c.still.thrusts, c.still.up, o);
}

}  // namespace ftmr::equilibrium
