// Recoverability after the loss of rotor R4 (equilibrium/recovery.hpp): trapezoidal direct
// transcription of the reduced 7-state model, solved by Ipopt through SparseNlp (the Ipopt
// headers stay in hover_nlp_ipopt.cpp). Variables are scaled: body rates by W = 2 |b| F_max / k_r
// (the yaw rate the two neighbour rotors at F_max sustain), thrusts by F_max; z, v_z in m, m/s;
// angles in rad. Each node's dynamics Jacobian comes from forward-mode automatic differentiation
// (Eigen AutoDiff), the Hessian of the Lagrangian (block diagonal, one 10 x 10 block per node)
// from central differences of that exact Jacobian.
#include "ftmr/equilibrium/recovery.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ftmr/equilibrium/hover_nlp.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"

namespace ftmr::equilibrium {
namespace {

constexpr int kNy = 7, kNu = 3, kNz = kNy + kNu;
using Vec7 = Eigen::Matrix<double, kNy, 1>;
using Vec10 = Eigen::Matrix<double, kNz, 1>;
using Mat7x10 = Eigen::Matrix<double, kNy, kNz>;
using Ad = Eigen::AutoDiffScalar<Vec10>;

/// y' = f(y, F) of the header, any scalar type.
template <class T>
Eigen::Matrix<T, 7, 1> dynamics(const QuadFaultModel& q, const Eigen::Matrix<T, 7, 1>& y, const T& F1, const T& F2,
                                const T& F3) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T &vz = y(1), &phi = y(2), &th = y(3), &p = y(4), &qq = y(5), &r = y(6);
  const T uf = F1 + F2 + F3, up = q.l * F2, uq = q.l * (F3 - F1), ur = q.b * (F1 - F2 + F3);
  Eigen::Matrix<T, 7, 1> d;
  d(0) = vz;
  d(1) = uf * cos(phi) * cos(th) / q.m - q.g - q.kt * vz / q.m;
  d(2) = p + (qq * sin(phi) + r * cos(phi)) * tan(th);
  d(3) = qq * cos(phi) - r * sin(phi);
  d(4) = (up - (q.Iz - q.Iy) * qq * r) / q.Ix;
  d(5) = (uq - (q.Ix - q.Iz) * p * r) / q.Iy;
  d(6) = (ur - q.kr * r - (q.Iy - q.Ix) * p * qq) / q.Iz;
  return d;
}

/// The transcription. Node k: variables 10 k + [0, 7) = scaled y_k, 10 k + [7, 10) = F_k / F_max;
/// the last variable is the floor s (m). Rows: 7 N defects, 7 terminal (fixed point), N + 1
/// floor rows z_k - s >= 0.
class RecoveryNlp final : public SparseNlp {
 public:
  RecoveryNlp(const QuadFaultModel& q, const RecoveryOptions& o, double T)
      : q_(q), N_(o.intervals), h_(T / o.intervals) {
    W_ = 2 * std::abs(q.b) * q.Fmax / q.kr;
    D_ << 1, 1, 1, 1, W_, W_, W_;
    const int n = kNz * (N_ + 1) + 1;
    const int m = kNy * N_ + kNy + N_ + 1;
    const double inf = HoverNlp::kInfinity;
    x_lo_ = Eigen::VectorXd::Constant(n, -inf);
    x_hi_ = Eigen::VectorXd::Constant(n, inf);
    for (int k = 0; k <= N_; ++k) {
      const int b = kNz * k;
      for (int a : {2, 3}) {
        x_lo_[b + a] = -o.max_tilt;
        x_hi_[b + a] = o.max_tilt;
      }
      for (int a = 7; a < kNz; ++a) {
        x_lo_[b + a] = 0;
        x_hi_[b + a] = 1;
      }
    }
    // Start: at rest, z0, phi0, theta0 (fixed by equal bounds).
    const double y0[kNy] = {o.z0, 0, o.phi0, o.theta0, 0, 0, 0};
    for (int a = 0; a < kNy; ++a) x_lo_[a] = x_hi_[a] = y0[a];
    g_lo_ = Eigen::VectorXd::Zero(m);
    g_hi_ = Eigen::VectorXd::Zero(m);
    for (int k = 0; k <= N_; ++k) g_hi_[kNy * N_ + kNy + k] = inf;
    // Jacobian pattern.
    for (int k = 0; k < N_; ++k)
      for (int i = 0; i < kNy; ++i)
        for (int c = 0; c < 2 * kNz; ++c) add_j(kNy * k + i, kNz * k + c);
    for (int i = 0; i < kNy; ++i)
      for (int c = 0; c < kNz; ++c) add_j(kNy * N_ + i, kNz * N_ + c);
    for (int k = 0; k <= N_; ++k) {
      add_j(kNy * N_ + kNy + k, kNz * k);
      add_j(kNy * N_ + kNy + k, n - 1);
    }
    // Hessian pattern: lower triangle of each node's block.
    for (int k = 0; k <= N_; ++k)
      for (int r = 0; r < kNz; ++r)
        for (int c = 0; c <= r; ++c) {
          hr_.push_back(kNz * k + r);
          hc_.push_back(kNz * k + c);
        }
  }

  int intervals() const { return N_; }
  double step() const { return h_; }
  double rate_scale() const { return W_; }

  /// Physical y and F of node k.
  Vec7 y_of(const Eigen::VectorXd& x, int k) const {
    return D_.cwiseProduct(x.segment<kNy>(kNz * k));
  }
  Eigen::Vector3d F_of(const Eigen::VectorXd& x, int k) const { return q_.Fmax * x.segment<kNu>(kNz * k + kNy); }
  void set_node(Eigen::VectorXd& x, int k, const Vec7& y, const Eigen::Vector3d& F) const {
    x.segment<kNy>(kNz * k) = y.cwiseQuotient(D_);
    x.segment<kNu>(kNz * k + kNy) = F / q_.Fmax;
  }

  double objective(const Eigen::VectorXd& x) const override { return -x[x.size() - 1]; }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    g = Eigen::VectorXd::Zero(x.size());
    g[x.size() - 1] = -1;
  }

  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& g) const override {
    g.resize(num_constraints());
    Vec7 f_prev = fs(x.segment<kNz>(0));
    for (int k = 0; k < N_; ++k) {
      const Vec7 f_next = fs(x.segment<kNz>(kNz * (k + 1)));
      g.segment<kNy>(kNy * k) =
          x.segment<kNy>(kNz * (k + 1)) - x.segment<kNy>(kNz * k) - 0.5 * h_ * (f_prev + f_next);
      f_prev = f_next;
    }
    g.segment<kNy>(kNy * N_) = f_prev;
    for (int k = 0; k <= N_; ++k) g[kNy * N_ + kNy + k] = x[kNz * k] - x[x.size() - 1];
  }

  void jacobian(const Eigen::VectorXd& x, Eigen::VectorXd& v) const override {
    v.resize(static_cast<Eigen::Index>(jr_.size()));
    Eigen::Index at = 0;
    Mat7x10 J_prev = js(x.segment<kNz>(0));
    for (int k = 0; k < N_; ++k) {
      const Mat7x10 J_next = js(x.segment<kNz>(kNz * (k + 1)));
      for (int i = 0; i < kNy; ++i) {
        for (int c = 0; c < kNz; ++c) v[at++] = (c == i ? -1.0 : 0.0) - 0.5 * h_ * J_prev(i, c);
        for (int c = 0; c < kNz; ++c) v[at++] = (c == i ? 1.0 : 0.0) - 0.5 * h_ * J_next(i, c);
      }
      J_prev = J_next;
    }
    for (int i = 0; i < kNy; ++i)
      for (int c = 0; c < kNz; ++c) v[at++] = J_prev(i, c);
    for (int k = 0; k <= N_; ++k) {
      v[at++] = 1;
      v[at++] = -1;
    }
  }

  void hessian(const Eigen::VectorXd& x, double, const Eigen::VectorXd& lambda, Eigen::VectorXd& v) const override {
    v.resize(static_cast<Eigen::Index>(hr_.size()));
    Eigen::Index at = 0;
    for (int k = 0; k <= N_; ++k) {
      // Weight of node k's f in the Lagrangian: -h/2 from the defects k - 1 and k, 1 from the terminal rows.
      Vec7 w = Vec7::Zero();
      if (k > 0) w -= 0.5 * h_ * lambda.segment<kNy>(kNy * (k - 1));
      if (k < N_) w -= 0.5 * h_ * lambda.segment<kNy>(kNy * k);
      if (k == N_) w += lambda.segment<kNy>(kNy * N_);
      const Vec10 z = x.segment<kNz>(kNz * k);
      Eigen::Matrix<double, kNz, kNz> H;
      for (int j = 0; j < kNz; ++j) {
        const double d = 1e-5 * std::max(1.0, std::abs(z[j]));
        Vec10 zp = z, zm = z;
        zp[j] += d;
        zm[j] -= d;
        H.col(j) = (js(zp).transpose() * w - js(zm).transpose() * w) / (2 * d);
      }
      for (int r = 0; r < kNz; ++r)
        for (int c = 0; c <= r; ++c) v[at++] = 0.5 * (H(r, c) + H(c, r));
    }
  }

 private:
  void add_j(int r, int c) {
    jr_.push_back(r);
    jc_.push_back(c);
  }
  /// Scaled dynamics D^-1 f(D ys, F_max us) of one node z = [ys, us].
  Vec7 fs(const Vec10& z) const {
    const Vec7 y = D_.cwiseProduct(z.head<kNy>());
    const Vec7 d = dynamics<double>(q_, y, q_.Fmax * z[7], q_.Fmax * z[8], q_.Fmax * z[9]);
    return d.cwiseQuotient(D_);
  }
  /// d fs / dz (exact, forward-mode AD).
  Mat7x10 js(const Vec10& z) const {
    Eigen::Matrix<Ad, kNz, 1> za;
    for (int j = 0; j < kNz; ++j) za[j] = Ad(z[j], kNz, j);
    Eigen::Matrix<Ad, kNy, 1> y;
    for (int j = 0; j < kNy; ++j) y[j] = za[j] * D_[j];
    const Eigen::Matrix<Ad, kNy, 1> d =
        dynamics<Ad>(q_, y, za[7] * q_.Fmax, za[8] * q_.Fmax, za[9] * q_.Fmax);
    Mat7x10 J;
    for (int i = 0; i < kNy; ++i) J.row(i) = d[i].derivatives().transpose() / D_[i];
    return J;
  }

  const QuadFaultModel& q_;
  int N_;
  double h_, W_ = 1;
  Vec7 D_;
};

RecoveryReport invalid(const std::string& why) {
  RecoveryReport r;
  r.status = RecoveryStatus::kInvalidInput;
  r.message = why;
  return r;
}

}  // namespace

const char* to_string(RecoveryStatus s) noexcept {
  switch (s) {
    case RecoveryStatus::kRecoverable: return "recoverable";
    case RecoveryStatus::kNotRecoverable: return "not_recoverable";
    case RecoveryStatus::kSolverFailed: return "solver_failed";
    case RecoveryStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

bool IsValid(const RecoveryOptions& o, std::string* why) {
  auto bad = [&](const char* field, const char* cond) {
    if (why) *why = std::string("RecoveryOptions.") + field + ": expected " + cond;
    return false;
  };
  if (!(o.max_tilt > 0 && o.max_tilt < 1.5707963267948966)) return bad("max_tilt", "in (0, pi/2) rad");
  if (!(std::abs(o.phi0) < o.max_tilt)) return bad("phi0", "finite, |phi0| < max_tilt (rad)");
  if (!(std::abs(o.theta0) < o.max_tilt)) return bad("theta0", "finite, |theta0| < max_tilt (rad)");
  if (!std::isfinite(o.z0)) return bad("z0", "finite (m)");
  if (!(o.horizon == 0 || (std::isfinite(o.horizon) && o.horizon > 0)))
    return bad("horizon", "0 (derived) or finite > 0 (s)");
  if (!(o.intervals >= 20 && o.intervals <= 5000)) return bad("intervals", "in [20, 5000]");
  if (!(o.tolerance > 0 && o.tolerance <= 1e-3)) return bad("tolerance", "in (0, 1e-3]");
  if (!(o.max_iterations >= 1)) return bad("max_iterations", ">= 1");
  return true;
}

Eigen::Matrix<double, 7, 1> recovery_dynamics(const QuadFaultModel& q, const Eigen::Matrix<double, 7, 1>& y,
                                              const Eigen::Vector3d& F) noexcept {
  return dynamics<double>(q, y, F[0], F[1], F[2]);
}

RecoveryReport analyse_recovery(const QuadFaultModel& q, const RecoveryOptions& o) {
  std::string why;
  if (!IsValid(o, &why)) return invalid(why);
  if (!(q.m > 0 && q.g > 0 && q.l > 0 && q.Ix > 0 && q.Iy > 0 && q.Iz > 0 && q.kr > 0 && q.kt >= 0 &&
        q.Fmax > 0 && q.b != 0 && std::isfinite(q.b)))
    return invalid("model: expected m, g, l, I, k_r, F_max > 0, k_t >= 0, b != 0 (quad_fault_model)");
  const double T = o.horizon > 0 ? o.horizon : 3 * q.Iz / q.kr + 1.0;
  RecoveryNlp nlp(q, o, T);
  const int N = nlp.intervals();

  // Starts: straight-line state histories from the start to the PE at a few roll angles of the
  // allowable range (the start's roll clamped into it, its middle, its lower quarter), reached at
  // T / 2 and held, with the PE thrusts throughout.
  std::vector<double> targets;
  const PeRange range = pe_phi_range(q);
  if (range) {
    targets.push_back(std::clamp(std::abs(o.phi0), range.phi_min, range.phi_max));
    targets.push_back(0.5 * (range.phi_min + range.phi_max));
    targets.push_back(range.phi_min + 0.25 * (range.phi_max - range.phi_min));
  } else {
    targets.push_back(range.best_phi);  // no PE within the limits: the closest one as a start
  }
  NlpSettings settings;
  settings.tolerance = o.tolerance;
  settings.max_iterations = o.max_iterations;

  RecoveryReport best;
  best.status = RecoveryStatus::kSolverFailed;
  best.horizon = T;
  bool have = false;
  double best_s = -HoverNlp::kInfinity;
  Eigen::VectorXd best_x;
  std::ostringstream failures;
  for (double phi_t : targets) {
    const PeriodicEquilibrium pe = periodic_equilibrium(q, phi_t);
    Vec7 y_pe;
    y_pe << o.z0, 0, phi_t, 0, 0, pe.q, pe.r;
    Eigen::Vector3d F_pe(std::clamp(pe.F[0], 0.0, q.Fmax), std::clamp(pe.F[1], 0.0, q.Fmax),
                         std::clamp(pe.F[2], 0.0, q.Fmax));
    Vec7 y0;
    y0 << o.z0, 0, o.phi0, o.theta0, 0, 0, 0;
    Eigen::VectorXd x0(nlp.num_variables());
    for (int k = 0; k <= N; ++k) {
      const double a = std::min(1.0, 2.0 * k / N);
      nlp.set_node(x0, k, y0 + a * (y_pe - y0), F_pe);
    }
    x0[x0.size() - 1] = o.z0;
    // The start's own nodes must satisfy the bounds (phi within max_tilt is given by IsValid).
    const NlpRun run = solve_sparse_with_ipopt(nlp, x0, settings);
    ++best.starts;
    if (!run.converged) {
      failures << " start phi_PE " << phi_t << " rad: " << run.message << ";";
      continue;
    }
    const double s = run.x[run.x.size() - 1];
    if (!have || s > best_s) {
      have = true;
      best_s = s;
      best_x = run.x;
      best.solver = run.message;
    }
  }
  if (!have) {
    best.message = "no start converged:" + failures.str();
    return best;
  }
  best.t.resize(static_cast<size_t>(N + 1));
  best.y.resize(static_cast<size_t>(N + 1));
  best.F.resize(static_cast<size_t>(N + 1));
  double zmin = HoverNlp::kInfinity;
  for (int k = 0; k <= N; ++k) {
    const size_t i = static_cast<size_t>(k);
    best.t[i] = k * nlp.step();
    best.y[i] = nlp.y_of(best_x, k);
    best.F[i] = nlp.F_of(best_x, k);
    zmin = std::min(zmin, best.y[i](0));
    best.max_abs_tilt = std::max({best.max_abs_tilt, std::abs(best.y[i](2)), std::abs(best.y[i](3))});
  }
  best.min_altitude = zmin;
  best.altitude_loss = o.z0 - zmin;
  best.phi_final = best.y.back()(2);
  best.theta_final = best.y.back()(3);
  best.r_final = best.y.back()(6);
  std::ostringstream m;
  m << "best of " << best.starts << " starts loses " << best.altitude_loss << " m (start altitude " << o.z0
    << " m) and reaches the hover phi = " << best.phi_final << " rad, r = " << best.r_final << " rad/s within "
    << T << " s";
  best.status = zmin > 0 ? RecoveryStatus::kRecoverable : RecoveryStatus::kNotRecoverable;
  best.message = m.str();
  return best;
}

}  // namespace ftmr::equilibrium
