// Spinning hover with rotor drag (drag_hover.hpp; derivation in docs/rotor-drag.md).
#include "ftmr/equilibrium/drag_hover.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/constants.hpp"
#include "search_detail.hpp"

namespace ftmr::equilibrium {
namespace {

using detail::num;

Mat3 cross_matrix(const Vec3& v) {
  Mat3 K;
  K << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return K;
}

/// Drag force and torque sums of the healthy rotors at rotor speeds omega (B).
void drag_sums(const HoverDrag& dr, const Vec3& n, double Omega, const Eigen::VectorXd& omega, const Vec3& d,
               Vec3* force, Vec3* torque) {
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
  if (dr.any) {
    for (int i = 0; i < dr.p.cols(); ++i) {
      if (omega[i] == 0) continue;
      const Vec3 v = Omega * n.cross(d + dr.p.col(i));
      const Vec3 vp = v - dr.a.col(i) * dr.a.col(i).dot(v);
      const Vec3 D = (-dr.c_d[i] * omega[i]) * vp;
      f += D;
      t += dr.p.col(i).cross(D) - (dr.c_roll[i] * omega[i]) * vp;
    }
  }
  *force = f;
  *torque = t;
}

Vec6 residual_with_speeds(const HoverModel& m, const HoverDrag& dr, const Vec3& n, double Omega,
                          const Eigen::VectorXd& F, const Eigen::VectorXd& omega, const Vec3& d) {
  Vec3 fD, tD;
  drag_sums(dr, n, Omega, omega, d, &fD, &tD);
  Vec6 r;
  Vec3 rt = m.A_tau * F + tD - Omega * Omega * n.cross(m.inertia * n);
  rt.z() -= m.k_r * Omega * n.z();
  const Vec3 rf = m.A_f * F + fD - m.k_t * Omega * n.cross(d) - m.weight() * n + m.mass * Omega * Omega * d;
  r << rt, rf;
  return r;
}

Eigen::VectorXd speeds(const HoverDrag& dr, const Eigen::VectorXd& F) {
  Eigen::VectorXd w(F.size());
  for (int i = 0; i < F.size(); ++i) w[i] = dr.speed(i, F[i]);
  return w;
}

}  // namespace

double HoverDrag::speed(int i, double F) const {
  const double k = inv_k_w[i];
  return k > 0 ? std::sqrt(std::max(F, 0.0) * k) : 0.0;
}

HoverDrag make_hover_drag(const Airframe& a, const HoverModel& m) {
  HoverDrag d;
  const int h = m.m();
  d.p.resize(3, h);
  d.a.resize(3, h);
  d.c_d.resize(h);
  d.c_roll.resize(h);
  d.inv_k_w.resize(h);
  for (int c = 0; c < h; ++c) {
    const Rotor& r = a.rotors[static_cast<size_t>(m.healthy[static_cast<size_t>(c)])];
    d.p.col(c) = r.position_B;
    d.a.col(c) = r.axis_B;
    d.c_d[c] = r.drag_coefficient;
    d.c_roll[c] = r.rolling_moment_coefficient;
    d.inv_k_w[c] = r.has_drag() ? 1.0 / r.motor_constant : 0.0;
    d.any = d.any || r.has_drag();
    if (m.F_lo[c] < 0) d.reversible = true;
  }
  return d;
}

Vec6 drag_hover_residual(const HoverModel& m, const HoverDrag& dr, const Vec3& n, double Omega,
                         const Eigen::VectorXd& F, const Vec3& d) {
  return residual_with_speeds(m, dr, n, Omega, F, speeds(dr, F), d);
}

// ---------------------------------------------------------------------------------------------
// Fixed-point LP. At fixed rotor speeds omega, with N = [n]_x, P_i = I - a_i a_i^T and
// v_i = Omega N (d + p_i):
//   (R_f)   A_f F + B_f d = m g n + Omega sum_i c_d,i omega_i P_i N p_i,
//           B_f = m Omega^2 I - Omega (k_t I + sum_i c_d,i omega_i P_i) N
//   (R_tau) A_tau F + B_t d = Omega^2 n x I n + k_r Omega n_z e_z + Omega sum_i omega_i K_i P_i N p_i,
//           B_t = -Omega sum_i omega_i K_i P_i N,  K_i = c_d,i [p_i]_x + c_roll,i I
//   n . d = 0.
// Seven rows [A B] [F; d] = b. With Q the left null space of B (7 x 3, rank 3 for Omega != 0),
// Q^T A F = Q^T b is the LP's equality and d = B^+ (b - A F).
namespace {

struct LinearForm {
  Eigen::MatrixXd A;                     // 7 x m
  Eigen::Matrix<double, 7, 3> B;
  Eigen::Matrix<double, 7, 1> b;
};

LinearForm linear_form(const HoverModel& m, const HoverDrag& dr, const Vec3& n, double Omega,
                       const Eigen::VectorXd& omega) {
  const int h = m.m();
  const Mat3 N = cross_matrix(n);
  LinearForm L;
  L.A = Eigen::MatrixXd::Zero(7, h);
  L.A.topRows<3>() = m.A_f;
  L.A.middleRows<3>(3) = m.A_tau;
  Mat3 S = m.k_t * Mat3::Identity();
  Mat3 Bt = Mat3::Zero();
  Vec3 bf = m.weight() * n, bt = Omega * Omega * n.cross(m.inertia * n);
  bt.z() += m.k_r * Omega * n.z();
  for (int i = 0; i < h; ++i) {
    if (omega[i] == 0) continue;
    const Mat3 P = Mat3::Identity() - dr.a.col(i) * dr.a.col(i).transpose();
    const Mat3 K = dr.c_d[i] * cross_matrix(dr.p.col(i)) + dr.c_roll[i] * Mat3::Identity();
    S += dr.c_d[i] * omega[i] * P;
    Bt -= Omega * omega[i] * K * P * N;
    bf += Omega * dr.c_d[i] * omega[i] * P * N * dr.p.col(i);
    bt += Omega * omega[i] * K * P * N * dr.p.col(i);
  }
  L.B.topRows<3>() = m.mass * Omega * Omega * Mat3::Identity() - Omega * S * N;
  L.B.middleRows<3>(3) = Bt;
  L.B.row(6) = n.transpose();
  L.b.head<3>() = bf;
  L.b.segment<3>(3) = bt;
  L.b[6] = 0;
  return L;
}

/// Three healthy rotors: [A B] is 7 x 6 and the balances are consistent only where
/// det [A B b] = 0 (a scalar condition on Omega at fixed n and rotor speeds).
double consistency(const HoverModel& m, const HoverDrag& dr, const Vec3& n, double Omega, const Eigen::VectorXd& omega) {
  const LinearForm L = linear_form(m, dr, n, Omega, omega);
  Eigen::Matrix<double, 7, 7> M;
  M << L.A, L.B, L.b;
  // Row scaling (forces by m g, torques by m g arm) keeps the determinant's magnitude O(1).
  M.topRows<3>() /= m.weight();
  M.middleRows<3>(3) /= m.weight() * m.arm;
  return M.partialPivLu().determinant();
}

/// Roots of consistency() in the open interval between lo and hi (same sign, |lo| < |hi|),
/// from sign changes on `samples` points and bisection.
std::vector<double> consistent_drag_rates(const HoverModel& m, const HoverDrag& dr, const Vec3& n,
                                          const Eigen::VectorXd& omega, double lo, double hi, int samples) {
  std::vector<double> roots;
  double a = lo, fa = consistency(m, dr, n, a, omega);
  for (int k = 1; k <= samples; ++k) {
    const double b = lo + (hi - lo) * k / samples;
    const double fb = consistency(m, dr, n, b, omega);
    if (std::isfinite(fa) && std::isfinite(fb) && ((fa < 0) != (fb < 0))) {
      double x0 = a, x1 = b, f0 = fa;
      for (int it = 0; it < 200 && x1 != x0; ++it) {
        const double mid = 0.5 * (x0 + x1);
        if (mid == x0 || mid == x1) break;
        const double fm = consistency(m, dr, n, mid, omega);
        if ((fm < 0) == (f0 < 0)) {
          x0 = mid;
          f0 = fm;
        } else {
          x1 = mid;
        }
      }
      roots.push_back(0.5 * (x0 + x1));
    }
    a = b;
    fa = fb;
  }
  return roots;
}

}  // namespace

namespace {

/// The fixed-point passes from the rotor speeds `omega`. A pass whose balances are not consistent
/// (three rotors: the speeds are not yet those of this (n, Omega)) updates the speeds from the
/// least-squares thrusts.
DragLp lp_with_speeds(const HoverModel& m, const HoverDrag& dr, const Vec3& n_in, double Omega, Eigen::VectorXd omega,
                      int max_iterations, long max_candidates) {
  DragLp out;
  const Vec3 n = n_in.normalized();
  const double omega_scale = std::max(1e-300, omega.cwiseAbs().maxCoeff());
  for (int it = 0; it < std::max(1, max_iterations); ++it) {
    const LinearForm L = linear_form(m, dr, n, Omega, omega);
    // Left null space of B from a full QR: the last 7 - rank columns of Q.
    const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 7, 3>> qr(L.B);
    const int rank = static_cast<int>(qr.rank());
    const Eigen::Matrix<double, 7, 7> Q = qr.householderQ();
    const Eigen::MatrixXd Qn = Q.rightCols(7 - rank);
    const Eigen::MatrixXd E = Qn.transpose() * L.A;
    const Eigen::VectorXd e = Qn.transpose() * L.b;
    const MarginLp lp = max_margin_lp(E, e, m.F_lo, m.F_hi, max_candidates);
    out.iterations = it + 1;
    out.status = lp.status;
    if (lp.status == LpStatus::kTooLarge) return out;
    const Eigen::VectorXd F =
        lp.status == LpStatus::kOk ? lp.F : Eigen::VectorXd(E.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(e));
    if (lp.status == LpStatus::kOk) {
      out.margin = lp.margin;
      out.F = lp.F;
      const Eigen::Matrix<double, 7, 1> rest = L.b - L.A * lp.F;
      out.d = L.B.completeOrthogonalDecomposition().solve(rest);
    }
    const Eigen::VectorXd next = speeds(dr, F);
    const double change = (next - omega).cwiseAbs().maxCoeff();
    omega = next;
    if (lp.status == LpStatus::kOk && change <= 1e-9 * omega_scale) {
      out.converged = true;
      break;
    }
  }
  return out;
}

}  // namespace

DragLp drag_hover_lp(const HoverModel& m, const HoverDrag& dr, const Vec3& n, double Omega, int max_iterations,
                     long max_candidates) {
  // First pass: rotor speeds at the equal share of the weight.
  Eigen::VectorXd omega(m.m());
  for (int i = 0; i < m.m(); ++i) omega[i] = dr.speed(i, m.weight() / m.m());
  return lp_with_speeds(m, dr, n, Omega, omega, max_iterations, max_candidates);
}

// ---------------------------------------------------------------------------------------------
DragHoverNlp::DragHoverNlp(const HoverModel& model, const HoverDrag& drag, double rate_lo, double rate_hi,
                           double max_orbit_radius)
    : model_(model), drag_(drag), R_(max_orbit_radius) {
  if (!(std::isfinite(rate_lo) && std::isfinite(rate_hi) && rate_lo <= rate_hi))
    throw std::invalid_argument("DragHoverNlp: expected finite rate_lo <= rate_hi");
  if (!(std::isfinite(max_orbit_radius) && max_orbit_radius > 0))
    throw std::invalid_argument("DragHoverNlp: expected a finite max_orbit_radius > 0");
  const int h = model.m();
  for (int i = 0; i < h; ++i)
    if (!(model.F_lo[i] >= 0 && model.F_hi[i] > 0))
      throw std::invalid_argument("DragHoverNlp: expected 0 <= F_lo < F_hi for every healthy rotor (F = F_hi u^2)");
  W_ = std::max(1.0, 0.25 * std::max(std::abs(rate_lo), std::abs(rate_hi)));
  T_ = std::max(1e-12, model.F_hi.cwiseAbs().maxCoeff());
  L_ = model.arm;
  const int nv = h + 8, nc = 9 + 2 * h;
  x_lo_.resize(nv);
  x_hi_.resize(nv);
  g_lo_.resize(nc);
  g_hi_.resize(nc);
  for (int i = 0; i < 3; ++i) {
    x_lo_[i] = -1;
    x_hi_[i] = 1;
  }
  x_lo_[3] = rate_lo / W_;
  x_hi_[3] = rate_hi / W_;
  for (int i = 0; i < h; ++i) {
    x_lo_[4 + i] = 0;
    x_hi_[4 + i] = 2;
  }
  const double zmax = 2 * R_ / L_;
  for (int k = 0; k < 3; ++k) {
    x_lo_[4 + h + k] = -zmax;
    x_hi_[4 + h + k] = zmax;
  }
  const double span = (model.F_hi - model.F_lo).maxCoeff();
  x_lo_[nv - 1] = -2 * span / T_;
  x_hi_[nv - 1] = span / T_;
  for (int r = 0; r < 8; ++r) g_lo_[r] = g_hi_[r] = 0;
  g_lo_[8] = -kInfinity;
  g_hi_[8] = 0;
  for (int r = 9; r < nc; ++r) {
    g_lo_[r] = 0;
    g_hi_[r] = kInfinity;
  }
  num_equalities_ = 8;
}

Eigen::VectorXd DragHoverNlp::pack(const Vec3& n, double Omega, const Eigen::VectorXd& F, const Vec3& d,
                                   double s) const {
  const int h = model_.m();
  Eigen::VectorXd x(h + 8);
  x.head<3>() = n;
  x[3] = Omega / W_;
  for (int i = 0; i < h; ++i) x[4 + i] = std::sqrt(std::max(F[i], 0.0) / model_.F_hi[i]);
  x.segment<3>(4 + h) = d / L_;
  x[7 + h] = s / T_;
  return x;
}

void DragHoverNlp::unpack(const Eigen::VectorXd& x, Vec3* n, double* Omega, Eigen::VectorXd* F, Vec3* d,
                          double* s) const {
  const int h = model_.m();
  if (n) *n = x.head<3>();
  if (Omega) *Omega = W_ * x[3];
  if (F) {
    F->resize(h);
    for (int i = 0; i < h; ++i) (*F)[i] = model_.F_hi[i] * x[4 + i] * x[4 + i];
  }
  if (d) *d = L_ * x.segment<3>(4 + h);
  if (s) *s = T_ * x[7 + h];
}

void DragHoverNlp::constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
  const HoverModel& m = model_;
  const int h = m.m();
  Vec3 n, d;
  double Om = 0, s = 0;
  Eigen::VectorXd F;
  unpack(x, &n, &Om, &F, &d, &s);
  // omega_i = omega_max,i u_i with omega_max,i = sqrt(F_hi,i / k_w,i): polynomial in u.
  Eigen::VectorXd omega(h);
  for (int i = 0; i < h; ++i) omega[i] = std::sqrt(m.F_hi[i] * drag_.inv_k_w[i]) * x[4 + i];
  const Vec6 r = residual_with_speeds(m, drag_, n, Om, F, omega, d);
  const double mg = m.weight();
  g.resize(num_constraints());
  g.head<3>() = r.head<3>() / (mg * m.arm);
  g.segment<3>(3) = r.tail<3>() / mg;
  g[6] = n.squaredNorm() - 1;
  g[7] = n.dot(x.segment<3>(4 + h));
  g[8] = x.segment<3>(4 + h).squaredNorm() - (R_ / L_) * (R_ / L_);
  for (int i = 0; i < h; ++i) {
    g[9 + i] = (F[i] - m.F_lo[i]) / T_ - x[7 + h];
    g[9 + h + i] = (m.F_hi[i] - F[i]) / T_ - x[7 + h];
  }
}

void DragHoverNlp::jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const {
  const int nv = num_variables(), nc = num_constraints();
  J.resize(nc, nv);
  constexpr double kStep = 1e-6;
  Eigen::VectorXd xp = x, gp, gm;
  for (int j = 0; j < nv; ++j) {
    xp[j] = x[j] + kStep;
    constraints(xp, gp);
    xp[j] = x[j] - kStep;
    constraints(xp, gm);
    xp[j] = x[j];
    J.col(j) = (gp - gm) / (2 * kStep);
  }
}

void DragHoverNlp::hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& H) const {
  // Second differences of L(x) = lambda . g(x); sigma enters linearly (its rows and columns are 0).
  const int nv = num_variables(), ns = num_state_variables();
  H = Eigen::MatrixXd::Zero(nv, nv);
  constexpr double h = 1e-4;
  Eigen::VectorXd g, xp = x;
  auto L = [&](const Eigen::VectorXd& at) {
    constraints(at, g);
    return lambda.dot(g);
  };
  const double L0 = L(x);
  Eigen::VectorXd Lp(ns), Lm(ns);
  for (int j = 0; j < ns; ++j) {
    xp[j] = x[j] + h;
    Lp[j] = L(xp);
    xp[j] = x[j] - h;
    Lm[j] = L(xp);
    xp[j] = x[j];
    H(j, j) = (Lp[j] - 2 * L0 + Lm[j]) / (h * h);
  }
  for (int j = 0; j < ns; ++j)
    for (int k = 0; k < j; ++k) {
      xp[j] = x[j] + h;
      xp[k] = x[k] + h;
      const double pp = L(xp);
      xp[k] = x[k] - h;
      const double pm = L(xp);
      xp[j] = x[j] - h;
      const double mm = L(xp);
      xp[k] = x[k] + h;
      const double mp = L(xp);
      xp[j] = x[j];
      xp[k] = x[k];
      H(j, k) = H(k, j) = (pp - pm - mp + mm) / (4 * h * h);
    }
}

// ---------------------------------------------------------------------------------------------
namespace {

constexpr long kScanCandidates = 5000;

struct DragPoint {
  bool ok = false;
  Vec3 n = Vec3::UnitZ();
  double Omega = 0;
  Eigen::VectorXd F;
  Vec3 d = Vec3::Zero();
  double margin = -1e300;
};

struct DragSeed {
  Vec3 n;
  double Omega;
  Eigen::VectorXd F;
  Vec3 d;
  double score;
};

/// Newton polish of the equalities (min-norm steps on the FD Jacobian), then the re-check:
/// balances to 1e-9 (scaled), |Omega| <= cap, |d| <= R_max, d . n = 0.
DragPoint recheck(const HoverModel& m, const HoverDrag& dr, const DragHoverNlp& nlp, const NlpRun& run, double cap,
                  double R_max) {
  DragPoint p;
  if (!run.converged) return p;
  Eigen::VectorXd x = run.x;
  const int ne = nlp.num_equalities(), ns = nlp.num_state_variables();
  Eigen::VectorXd g;
  Eigen::MatrixXd J;
  for (int it = 0; it < 8; ++it) {
    nlp.constraints(x, g);
    if (g.head(ne).cwiseAbs().maxCoeff() < 1e-14) break;
    nlp.jacobian(x, J);
    const Eigen::MatrixXd Je = J.block(0, 0, ne, ns);
    x.head(ns) -= Je.completeOrthogonalDecomposition().solve(g.head(ne));
  }
  nlp.constraints(x, g);
  const double eq = g.head(ne).cwiseAbs().maxCoeff();
  // The polish is unconstrained: a point that left its NLP's rate interval (its sense of rotation)
  // belongs to the other problem and is not this one's result.
  if (x[3] < nlp.x_lo()[3] - 1e-12 || x[3] > nlp.x_hi()[3] + 1e-12) return p;
  nlp.unpack(x, &p.n, &p.Omega, &p.F, &p.d, nullptr);
  if (!(eq <= 1e-9) || !p.F.allFinite() || !p.d.allFinite()) return p;
  // Independent re-check of the balances with the rotor speeds from the thrusts.
  const Vec6 r = drag_hover_residual(m, dr, p.n, p.Omega, p.F, p.d);
  if (!(r.head<3>().cwiseAbs().maxCoeff() <= 1e-8 * m.weight() * m.arm &&
        r.tail<3>().cwiseAbs().maxCoeff() <= 1e-8 * m.weight()))
    return p;
  if (std::abs(p.Omega) > cap * (1 + 1e-9)) return p;
  if (p.d.norm() > R_max * (1 + 1e-6)) return p;
  p.margin = saturation_margin(m, p.F);
  p.ok = true;
  return p;
}

}  // namespace

SpinningHover solve_spinning_with_drag(const HoverModel& m, const HoverDrag& dr, const HoverAfterFailureOptions& o) {
  SpinningHover out;
  out.rotor_drag = true;
  out.ipopt.solver = "ipopt";
  out.nlopt.solver = "nlopt-slsqp";
  if (dr.reversible) {
    out.reason = "rotor drag with reversible rotors (command_min < 0) is not modelled in the spinning-hover search";
    return out;
  }
  const double cap = o.max_rate, T = m.F_hi.cwiseAbs().maxCoeff();
  std::vector<DragSeed> pos, neg;
  auto add_seed = [&](const Vec3& n, double Om, const DragLp& lp) {
    if (lp.status != LpStatus::kOk) return;
    // Seeds beyond the radius cap are kept with a penalised score (the NLP may pull them in).
    const double over = std::max(0.0, lp.d.norm() - o.max_orbit_radius);
    (Om > 0 ? pos : neg).push_back({n, Om, lp.F, lp.d, lp.margin - T * over / o.max_orbit_radius});
  };
  const bool three = m.m() == 3;
  Eigen::VectorXd omega0(m.m());
  for (int i = 0; i < m.m(); ++i) omega0[i] = dr.speed(i, m.weight() / m.m());
  for (const Vec3& n : detail::scan_directions(o)) {
    if (!three) {
      for (int j = 1; j <= o.scan_rates; ++j)
        for (int sense : {+1, -1}) {
          const double Om = sense * cap * j / o.scan_rates;
          add_seed(n, Om, drag_hover_lp(m, dr, n, Om, 6, kScanCandidates));
        }
      continue;
    }
    // Three healthy rotors: the yaw rates where the balances are consistent, refined with the
    // rotor speeds (root at fixed speeds, LP, speeds from its thrusts, root again nearby).
    for (int sense : {+1, -1}) {
      const double lo = sense * 1e-3 * cap, hi = sense * cap;
      for (double Om : consistent_drag_rates(m, dr, n, omega0, lo, hi, 8 * o.scan_rates)) {
        Eigen::VectorXd omega = omega0;
        DragLp lp;
        for (int it = 0; it < 8; ++it) {
          lp = lp_with_speeds(m, dr, n, Om, omega, 1, kScanCandidates);
          if (lp.status != LpStatus::kOk) break;
          const Eigen::VectorXd next = speeds(dr, lp.F);
          const bool settled = (next - omega).cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, omega.maxCoeff());
          omega = next;
          if (settled) break;
          const std::vector<double> near =
              consistent_drag_rates(m, dr, n, omega, Om * 0.8, Om * 1.25, 16);
          if (near.empty()) break;
          double best = near.front();
          for (double r : near)
            if (std::abs(r - Om) < std::abs(best - Om)) best = r;
          Om = best;
        }
        add_seed(n, Om, lp);
      }
    }
  }
  const NlpSettings settings{o.solver_tolerance, o.max_iterations};
  const DragHoverNlp nlp_ccw(m, dr, 0.0, cap, o.max_orbit_radius), nlp_cw(m, dr, -cap, 0.0, o.max_orbit_radius);
  DragPoint best_i, best_n, best_sense[2];
  auto run = [&](int solver, int sense, const Vec3& n, double Om, const Eigen::VectorXd& F, const Vec3& d) {
    const DragHoverNlp& nlp = sense > 0 ? nlp_ccw : nlp_cw;
    const Eigen::VectorXd x0 = nlp.pack(n, Om, F, d, saturation_margin(m, F));
    const NlpRun r = solver == 0 ? solve_with_ipopt(nlp, x0, settings) : solve_with_nlopt(nlp, x0, settings);
    SolverSummary& sum = solver == 0 ? out.ipopt : out.nlopt;
    DragPoint& best = solver == 0 ? best_i : best_n;
    ++sum.starts;
    sum.iterations += r.iterations;
    sum.time_ms += r.time_ms;
    const DragPoint p = recheck(m, dr, nlp, r, cap, o.max_orbit_radius);
    if (p.ok) ++sum.converged;
    if (p.ok && p.margin > best.margin) {
      best = p;
      sum.message = r.message;
    }
    if (sum.message.empty()) sum.message = r.message;
    // Filed under the sense of the point's own yaw rate (a solve may end at Omega = 0).
    if (p.ok && std::abs(p.Omega) > 0) {
      DragPoint& bs = best_sense[p.Omega > 0 ? 0 : 1];
      if (p.margin > bs.margin) bs = p;
    }
  };
  for (int sense : {+1, -1}) {
    const std::vector<DragSeed> seeds = detail::pick_diverse(sense > 0 ? pos : neg, o.starts, cap);
    for (size_t k = 0; k < seeds.size(); ++k) {
      if (static_cast<int>(k) < o.ipopt_starts) run(0, sense, seeds[k].n, seeds[k].Omega, seeds[k].F, seeds[k].d);
      run(1, sense, seeds[k].n, seeds[k].Omega, seeds[k].F, seeds[k].d);
    }
  }
  if (best_i.ok) out.ipopt.margin_from_seeds = best_i.margin;
  if (best_n.ok) out.nlopt.margin_from_seeds = best_n.margin;
  const double xtol = 0.1 * o.agreement_tolerance;
  auto sense_of = [](const DragPoint& p) { return p.Omega >= 0 ? +1 : -1; };
  if (best_n.ok && (!best_i.ok || best_n.margin > best_i.margin + xtol))
    run(0, sense_of(best_n), best_n.n, best_n.Omega, best_n.F, best_n.d);
  if (best_i.ok && (!best_n.ok || best_i.margin > best_n.margin + xtol))
    run(1, sense_of(best_i), best_i.n, best_i.Omega, best_i.F, best_i.d);
  if (best_i.ok) out.ipopt.margin = best_i.margin;
  if (best_n.ok) out.nlopt.margin = best_n.margin;
  if (best_sense[0].ok) out.margin_ccw = best_sense[0].margin;
  if (best_sense[1].ok) out.margin_cw = best_sense[1].margin;
  if (best_i.ok && best_n.ok) {
    out.disagreement = std::abs(best_i.margin - best_n.margin);
    out.solvers_agree = out.disagreement <= o.agreement_tolerance;
  }
  const DragPoint* best =
      best_i.ok && (!best_n.ok || best_i.margin >= best_n.margin) ? &best_i : (best_n.ok ? &best_n : nullptr);
  if (!best) {
    out.reason = "no solver converged to a spinning hover with rotor drag (" + out.ipopt.message + "; " +
                 out.nlopt.message + ")";
    return out;
  }
  const DragPoint& p = *best;
  out.up = p.n.normalized();
  out.yaw_rate = p.Omega;
  out.body_rate = p.Omega * out.up;
  out.tilt = std::acos(std::clamp(out.up.z(), -1.0, 1.0));
  out.thrusts = Eigen::VectorXd::Zero(m.num_rotors);
  out.rotor_speeds = Eigen::VectorXd::Zero(m.num_rotors);
  for (int i = 0; i < m.m(); ++i) {
    out.thrusts[m.healthy[static_cast<size_t>(i)]] = p.F[i];
    out.rotor_speeds[m.healthy[static_cast<size_t>(i)]] = dr.speed(i, p.F[i]);
  }
  out.orbit_offset = p.d;
  out.orbit_radius = p.d.norm();
  out.orbit_speed = std::abs(p.Omega) * out.orbit_radius;
  out.sense = std::abs(p.Omega) <= 1e-9 * cap ? 0 : (p.Omega > 0 ? +1 : -1);
  out.rate_at_cap = std::abs(p.Omega) >= cap * (1 - 1e-6);
  out.radius_at_cap = out.orbit_radius >= o.max_orbit_radius * (1 - 1e-6);
  const double tol = 1e-9 * T;
  std::string caps;
  if (out.rate_at_cap) caps += "; the yaw rate sits on the cap max_rate = " + num(cap) + " rad/s";
  if (out.radius_at_cap) caps += "; the orbit radius sits on the cap max_orbit_radius = " + num(o.max_orbit_radius) + " m";
  if (p.margin < -tol) {
    out.thrusts.resize(0);
    out.rotor_speeds.resize(0);
    out.reason = "no spinning hover with rotor drag, |Omega| <= " + num(cap) + " rad/s and orbit radius <= " +
                 num(o.max_orbit_radius) + " m keeps every rotor within its limits: the best found has margin " +
                 num(p.margin) + " N, " + detail::binding_rotor(m, p.F) + caps;
    return out;
  }
  out.exists = true;
  out.margin = std::abs(p.margin) <= tol ? 0.0 : p.margin;
  if (out.sense == 0) out.reason = "the best member of the family does not spin: it is the still hover";
  if (!caps.empty()) out.reason += (out.reason.empty() ? caps.substr(2) : caps);
  if (!out.solvers_agree)
    out.reason += std::string(out.reason.empty() ? "" : "; ") +
                  (best_i.ok && best_n.ok ? "solvers disagree by " + num(out.disagreement) + " N; the better is reported"
                                          : "only one solver converged");
  return out;
}

}  // namespace ftmr::equilibrium
