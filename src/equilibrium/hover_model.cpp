// Hover-after-failure model, the exact max-min LP and the zero-torque reach (hover_model.hpp).
#include "ftmr/equilibrium/hover_model.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ftmr/core/numerics.hpp"
#include "ftmr/core/effectiveness.hpp"

namespace ftmr::equilibrium {
namespace {

using numerics::binomial;
using numerics::next_combination;



/// Numerical rank with the relative threshold used throughout this file.
constexpr double kRankTol = 1e-10;

}  // namespace

const char* to_string(LpStatus s) {
  switch (s) {
    case LpStatus::kOk: return "ok";
    case LpStatus::kInconsistent: return "inconsistent";
    case LpStatus::kTooLarge: return "too_large";
  }
  return "unknown";
}

HoverModel make_hover_model(const Airframe& a, const std::vector<int>& failed) {
  std::string why;
  if (!IsValid(a, &why)) throw std::invalid_argument("airframe \"" + a.name + "\": " + why);
  const int n = a.num_rotors();
  RotorMask mask = 0;
  for (int j : failed) {
    if (j < 0 || j >= n)
      throw std::invalid_argument("failed rotor index " + std::to_string(j) + ": expected 0 <= index < " +
                                  std::to_string(n));
    if (mask & rotor_bit(j)) throw std::invalid_argument("failed rotor index " + std::to_string(j) + " listed twice");
    mask |= rotor_bit(j);
  }
  HoverModel m;
  m.num_rotors = n;
  for (int i = 0; i < n; ++i)
    if (!(mask & rotor_bit(i))) m.healthy.push_back(i);
  if (m.healthy.empty()) throw std::invalid_argument("failed rotors: every rotor is lost");
  const int h = m.m();
  const WrenchMap W = effectiveness(a, mask, FailedColumns::kRemoved);  // per command unit
  m.A_tau.resize(3, h);
  m.A_f.resize(3, h);
  m.F_lo.resize(h);
  m.F_hi.resize(h);
  m.arm = 0;
  for (int c = 0; c < h; ++c) {
    const Rotor& r = a.rotors[static_cast<size_t>(m.healthy[static_cast<size_t>(c)])];
    m.A_tau.col(c) = W.block<3, 1>(0, c) / r.thrust_coefficient;
    m.A_f.col(c) = W.block<3, 1>(3, c) / r.thrust_coefficient;
    m.F_lo[c] = r.thrust_coefficient * r.command_min;
    m.F_hi[c] = r.thrust_coefficient * r.command_max;
  }
  for (const Rotor& r : a.rotors) m.arm = std::max(m.arm, r.position_B.norm());
  if (!(m.arm > 0)) m.arm = 1;
  m.inertia = a.body.inertia;
  m.mass = a.body.mass;
  m.gravity = a.body.gravity;
  m.k_t = a.body.drag_translational;
  m.k_r = a.body.drag_yaw;
  return m;
}

Vec3 torque_demand(const HoverModel& m, const Vec3& n, double Omega) {
  Vec3 t = Omega * Omega * n.cross(m.inertia * n);
  t.z() += m.k_r * Omega * n.z();
  return t;
}

double saturation_margin(const HoverModel& m, const Eigen::VectorXd& F) {
  return std::min((F - m.F_lo).minCoeff(), (m.F_hi - F).minCoeff());
}

double horizontal_force(const HoverModel& m, const Vec3& n_in, const Eigen::VectorXd& F) {
  const Vec3 n = n_in.normalized();
  const Vec3 f = m.A_f * F;
  return (f - f.dot(n) * n).norm();
}

double orbit_radius(const HoverModel& m, const Vec3& n, double Omega, const Eigen::VectorXd& F) {
  const double fh = horizontal_force(m, n, F);
  if (fh == 0) return 0;
  const double den = std::abs(Omega) * std::hypot(m.k_t, m.mass * Omega);
  if (!(den > 0)) return std::numeric_limits<double>::infinity();
  return fh / den;
}

Eigen::Vector2d roll_pitch_from_up(const Vec3& n_in) {
  const Vec3 n = n_in.normalized();
  return {std::atan2(n.y(), n.z()), std::asin(std::clamp(-n.x(), -1.0, 1.0))};
}

MarginLp max_margin_lp(const Eigen::MatrixXd& E, const Eigen::VectorXd& d, const Eigen::VectorXd& lo,
                       const Eigen::VectorXd& hi, long max_candidates, double tolerance) {
  const int m = static_cast<int>(lo.size());
  if (E.cols() != m || hi.size() != m || E.rows() != d.size())
    throw std::invalid_argument("max_margin_lp: inconsistent dimensions");
  MarginLp out;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(kRankTol);
  const int rank = static_cast<int>(svd.rank());
  const Eigen::VectorXd F0 = svd.solve(d);
  out.residual = E.rows() ? (E * F0 - d).cwiseAbs().maxCoeff() : 0.0;
  const double dscale = 1.0 + (d.size() ? d.cwiseAbs().maxCoeff() : 0.0);
  if (out.residual > tolerance * dscale) {
    out.status = LpStatus::kInconsistent;
    return out;
  }
  const int k = m - rank;
  out.kernel_dimension = k;
  // Affine functions g_j(z) = a_j + b_j . z, j < m: F_j - lo_j; j >= m: hi_j - F_j.
  const Eigen::MatrixXd N = svd.matrixV().rightCols(k);
  Eigen::VectorXd a(2 * m);
  Eigen::MatrixXd b(2 * m, k);
  for (int i = 0; i < m; ++i) {
    a[i] = F0[i] - lo[i];
    a[m + i] = hi[i] - F0[i];
    if (k) {
      b.row(i) = N.row(i);
      b.row(m + i) = -N.row(i);
    }
  }
  if (k == 0) {
    out.status = LpStatus::kOk;
    out.F = F0;
    out.margin = a.minCoeff();
    return out;
  }
  if (k == 1) {
    // One kernel direction: maximise min_j (a_j + b_j z) over z in R. The optimum is the
    // crossing of a rising and a falling line (b_i > 0 > b_j) that lies below every other line, or
    // min_j a_j if every slope is 0. Same enumeration as below, with 2 x 2 systems in closed form.
    const double bscale = b.cwiseAbs().maxCoeff();
    double best_s = -std::numeric_limits<double>::infinity(), best_z = 0;
    if (!(bscale > 0)) {
      best_s = a.minCoeff();
    } else {
      const double feas = 1e-12 * std::max(1.0, (hi - lo).cwiseAbs().maxCoeff());
      for (int i = 0; i < 2 * m; ++i) {
        if (!(b(i, 0) > 1e-14 * bscale)) continue;
        for (int j = 0; j < 2 * m; ++j) {
          if (!(b(j, 0) < -1e-14 * bscale)) continue;
          const double z = (a[j] - a[i]) / (b(i, 0) - b(j, 0));
          const double s = a[i] + b(i, 0) * z;
          if (!(s > best_s)) continue;
          if ((a + b.col(0) * z).minCoeff() >= s - feas) {
            best_s = s;
            best_z = z;
          }
        }
      }
    }
    out.status = LpStatus::kOk;
    out.F = F0 + N.col(0) * best_z;
    out.margin = std::min((out.F - lo).minCoeff(), (hi - out.F).minCoeff());
    out.residual = (E * out.F - d).cwiseAbs().maxCoeff();
    return out;
  }
  if (binomial(2 * m, k + 1) > static_cast<double>(max_candidates)) {
    out.status = LpStatus::kTooLarge;
    return out;
  }
  const double scale = std::max(1.0, (hi - lo).cwiseAbs().maxCoeff());
  const double feas = 1e-12 * scale;
  std::vector<int> idx(static_cast<size_t>(k + 1));
  for (int i = 0; i <= k; ++i) idx[static_cast<size_t>(i)] = i;
  Eigen::MatrixXd S(k + 1, k + 1);
  Eigen::VectorXd rhs(k + 1);
  double best = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_z;
  do {
    for (int i = 0; i <= k; ++i) {
      const int j = idx[static_cast<size_t>(i)];
      S.row(i).head(k) = b.row(j);
      S(i, k) = -1.0;  // b_j . z - s = -a_j
      rhs[i] = -a[j];
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(S);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd zs = lu.solve(rhs);
    const double s = zs[k];
    if (!(s > best)) continue;
    const Eigen::VectorXd g = a + b * zs.head(k);
    if (g.minCoeff() >= s - feas) {
      best = s;
      best_z = zs.head(k);
    }
  } while (next_combination(idx, 2 * m));
  if (best_z.size() == 0) {  // cannot happen for a pointed, bounded LP; keep a defined answer
    out.status = LpStatus::kOk;
    out.F = F0;
    out.margin = a.minCoeff();
    return out;
  }
  out.status = LpStatus::kOk;
  out.F = F0 + N * best_z;
  out.margin = std::min((out.F - lo).minCoeff(), (hi - out.F).minCoeff());
  out.residual = (E * out.F - d).cwiseAbs().maxCoeff();
  return out;
}

MarginLp relaxed_hover_lp(const HoverModel& m, const Vec3& n_in, double Omega, long max_candidates) {
  const Vec3 n = n_in.normalized();
  Eigen::MatrixXd E(4, m.m());
  E.topRows<3>() = m.A_tau;
  E.row(3) = n.transpose() * m.A_f;
  Eigen::VectorXd d(4);
  d.head<3>() = torque_demand(m, n, Omega);
  d[3] = m.weight();
  return max_margin_lp(E, d, m.F_lo, m.F_hi, max_candidates);
}

MarginLp still_hover_lp(const HoverModel& m, const Vec3& n_in, long max_candidates) {
  const Vec3 n = n_in.normalized();
  Eigen::MatrixXd E(6, m.m());
  E.topRows<3>() = m.A_tau;
  E.bottomRows<3>() = m.A_f;
  Eigen::VectorXd d = Eigen::VectorXd::Zero(6);
  d.tail<3>() = m.weight() * n;
  return max_margin_lp(E, d, m.F_lo, m.F_hi, max_candidates);
}

ConsistentRates consistent_rates(const HoverModel& m, const Vec3& n_in, double max_rate) {
  const Vec3 n = n_in.normalized();
  Eigen::MatrixXd M(4, m.m());
  M.topRows<3>() = m.A_tau;
  M.row(3) = n.transpose() * m.A_f;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU);
  svd.setThreshold(kRankTol);
  const int rank = static_cast<int>(svd.rank());
  ConsistentRates out;
  if (rank == 4) {
    out.any_rate = true;
    return out;
  }
  // d(Omega) = Omega^2 [G; 0] + Omega [k_r n_z e_z; 0] + [0; m g],  G = n x I n.
  const Vec3 G = n.cross(m.inertia * n);
  const double mg = m.weight();
  struct Quad {
    double a, b, c;
  };
  std::vector<Quad> qs;
  const Eigen::MatrixXd Y = svd.matrixU().rightCols(4 - rank);
  const double tscale = mg * m.arm;
  for (int j = 0; j < Y.cols(); ++j) {
    const Eigen::Vector4d y = Y.col(j);
    Quad q{y.head<3>().dot(G), y.z() * m.k_r * n.z(), y[3] * mg};
    // Normalise by the size each term can reach at |Omega| <= max_rate.
    const double size = std::abs(q.a) * max_rate * max_rate + std::abs(q.b) * max_rate + std::abs(q.c);
    if (size <= 1e-12 * tscale) continue;  // identically satisfied
    qs.push_back({q.a / size, q.b / size, q.c / size});
  }
  if (qs.empty()) {
    out.any_rate = true;
    return out;
  }
  // Roots of the first quadratic (the one with the largest leading behaviour), checked on the rest.
  const Quad& q = qs.front();
  std::vector<double> roots;
  const double eps = 1e-14;
  if (std::abs(q.a) * max_rate * max_rate <= eps) {
    if (std::abs(q.b) * max_rate > eps) roots.push_back(-q.c / q.b);
  } else {
    const double disc = q.b * q.b - 4 * q.a * q.c;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      const double t = -0.5 * (q.b + (q.b >= 0 ? sq : -sq));  // cancellation-free pair
      if (t != 0) {
        roots.push_back(t / q.a);
        roots.push_back(q.c / t);
      } else {
        roots.push_back(0.0);
      }
    }
  }
  for (double r : roots) {
    if (!(std::abs(r) <= max_rate)) continue;
    bool ok = true;
    for (size_t j = 1; j < qs.size(); ++j)
      if (std::abs(qs[j].a * r * r + qs[j].b * r + qs[j].c) > 1e-9) ok = false;
    if (ok) out.rates.push_back(r);
  }
  std::sort(out.rates.begin(), out.rates.end());
  return out;
}

ZeroTorqueReach zero_torque_reach(const HoverModel& m, long max_candidates) {
  ZeroTorqueReach out;
  const int h = m.m();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(m.A_tau), Eigen::ComputeFullV);
  svd.setThreshold(kRankTol);
  const int k = h - static_cast<int>(svd.rank());
  out.kernel_dimension = k;
  const double scale = std::max(1.0, (m.F_hi - m.F_lo).cwiseAbs().maxCoeff());
  const double tol = 1e-9 * scale;
  auto in_box = [&](const Eigen::VectorXd& F) {
    return ((F - m.F_lo).array() >= -tol).all() && ((m.F_hi - F).array() >= -tol).all();
  };
  auto consider = [&](const Eigen::VectorXd& F) {
    if (!in_box(F)) return;
    const double f = (m.A_f * F).norm();
    if (!out.nonempty || f > out.max_force) {
      out.nonempty = true;
      out.max_force = f;
      out.F = F;
    }
  };
  if (k == 0) {
    consider(Eigen::VectorXd::Zero(h));
    return out;
  }
  if (binomial(h, k) * std::pow(2.0, k) > static_cast<double>(max_candidates)) {
    out.status = LpStatus::kTooLarge;
    return out;
  }
  const Eigen::MatrixXd N = svd.matrixV().rightCols(k);  // F = N z
  std::vector<int> idx(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) idx[static_cast<size_t>(i)] = i;
  Eigen::MatrixXd Ns(k, k);
  Eigen::VectorXd rhs(k);
  do {
    for (int i = 0; i < k; ++i) Ns.row(i) = N.row(idx[static_cast<size_t>(i)]);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(Ns);
    if (!lu.isInvertible()) continue;
    for (unsigned sides = 0; sides < (1u << k); ++sides) {
      for (int i = 0; i < k; ++i) {
        const int r = idx[static_cast<size_t>(i)];
        rhs[i] = (sides >> i) & 1u ? m.F_hi[r] : m.F_lo[r];
      }
      consider(N * lu.solve(rhs));
    }
  } while (next_combination(idx, h));
  return out;
}

}  // namespace ftmr::equilibrium
