// Hover NLPs with exact derivatives (hover_nlp.hpp). Hand derivation, checked against finite
// differences in tests/equilibrium/hover_nlp_test.cpp:
//   G(n) = n x (I n);  dG = dn x In + n x I dn  =>  J_G = -[I n]_x + [n]_x I;
//   e_k . d2G[a, b] = e_k . (a x I b + b x I a)  =>  H_k = -[e_k]_x I + I [e_k]_x  (symmetric).
//   (E1)_k = (A_tau F)_k - Omega^2 G_k - k_r Omega n_z delta_k2:
//     d/dn = -Omega^2 J_G[k,:] - k_r Omega delta_k2 e_z^T,  d/dOmega = -2 Omega G_k - k_r n_z delta_k2,
//     d2/dn2 = -Omega^2 H_k,  d2/dn dOmega = -2 Omega J_G[k,:]^T - k_r delta_k2 e_z,  d2/dOmega2 = -2 G_k.
//   (E2) = n . A_f F - m g:  d/dn = A_f F, d/dF = A_f^T n, d2/dn dF = A_f.
//   (E3) = n . n - 1:  d/dn = 2 n, d2/dn2 = 2 I_3.
//   (E4) = F^T P F - (m g)^2 - R^2 (k_t^2 Omega^2 + m^2 Omega^4), P = A_f^T A_f:
//     d/dF = 2 P F, d/dOmega = -R^2 (2 k_t^2 Omega + 4 m^2 Omega^3), d2/dF2 = 2 P,
//     d2/dOmega2 = -R^2 (2 k_t^2 + 12 m^2 Omega^2).
// In scaled variables (Omega = W w, F = T y, s = T sigma) each derivative picks up the factors of
// its variables, each row its row scale.
#include "ftmr/equilibrium/hover_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ftmr::equilibrium {
namespace {

Mat3 cross_matrix(const Vec3& v) {
  Mat3 K;
  K << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return K;
}

double scale_of_thrust(const HoverModel& m) { return std::max(1e-12, m.F_hi.cwiseAbs().maxCoeff()); }

/// Bounds of the margin rows and of (y, sigma), shared by both NLPs. First margin row index r0,
/// first y index c0.
void margin_bounds(const HoverModel& m, double T, int r0, int c0, Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi,
                   Eigen::VectorXd& g_lo, Eigen::VectorXd& g_hi) {
  const int h = m.m();
  const double span = (m.F_hi - m.F_lo).maxCoeff();
  for (int i = 0; i < h; ++i) {
    x_lo[c0 + i] = (m.F_lo[i] - span) / T;
    x_hi[c0 + i] = (m.F_hi[i] + span) / T;
    g_lo[r0 + i] = 0;
    g_hi[r0 + i] = HoverNlp::kInfinity;
    g_lo[r0 + h + i] = 0;
    g_hi[r0 + h + i] = HoverNlp::kInfinity;
  }
  x_lo[c0 + h] = -2 * span / T;
  x_hi[c0 + h] = span / T;
}

void margin_rows(const HoverModel& m, double T, int r0, const Eigen::VectorXd& y, double sigma, Eigen::VectorXd& g) {
  const int h = m.m();
  for (int i = 0; i < h; ++i) {
    g[r0 + i] = y[i] - m.F_lo[i] / T - sigma;
    g[r0 + h + i] = m.F_hi[i] / T - y[i] - sigma;
  }
}

void margin_jacobian(int h, int r0, int c0, Eigen::MatrixXd& J) {
  for (int i = 0; i < h; ++i) {
    J(r0 + i, c0 + i) = 1;
    J(r0 + i, c0 + h) = -1;
    J(r0 + h + i, c0 + i) = -1;
    J(r0 + h + i, c0 + h) = -1;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
RelaxedHoverNlp::RelaxedHoverNlp(const HoverModel& model, double rate_lo, double rate_hi, double max_orbit_radius)
    : model_(model), R_(max_orbit_radius) {
  if (!(std::isfinite(rate_lo) && std::isfinite(rate_hi) && rate_lo <= rate_hi))
    throw std::invalid_argument("RelaxedHoverNlp: expected finite rate_lo <= rate_hi");
  if (!(std::isfinite(max_orbit_radius) && max_orbit_radius > 0))
    throw std::invalid_argument("RelaxedHoverNlp: expected a finite max_orbit_radius > 0");
  const int h = model.m();
  W_ = std::max(1.0, 0.25 * std::max(std::abs(rate_lo), std::abs(rate_hi)));
  T_ = scale_of_thrust(model);
  const double mg = model.weight();
  r1_ = 1.0 / (mg * model.arm);
  r2_ = 1.0 / mg;
  r4_ = 1.0 / (mg * mg);
  P_ = model.A_f.transpose() * model.A_f;
  const int nv = h + 5, nc = 6 + 2 * h;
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
  for (int r = 0; r < 5; ++r) g_lo_[r] = g_hi_[r] = 0;
  g_lo_[5] = -kInfinity;
  g_hi_[5] = 0;
  margin_bounds(model, T_, 6, 4, x_lo_, x_hi_, g_lo_, g_hi_);
  num_equalities_ = 5;
}

Eigen::VectorXd RelaxedHoverNlp::pack(const Vec3& n, double Omega, const Eigen::VectorXd& F, double s) const {
  const int h = model_.m();
  Eigen::VectorXd x(h + 5);
  x.head<3>() = n;
  x[3] = Omega / W_;
  x.segment(4, h) = F / T_;
  x[4 + h] = s / T_;
  return x;
}

void RelaxedHoverNlp::unpack(const Eigen::VectorXd& x, Vec3* n, double* Omega, Eigen::VectorXd* F, double* s) const {
  const int h = model_.m();
  if (n) *n = x.head<3>();
  if (Omega) *Omega = W_ * x[3];
  if (F) *F = T_ * x.segment(4, h);
  if (s) *s = T_ * x[4 + h];
}

void RelaxedHoverNlp::constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
  const HoverModel& m = model_;
  const int h = m.m();
  const Vec3 n = x.head<3>();
  const double Om = W_ * x[3];
  const Eigen::VectorXd y = x.segment(4, h);
  const Eigen::VectorXd F = T_ * y;
  const double mg = m.weight();
  g.resize(num_constraints());
  Vec3 e1 = m.A_tau * F - Om * Om * n.cross(m.inertia * n);
  e1.z() -= m.k_r * Om * n.z();
  g.head<3>() = r1_ * e1;
  const Vec3 f = m.A_f * F;
  g[3] = r2_ * (n.dot(f) - mg);
  g[4] = n.squaredNorm() - 1;
  g[5] = r4_ * (f.squaredNorm() - mg * mg - R_ * R_ * (m.k_t * m.k_t * Om * Om + m.mass * m.mass * Om * Om * Om * Om));
  margin_rows(m, T_, 6, y, x[4 + h], g);
}

void RelaxedHoverNlp::jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const {
  const HoverModel& m = model_;
  const int h = m.m();
  const Vec3 n = x.head<3>();
  const double Om = W_ * x[3];
  const Eigen::VectorXd y = x.segment(4, h);
  const Eigen::VectorXd F = T_ * y;
  J.setZero(num_constraints(), num_variables());
  const Vec3 In = m.inertia * n;
  const Vec3 G = n.cross(In);
  const Mat3 JG = -cross_matrix(In) + cross_matrix(n) * m.inertia;
  // E1
  Mat3 dn = -Om * Om * JG;
  dn(2, 2) -= m.k_r * Om;
  J.block<3, 3>(0, 0) = r1_ * dn;
  Vec3 dOm = -2 * Om * G;
  dOm.z() -= m.k_r * n.z();
  J.block<3, 1>(0, 3) = r1_ * W_ * dOm;
  J.block(0, 4, 3, h) = r1_ * T_ * m.A_tau;
  // E2
  const Vec3 f = m.A_f * F;
  J.block<1, 3>(3, 0) = r2_ * f.transpose();
  J.block(3, 4, 1, h) = r2_ * T_ * (n.transpose() * m.A_f);
  // E3
  J.block<1, 3>(4, 0) = 2 * n.transpose();
  // E4
  J.block(5, 4, 1, h) = r4_ * T_ * 2 * (P_ * F).transpose();
  J(5, 3) = -r4_ * R_ * R_ * W_ * (2 * m.k_t * m.k_t * Om + 4 * m.mass * m.mass * Om * Om * Om);
  margin_jacobian(h, 6, 4, J);
}

void RelaxedHoverNlp::hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda, Eigen::MatrixXd& H) const {
  const HoverModel& m = model_;
  const int h = m.m();
  const Vec3 n = x.head<3>();
  const double Om = W_ * x[3];
  H.setZero(num_variables(), num_variables());
  const Vec3 In = m.inertia * n;
  const Vec3 G = n.cross(In);
  const Mat3 JG = -cross_matrix(In) + cross_matrix(n) * m.inertia;
  // E1, multipliers lambda[0..2]
  Mat3 Hnn = Mat3::Zero();
  Vec3 Hnw = Vec3::Zero();
  double Hww = 0;
  for (int k = 0; k < 3; ++k) {
    const double l = r1_ * lambda[k];
    if (l == 0) continue;
    const Mat3 Ek = cross_matrix(Vec3::Unit(k));
    const Mat3 Hk = -Ek * m.inertia + m.inertia * Ek;
    Hnn += l * (-Om * Om) * Hk;
    Hnw += l * W_ * (-2 * Om) * JG.row(k).transpose();
    Hww += l * W_ * W_ * (-2 * G[k]);
  }
  Hnw.z() += r1_ * lambda[2] * W_ * (-m.k_r);
  // E2: d2/dn dF = A_f
  const Eigen::MatrixXd Hny = r2_ * lambda[3] * T_ * m.A_f;
  // E3
  Hnn += 2 * lambda[4] * Mat3::Identity();
  // E4
  const Eigen::MatrixXd Hyy = r4_ * lambda[5] * T_ * T_ * 2 * P_;
  Hww += -r4_ * lambda[5] * R_ * R_ * W_ * W_ * (2 * m.k_t * m.k_t + 12 * m.mass * m.mass * Om * Om);
  H.block<3, 3>(0, 0) = Hnn;
  H.block<3, 1>(0, 3) = Hnw;
  H.block<1, 3>(3, 0) = Hnw.transpose();
  H(3, 3) = Hww;
  H.block(0, 4, 3, h) = Hny;
  H.block(4, 0, h, 3) = Hny.transpose();
  H.block(4, 4, h, h) = Hyy;
}

// ---------------------------------------------------------------------------------------------
StillHoverNlp::StillHoverNlp(const HoverModel& model) : model_(model) {
  const int h = model.m();
  T_ = scale_of_thrust(model);
  const double mg = model.weight();
  r1_ = 1.0 / (mg * model.arm);
  r4_ = 1.0 / (mg * mg);
  P_ = model.A_f.transpose() * model.A_f;
  const int nv = h + 1, nc = 4 + 2 * h;
  x_lo_.resize(nv);
  x_hi_.resize(nv);
  g_lo_.resize(nc);
  g_hi_.resize(nc);
  for (int r = 0; r < 4; ++r) g_lo_[r] = g_hi_[r] = 0;
  margin_bounds(model, T_, 4, 0, x_lo_, x_hi_, g_lo_, g_hi_);
  num_equalities_ = 4;
}

Eigen::VectorXd StillHoverNlp::pack(const Eigen::VectorXd& F, double s) const {
  const int h = model_.m();
  Eigen::VectorXd x(h + 1);
  x.head(h) = F / T_;
  x[h] = s / T_;
  return x;
}

void StillHoverNlp::unpack(const Eigen::VectorXd& x, Eigen::VectorXd* F, double* s) const {
  const int h = model_.m();
  if (F) *F = T_ * x.head(h);
  if (s) *s = T_ * x[h];
}

void StillHoverNlp::constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
  const HoverModel& m = model_;
  const int h = m.m();
  const Eigen::VectorXd y = x.head(h);
  const Eigen::VectorXd F = T_ * y;
  const double mg = m.weight();
  g.resize(num_constraints());
  g.head<3>() = r1_ * (m.A_tau * F);
  g[3] = r4_ * ((m.A_f * F).squaredNorm() - mg * mg);
  margin_rows(m, T_, 4, y, x[h], g);
}

void StillHoverNlp::jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& J) const {
  const HoverModel& m = model_;
  const int h = m.m();
  const Eigen::VectorXd F = T_ * x.head(h);
  J.setZero(num_constraints(), num_variables());
  J.block(0, 0, 3, h) = r1_ * T_ * m.A_tau;
  J.block(3, 0, 1, h) = r4_ * T_ * 2 * (P_ * F).transpose();
  margin_jacobian(h, 4, 0, J);
}

void StillHoverNlp::hessian(const Eigen::VectorXd&, const Eigen::VectorXd& lambda, Eigen::MatrixXd& H) const {
  const int h = model_.m();
  H.setZero(num_variables(), num_variables());
  H.block(0, 0, h, h) = r4_ * lambda[3] * T_ * T_ * 2 * P_;
}

}  // namespace ftmr::equilibrium
