#pragma once
// Shared helpers of the equilibrium tests: presets, the open-loop simulation re-check and the
// second method (exact LP at fixed tilt direction and yaw rate, searched over both).
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/equilibrium/hover_model.hpp"
#include "ftmr/sim/dynamics.hpp"

namespace eq_test {

constexpr double kPi = 3.14159265358979323846;
inline double rad(double deg) { return deg * kPi / 180.0; }

inline ftmr::Airframe preset(const std::string& name) {
  return ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + name + ".toml");
}
inline ftmr::Airframe heavy_quadrotor() {
  return ftmr::load_airframe(std::string(FTMR_TEST_DIR) + "/../planner/data/heavy_quadrotor.toml");
}
inline const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"crazyflie2x",     "hexacopter_paper",  "mrs_f450",
                                                 "px4_iris",        "quadrotor_paper",   "quadrotor_paper_x",
                                                 "rotors_firefly",  "rotors_hummingbird"};
  return names;
}

// ---------------------------------------------------------------------------------------------
// Open-loop re-check: the 12-state model of sim/dynamics.hpp (RK4) started on an equilibrium.
// Independent of the equilibrium module: the wrench is effectiveness(airframe) (per command unit)
// times u_i = F_i / k_i, the attitude comes from n by ZYX Euler angles written out here, the
// orbit velocity from the complex steady state of m v_dot = f_h e^{i Omega t} - k_t v.
struct Drift {
  double horizon = 0;       ///< s simulated
  double rate = 0;          ///< max |w(t) - w*|, rad/s
  double attitude = 0;      ///< max |phi(t) - phi*|, |theta(t) - theta*|, rad
  double altitude = 0;      ///< max |z(t) - z0|, m
  double radius = 0;        ///< max | |p(t) - c| - R |, m (orbit about the predicted centre c)
  double yaw_rate = 0;      ///< |psi(T) - psi(0) - Omega T| / T, rad/s
};

inline Drift simulate_on(const ftmr::Airframe& a, const Eigen::VectorXd& thrusts_all, const ftmr::Vec3& n_in,
                         double Omega, double horizon) {
  using namespace ftmr;
  const Vec3 n = n_in.normalized();
  const PlantParams plant(a.body);
  const WrenchMap W = effectiveness(a);  // per command unit, failed rotors get u = 0
  RotorVec u = RotorVec::Zero(a.num_rotors());
  for (int i = 0; i < a.num_rotors(); ++i) u[i] = thrusts_all[i] / a.rotors[static_cast<size_t>(i)].thrust_coefficient;
  const Vec6 wrench = W * u;
  // n = third row of R_WB = (-sin theta, sin phi cos theta, cos phi cos theta), psi = 0.
  const double theta = std::asin(-n.x()), phi = std::atan2(n.y(), n.z());
  const Vec3 w = Omega * n;
  const Vec3 fW = rotation_WB(phi, theta, 0) * wrench.tail<3>();
  const std::complex<double> fh(fW.x(), fW.y()), iw(0, Omega);
  const std::complex<double> den(a.body.drag_translational, a.body.mass * Omega);
  const std::complex<double> V = std::abs(den) > 0 ? fh / den : std::complex<double>(0, 0);
  const std::complex<double> centre = Omega != 0 ? -V / iw : std::complex<double>(0, 0);
  const double R = std::abs(centre);
  State x = State::Zero();
  x(kZ) = 10;
  x(kVx) = V.real();
  x(kVy) = V.imag();
  x(kPhi) = phi;
  x(kTheta) = theta;
  x.segment<3>(kP) = w;
  const double dt = Omega != 0 ? std::min(1e-3, 2 * kPi / std::abs(Omega) / 4000) : 1e-3;
  const int steps = static_cast<int>(std::ceil(horizon / dt));
  Drift d;
  d.horizon = steps * dt;
  for (int k = 0; k < steps; ++k) {
    x = rk4_step(plant, x, wrench, dt);
    d.rate = std::max(d.rate, (x.segment<3>(kP) - w).norm());
    d.attitude = std::max({d.attitude, std::abs(x(kPhi) - phi), std::abs(x(kTheta) - theta)});
    d.altitude = std::max(d.altitude, std::abs(x(kZ) - 10));
    d.radius = std::max(d.radius, std::abs(std::abs(std::complex<double>(x(kX), x(kY)) - centre) - R));
  }
  d.yaw_rate = std::abs(x(kPsi) - Omega * d.horizon) / d.horizon;
  return d;
}

// ---------------------------------------------------------------------------------------------
// Second method for the spinning hover: the exact LP in F at fixed (n, Omega)
// (relaxed_hover_lp) maximised over the tilt direction n (grid, Nelder-Mead restarts, pattern
// search) and, where [A_tau; n^T A_f] has rank 4, over Omega outside it (scan + golden section);
// elsewhere Omega is fixed by the consistency roots. Points beyond the rate or radius cap are
// rejected. No NLP solver is involved.
struct LpSearch {
  double margin = -1e300;
  ftmr::Vec3 n = ftmr::Vec3::UnitZ();
  double Omega = 0;
};

/// Nelder-Mead maximisation of f from x0 with initial step h (deterministic), until the simplex
/// values agree to 1e-13 or 4000 evaluations.
inline std::vector<double> nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                                       std::vector<double> x0, const std::vector<double>& h) {
  const size_t d = x0.size();
  std::vector<std::vector<double>> s(d + 1, x0);
  std::vector<double> v(d + 1);
  for (size_t i = 0; i < d; ++i) s[i + 1][i] += h[i];
  for (size_t i = 0; i <= d; ++i) v[i] = f(s[i]);
  int evals = static_cast<int>(d + 1);
  while (evals < 4000) {
    std::vector<size_t> idx(d + 1);
    for (size_t i = 0; i <= d; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] > v[b]; });
    const size_t best = idx[0], worst = idx[d], second = idx[d - 1];
    if (std::abs(v[best] - v[worst]) < 1e-13) break;
    std::vector<double> c(d, 0.0);
    for (size_t k = 0; k < d; ++k)
      for (size_t i = 0; i < d; ++i) c[i] += s[idx[k]][i] / static_cast<double>(d);
    auto along = [&](double t) {
      std::vector<double> p(d);
      for (size_t i = 0; i < d; ++i) p[i] = c[i] + t * (s[worst][i] - c[i]);
      return p;
    };
    const std::vector<double> r = along(-1.0);
    const double vr = f(r);
    ++evals;
    if (vr > v[best]) {
      const std::vector<double> e = along(-2.0);
      const double ve = f(e);
      ++evals;
      if (ve > vr) {
        s[worst] = e;
        v[worst] = ve;
      } else {
        s[worst] = r;
        v[worst] = vr;
      }
    } else if (vr > v[second]) {
      s[worst] = r;
      v[worst] = vr;
    } else {
      const std::vector<double> k = along(vr > v[worst] ? -0.5 : 0.5);
      const double vk = f(k);
      ++evals;
      if (vk > std::max(vr, v[worst])) {
        s[worst] = k;
        v[worst] = vk;
      } else {  // shrink toward the best
        for (size_t j = 0; j <= d; ++j) {
          if (j == best) continue;
          for (size_t i = 0; i < d; ++i) s[j][i] = s[best][i] + 0.5 * (s[j][i] - s[best][i]);
          v[j] = f(s[j]);
          ++evals;
        }
      }
    }
  }
  size_t b = 0;
  for (size_t i = 1; i <= d; ++i)
    if (v[i] > v[b]) b = i;
  return s[b];
}

/// Full-neighbourhood pattern search (3^d - 1 directions, step halved when none improves) from x,
/// to finish Nelder-Mead on the kinks of the max-min function.
inline std::vector<double> pattern_search(const std::function<double(const std::vector<double>&)>& f,
                                          std::vector<double> x, std::vector<double> h, double h_min) {
  const size_t d = x.size();
  double fx = f(x);
  size_t combos = 1;
  for (size_t i = 0; i < d; ++i) combos *= 3;
  while (h[0] > h_min) {
    bool moved = false;
    for (size_t c = 0; c < combos; ++c) {
      std::vector<double> y = x;
      size_t code = c;
      bool zero = true;
      for (size_t i = 0; i < d; ++i, code /= 3) {
        const int k = static_cast<int>(code % 3) - 1;
        y[i] += k * h[i];
        zero = zero && k == 0;
      }
      if (zero) continue;
      const double fy = f(y);
      if (fy > fx) {
        fx = fy;
        x = y;
        moved = true;
      }
    }
    if (!moved)
      for (double& e : h) e *= 0.5;
  }
  return x;
}

inline LpSearch lp_search(const ftmr::equilibrium::HoverModel& m, double cap, double R_max) {
  using namespace ftmr;
  using namespace ftmr::equilibrium;
  const bool free_rate = m.m() >= 4 && Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(m.A_tau)).rank() == 3;
  // Tilt direction without a pole: n = (a, b, 1) / |(a, b, 1)|, tilt atan(|(a, b)|).
  auto direction = [](double a, double b) { return Vec3(a, b, 1.0).normalized(); };
  // LP margin at (a, b) for the yaw rates `rates` (radius cap enforced); records the argmax.
  auto value_at = [&](double a, double b, const std::vector<double>& rates, LpSearch* where) {
    if (std::hypot(a, b) > std::tan(rad(85))) return -1e300;
    const Vec3 n = direction(a, b);
    double v = -1e300;
    for (double Om : rates) {
      const MarginLp lp = relaxed_hover_lp(m, n, Om);
      if (lp.status != LpStatus::kOk) continue;
      if (!(orbit_radius(m, n, Om, lp.F) <= R_max)) continue;
      if (lp.margin > v) {
        v = lp.margin;
        if (where) *where = {lp.margin, n, Om};
      }
    }
    return v;
  };
  // Maximise over the tilt vector (a, b) for a rate rule: a grid of 8 x 8 directions plus `start`,
  // then Nelder-Mead restarts and a pattern search from the best.
  auto over_tilt = [&](const std::function<std::vector<double>(double, double)>& rates_of, std::vector<double> start,
                       LpSearch* where) {
    auto f = [&](const std::vector<double>& p) { return value_at(p[0], p[1], rates_of(p[0], p[1]), nullptr); };
    std::vector<double> best = start;
    double fb = f(start);
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j < (i == 0 ? 1 : 8); ++j) {
        const double t = rad(10.0 * i), az = rad(45.0 * j + 22.5 * (i % 2));
        const std::vector<double> p{std::tan(t) * std::cos(az), std::tan(t) * std::sin(az)};
        const double v = f(p);
        if (v > fb) {
          fb = v;
          best = p;
        }
      }
    for (int restart = 0; restart < 4; ++restart) {
      const double h = 0.05 * std::pow(0.1, restart);
      best = nelder_mead(f, best, {h, h});
    }
    best = pattern_search(f, best, {1e-4, 1e-4}, 1e-13);
    value_at(best[0], best[1], rates_of(best[0], best[1]), where);
    return best;
  };
  LpSearch overall;
  if (!free_rate) {
    // Omega fixed by the consistency roots at each tilt (3 healthy rotors, rank-2 torque maps);
    // where any Omega works (e.g. upright with a rank-2 torque map) it is sampled.
    auto roots = [&](double a, double b) {
      const ConsistentRates cr = consistent_rates(m, direction(a, b), cap);
      std::vector<double> r = cr.rates;
      if (cr.any_rate)
        for (int k = -10; k <= 10; ++k)
          if (k != 0) r.push_back(cap * k / 10.0);
      return r;
    };
    // Several starts (the roots split the directions into branches).
    for (int j = 0; j < 8; ++j) {
      const double az = rad(45.0 * j);
      LpSearch here;
      over_tilt(roots, {0.5 * std::cos(az), 0.5 * std::sin(az)}, &here);
      if (here.margin > overall.margin) overall = here;
    }
    return overall;
  }
  // Any Omega: the LP value is sharp in the tilt vector at fixed Omega (the gyroscopic torque
  // Omega^2 n x I n must match what the rotors can give) and smooth along Omega; so: inner
  // maximisation over the tilt at fixed Omega, outer scan over Omega (12 per sense) and a
  // golden-section refinement on the best bracket.
  for (int sense : {+1, -1}) {
    std::vector<double> warm{0.0, 0.0};
    auto inner = [&](double Om, LpSearch* where) {
      LpSearch here;
      warm = over_tilt([Om](double, double) { return std::vector<double>{Om}; }, warm, &here);
      if (where) *where = here;
      return here.margin;
    };
    constexpr int K = 12;
    std::vector<double> w(K + 1, -1e300);
    std::vector<std::vector<double>> warms(K + 1);
    int kb = 1;
    for (int k = 1; k <= K; ++k) {
      warm = {0.0, 0.0};
      w[static_cast<size_t>(k)] = inner(sense * cap * k / K, nullptr);
      warms[static_cast<size_t>(k)] = warm;
      if (w[static_cast<size_t>(k)] > w[static_cast<size_t>(kb)]) kb = k;
    }
    double lo = cap * (kb - 1) / K, hi = cap * std::min(kb + 1, K) / K;
    warm = warms[static_cast<size_t>(kb)];
    const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = hi - gr * (hi - lo), d = lo + gr * (hi - lo);
    double fc = inner(sense * c, nullptr), fd = inner(sense * d, nullptr);
    for (int it = 0; it < 30; ++it) {
      if (fc > fd) {
        hi = d;
        d = c;
        fd = fc;
        c = hi - gr * (hi - lo);
        fc = inner(sense * c, nullptr);
      } else {
        lo = c;
        c = d;
        fc = fd;
        d = lo + gr * (hi - lo);
        fd = inner(sense * d, nullptr);
      }
    }
    for (double Om : {0.5 * (lo + hi), cap * kb / K, cap}) {  // the bracket, the best sample, the cap
      LpSearch here;
      inner(sense * Om, &here);
      if (here.margin > overall.margin) overall = here;
    }
  }
  return overall;
}

/// Second method for the still hover, exact for a two-dimensional zero-torque kernel (5 healthy
/// rotors with a rank-3 torque map, or 4 with rank 2 - every still hover here). With F = N z
/// (N a kernel basis of A_tau), the zero-torque thrusts with margin >= s form a polygon P_s in z.
/// Its forces f = A_f N z form a convex set, so a still hover with margin >= s exists iff
/// min_{P_s} |f| <= m g <= max_{P_s} |f| (connectedness). The max of the convex |f|^2 is at a
/// vertex (pairs of edge lines); the min is at 0 if 0 is in P_s, else on an edge (a 1-D quadratic
/// on each edge segment). Both sides move monotonically with s (P_s shrinks), so the best margin is
/// found by bisection on s to 1e-12 N. Returns -1e300 if the kernel is not two-dimensional.
inline double still_bisection(const ftmr::equilibrium::HoverModel& m) {
  using namespace ftmr;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(m.A_tau), Eigen::ComputeFullV);
  svd.setThreshold(1e-10);
  const int h = m.m(), k = h - static_cast<int>(svd.rank());
  if (k != 2) return -1e300;
  const Eigen::MatrixXd N = svd.matrixV().rightCols(2);
  const Eigen::Matrix2d Q = N.transpose() * m.A_f.transpose() * m.A_f * N;  // |f|^2 = z^T Q z
  const double mg2 = m.weight() * m.weight();
  // Constraint rows c_j . z <= e_j: N_i z <= hi_i - s and -N_i z <= -(lo_i + s).
  auto feasible = [&](double s) {
    std::vector<Eigen::Vector2d> c;
    std::vector<double> e;
    for (int i = 0; i < h; ++i) {
      c.push_back(N.row(i).transpose());
      e.push_back(m.F_hi[i] - s);
      c.push_back(-N.row(i).transpose());
      e.push_back(-(m.F_lo[i] + s));
    }
    const size_t nc = c.size();
    auto inside = [&](const Eigen::Vector2d& z) {
      for (size_t j = 0; j < nc; ++j)
        if (c[j].dot(z) > e[j] + 1e-12) return false;
      return true;
    };
    double fmax = -1, fmin = 1e300;
    bool any = false;
    for (size_t a = 0; a < nc; ++a)
      for (size_t b = a + 1; b < nc; ++b) {
        Eigen::Matrix2d M;
        M << c[a].transpose(), c[b].transpose();
        if (std::abs(M.determinant()) < 1e-14) continue;
        const Eigen::Vector2d z = M.inverse() * Eigen::Vector2d(e[a], e[b]);
        if (!inside(z)) continue;
        any = true;
        const double q = z.dot(Q * z);
        fmax = std::max(fmax, q);
        fmin = std::min(fmin, q);
      }
    if (!any) return false;
    if (inside(Eigen::Vector2d::Zero())) fmin = 0;
    // Edges: on line j, z = z0 + t u; the other rows bound t; minimise the quadratic in t.
    for (size_t j = 0; j < nc; ++j) {
      const double cc = c[j].squaredNorm();
      if (cc < 1e-28) continue;
      const Eigen::Vector2d z0 = c[j] * (e[j] / cc), u(-c[j].y(), c[j].x());
      double tlo = -1e300, thi = 1e300;
      for (size_t i = 0; i < nc; ++i) {
        if (i == j) continue;
        const double cu = c[i].dot(u), r = e[i] - c[i].dot(z0);
        if (std::abs(cu) < 1e-14) {
          if (r < -1e-12) tlo = 1, thi = 0;  // parallel and violated: empty
          continue;
        }
        if (cu > 0) thi = std::min(thi, r / cu);
        else tlo = std::max(tlo, r / cu);
      }
      if (!(tlo <= thi)) continue;
      const double A = u.dot(Q * u), B = 2 * z0.dot(Q * u);
      double t = A > 0 ? -B / (2 * A) : tlo;
      t = std::clamp(t, tlo, thi);
      fmin = std::min(fmin, (z0 + t * u).dot(Q * (z0 + t * u)));
    }
    return fmin <= mg2 && mg2 <= fmax;
  };
  double lo = -(m.F_hi - m.F_lo).maxCoeff(), hi = 0.5 * (m.F_hi - m.F_lo).minCoeff();
  if (!feasible(lo)) return -1e300;
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace eq_test
