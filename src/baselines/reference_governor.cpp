// Reference-governor baseline (reference_governor.hpp): NLopt through ftmr::solvers, the two
// problems created once.
#include "ftmr/baselines/reference_governor.hpp"
#include "ftmr/core/validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <optional>
#include <utility>

#include "ftmr/solvers/nlopt_solver.hpp"

namespace ftmr {
namespace {

bool bad(std::string* why, const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << key << ": expected " << cond << ", got " << got;
  return InvalidBecause(why, s.str());
}

GovernorStatus status_of(solvers::NloptCode r) noexcept {
  if (solvers::budget_exhausted(r)) return GovernorStatus::kMaxEvaluations;
  // ROUNDOFF_LIMITED: the iterate is the best NLopt could do in floating point; accepted.
  if (static_cast<int>(r) > 0 || r == solvers::NloptCode::kRoundoffLimited) return GovernorStatus::kOk;
  return GovernorStatus::kFailed;
}

GovernorStatus worst(GovernorStatus a, GovernorStatus b) noexcept {
  return static_cast<int>(a) > static_cast<int>(b) ? a : b;
}

/// D of reference_governor.hpp: response at h of d_ddot = -c d_dot + g (sin psi, -cos psi),
/// psi(tau) = psi0 + r tau, d(0) = d_dot(0) = 0; RK4 with 8 substeps. swap: the authors' defect,
/// g (cos psi, sin psi) (A17).
void forced_response(double c, double g, double psi0, double r, double h, bool swap, double* Dx,
                     double* Dy) noexcept {
  constexpr int kSub = 8;
  const double dt = h / kSub;
  double s[4] = {0, 0, 0, 0};  // dx, dy, vx, vy
  auto f = [&](double tau, const double* y, double* out) {
    const double psi = psi0 + r * tau;
    out[0] = y[2];
    out[1] = y[3];
    out[2] = -c * y[2] + (swap ? g * std::cos(psi) : g * std::sin(psi));
    out[3] = -c * y[3] + (swap ? g * std::sin(psi) : -g * std::cos(psi));
  };
  for (int k = 0; k < kSub; ++k) {
    const double t = k * dt;
    double k1[4], k2[4], k3[4], k4[4], y[4];
    f(t, s, k1);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + 0.5 * dt * k1[i];
    f(t + 0.5 * dt, y, k2);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + 0.5 * dt * k2[i];
    f(t + 0.5 * dt, y, k3);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + dt * k3[i];
    f(t + dt, y, k4);
    for (int i = 0; i < 4; ++i) s[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  *Dx = s[0];
  *Dy = s[1];
}

/// e0 = p_free(h) - w and D (reference_governor.hpp, solve (1)).
void roll_terms(const QuadFaultModel& m, const State& xp, const Waypoint& w, double h, bool swap, double* e0,
                double* D) noexcept {
  const double c = m.kt / m.m;
  const double gain = c > 0 ? (1.0 - std::exp(-c * h)) / c : h;
  e0[0] = xp(kX) + xp(kVx) * gain - w.x;
  e0[1] = xp(kY) + xp(kVy) * gain - w.y;
  forced_response(c, m.g, xp(kPsi), xp(kR), h, swap, &D[0], &D[1]);
}

}  // namespace

const char* to_string(GovernorInputSet s) noexcept {
  return s == GovernorInputSet::kCodeBox ? "code_box" : "exact_rotor_limits";
}
const char* to_string(GovernorMethod m) noexcept { return m == GovernorMethod::kCobyla ? "cobyla" : "slsqp"; }
const char* to_string(GovernorStatus s) noexcept {
  switch (s) {
    case GovernorStatus::kOk: return "ok";
    case GovernorStatus::kMaxEvaluations: return "max_evaluations";
    case GovernorStatus::kFailed: return "failed";
  }
  return "?";
}

bool ReferenceGovernorOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(period) && period > 0)) return bad(why, "period", "finite and > 0 (s)", period);
  if (!(std::isfinite(horizon) && horizon > 0)) return bad(why, "horizon", "finite and > 0 (s)", horizon);
  if (!(std::isfinite(roll_min) && roll_min >= 0)) return bad(why, "roll_min", "finite and >= 0 (rad)", roll_min);
  if (!(std::isfinite(roll_max) && roll_max > roll_min && roll_max < 0.5 * M_PI))
    return bad(why, "roll_max", "finite, > roll_min and < pi/2 (rad)", roll_max);
  if (!(std::isfinite(weight_roll) && weight_roll > 0)) return bad(why, "weight_roll", "finite and > 0 (1/rad^2)", weight_roll);
  if (!(std::isfinite(weight_pitch) && weight_pitch >= 0))
    return bad(why, "weight_pitch", "finite and >= 0 (1/rad^2)", weight_pitch);
  if (!(std::isfinite(weight_altitude) && weight_altitude >= 0))
    return bad(why, "weight_altitude", "finite and >= 0 (1/m^2)", weight_altitude);
  if (!(std::isfinite(xtol) && xtol > 0)) return bad(why, "xtol", "finite and > 0", xtol);
  if (!(max_evaluations >= 1)) return bad(why, "max_evaluations", ">= 1", max_evaluations);
  return true;
}

GovernorOneStep governor_one_step(const QuadFaultModel& m, const State& xp, double u_f, double u_p, double u_q,
                                  double h) noexcept {
  const double phi = xp(kPhi), theta = xp(kTheta), p = xp(kP), q = xp(kQ), r = xp(kR);
  const double sp = std::sin(phi), cp = std::cos(phi), tt = std::tan(theta), ct = std::cos(theta);
  const double p1 = p + h * (-(m.Iz - m.Iy) * q * r + u_p) / m.Ix;
  const double q1 = q + h * (-(m.Ix - m.Iz) * p * r + u_q) / m.Iy;
  GovernorOneStep o;
  o.phi1_dot = p1 + q1 * sp * tt + r * cp * tt;
  o.phi1 = phi + h * o.phi1_dot;
  o.theta1 = theta + h * (q1 * cp - r * sp);
  const double vz1 = xp(kVz) + h * (-m.kt * xp(kVz) - m.m * m.g + cp * ct * u_f) / m.m;
  o.z1 = xp(kZ) + h * vz1;
  return o;
}

double governor_predicted_distance_sq(const QuadFaultModel& m, const State& xp, const Waypoint& w, double phi,
                                      double h, bool swap) noexcept {
  double e0[2], D[2];
  roll_terms(m, xp, w, h, swap, e0, D);
  const double t = std::tan(phi);
  const double ex = e0[0] + t * D[0], ey = e0[1] + t * D[1];
  return ex * ex + ey * ey;
}

bool governor_input_admissible(const QuadFaultModel& m, GovernorInputSet set, double u_f, double u_p, double u_q,
                               double tol) noexcept {
  if (set == GovernorInputSet::kCodeBox) {
    const double mg = m.m * m.g;
    return u_f >= mg - tol && u_f <= 2 * mg + tol && u_p >= -m.l * tol && u_p <= m.l * (mg + tol) &&
           std::abs(u_q) <= m.l * (2 * m.Fmax + tol);
  }
  // Eq. (5) inverted: F2 = u_p / l, F1 = (u_f - u_p/l - u_q/l) / 2, F3 = (u_f - u_p/l + u_q/l) / 2.
  const double F2 = u_p / m.l, F1 = 0.5 * (u_f - F2 - u_q / m.l), F3 = 0.5 * (u_f - F2 + u_q / m.l);
  auto in = [&](double F) { return F >= -tol && F <= m.Fmax + tol; };
  return in(F1) && in(F2) && in(F3);
}

// --------------------------------------------------------------------------- the governor

struct ReferenceGovernor::Impl {
  QuadFaultModel model;
  ReferenceGovernorOptions opt;
  std::vector<Waypoint> waypoints;
  double switching_radius = 0;  ///< m, L1 distance at which a waypoint counts as reached
  int index = 0;
  std::optional<solvers::NloptSolver> roll, proj;
  int evals = 0;
  // Solve (1) data.
  double e0[2] = {0, 0}, D[2] = {0, 0}, scale1 = 1;
  // Solve (2) data: y_i(s) = a_i . s + b_i (i = phi1, theta1, z1), J = sum w_i y_i^2 / sigma^2,
  // s in [0, 1]^3 mapped to the box of the input set: v = lo + s (hi - lo), u = T v.
  double a[3][3] = {}, b[3] = {}, w[3] = {}, inv_sigma2 = 1;
  double lo[3] = {}, hi[3] = {}, T[3][3] = {};

  static double roll_objective(unsigned, const double* x, double* grad, void* data) {
    auto* s = static_cast<Impl*>(data);
    ++s->evals;
    const double t = std::tan(x[0]);
    const double ed = s->e0[0] * s->D[0] + s->e0[1] * s->D[1], dd = s->D[0] * s->D[0] + s->D[1] * s->D[1];
    if (grad) grad[0] = (2 * ed + 2 * t * dd) * (1 + t * t) / s->scale1;
    return (2 * t * ed + t * t * dd) / s->scale1;
  }

  static double proj_objective(unsigned, const double* x, double* grad, void* data) {
    auto* s = static_cast<Impl*>(data);
    ++s->evals;
    double J = 0;
    if (grad) grad[0] = grad[1] = grad[2] = 0;
    for (int i = 0; i < 3; ++i) {
      const double y = s->a[i][0] * x[0] + s->a[i][1] * x[1] + s->a[i][2] * x[2] + s->b[i];
      J += s->w[i] * y * y;
      if (grad)
        for (int j = 0; j < 3; ++j) grad[j] += 2 * s->w[i] * y * s->a[i][j] * s->inv_sigma2;
    }
    return J * s->inv_sigma2;
  }

  /// u = T (lo + s (hi - lo)).
  void inputs_of(const double* sv, double* u) const noexcept {
    double v[3];
    for (int j = 0; j < 3; ++j) v[j] = lo[j] + sv[j] * (hi[j] - lo[j]);
    for (int i = 0; i < 3; ++i) u[i] = T[i][0] * v[0] + T[i][1] * v[1] + T[i][2] * v[2];
  }

  GovernorSolveReport run(solvers::NloptSolver& o, double* x, double* f) noexcept {
    GovernorSolveReport rep;
    evals = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const solvers::NloptCode r = o.optimize(x, f);
    rep.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rep.evaluations = evals;
    rep.status = status_of(r);
    rep.message = solvers::to_message(r);
    return rep;
  }
};

ReferenceGovernor::ReferenceGovernor(const QuadFaultModel& model, const ReferenceGovernorOptions& options,
                                     std::vector<Waypoint> waypoints, double switching_radius)
    : impl_(std::make_unique<Impl>()) {
  ValidateOrThrow(options, "ReferenceGovernorOptions");
  if (waypoints.empty()) throw std::invalid_argument("ReferenceGovernor.waypoints: expected >= 1 waypoint, got 0");
  if (!(std::isfinite(switching_radius) && switching_radius > 0))
    throw std::invalid_argument("ReferenceGovernor.switching_radius: expected finite and > 0 (m), got " +
                                std::to_string(switching_radius));
  if (!(model.m > 0 && model.Ix > 0 && model.Iy > 0 && model.l > 0 && model.Fmax > 0))
    throw std::invalid_argument("ReferenceGovernor.model: expected m, Ix, Iy, l, Fmax > 0");
  Impl& s = *impl_;
  s.model = model;
  s.opt = options;
  s.waypoints = std::move(waypoints);
  s.switching_radius = switching_radius;
  const solvers::NloptAlgorithm alg =
      options.method == GovernorMethod::kSlsqp ? solvers::NloptAlgorithm::kLdSlsqp : solvers::NloptAlgorithm::kLnCobyla;
  s.roll.emplace(alg, 1);
  s.proj.emplace(alg, 3);
  if (!s.roll->ok() || !s.proj->ok()) throw std::runtime_error("ReferenceGovernor: nlopt_create failed");
  s.roll->set_lower_bounds(&options.roll_min).set_upper_bounds(&options.roll_max);
  s.roll->set_min_objective(&Impl::roll_objective, &s).set_xtol_abs(options.xtol).set_maxeval(options.max_evaluations);
  s.proj->set_lower_bounds(0.0).set_upper_bounds(1.0);
  s.proj->set_min_objective(&Impl::proj_objective, &s).set_xtol_abs(options.xtol).set_maxeval(options.max_evaluations);
  if (alg == solvers::NloptAlgorithm::kLnCobyla) {
    s.roll->set_initial_step(0.1 * (options.roll_max - options.roll_min));
    s.proj->set_initial_step(0.1);
  }
  // Box of the input set and the map u = T v.
  const double mg = model.m * model.g, l = model.l;
  if (options.input_set == GovernorInputSet::kCodeBox) {
    // v = (u_f, u_p, u_q), T = I.
    s.lo[0] = mg, s.hi[0] = 2 * mg;
    s.lo[1] = 0, s.hi[1] = l * mg;
    s.lo[2] = -2 * l * model.Fmax, s.hi[2] = 2 * l * model.Fmax;
    s.T[0][0] = s.T[1][1] = s.T[2][2] = 1;
  } else {
    // v = (F1, F2, F3) in [0, F̄]^3, u = A v with A of eq. (5).
    for (int j = 0; j < 3; ++j) s.lo[j] = 0, s.hi[j] = model.Fmax;
    const double A[3][3] = {{1, 1, 1}, {0, l, 0}, {-l, 0, l}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) s.T[i][j] = A[i][j];
  }
  // sigma = h^2 l F̄ / I_x (rad): the roll span reachable in one step; scales J to O(1).
  const double sigma = options.horizon * options.horizon * l * model.Fmax / model.Ix;
  s.inv_sigma2 = 1.0 / (sigma * sigma);
  s.w[0] = options.weight_roll, s.w[1] = options.weight_pitch, s.w[2] = options.weight_altitude;
}

ReferenceGovernor::~ReferenceGovernor() = default;
ReferenceGovernor::ReferenceGovernor(ReferenceGovernor&&) noexcept = default;
ReferenceGovernor& ReferenceGovernor::operator=(ReferenceGovernor&&) noexcept = default;

int ReferenceGovernor::waypoint_index() const noexcept { return impl_->index; }
const ReferenceGovernorOptions& ReferenceGovernor::options() const noexcept { return impl_->opt; }

RollChoice ReferenceGovernor::choose_roll(const State& xp, const Waypoint& w) noexcept {
  Impl& s = *impl_;
  roll_terms(s.model, xp, w, s.opt.horizon, s.opt.authors_axis_swap, s.e0, s.D);
  const double nd = std::hypot(s.D[0], s.D[1]), ne = std::hypot(s.e0[0], s.e0[1]);
  s.scale1 = std::max(nd * (ne + nd), 1e-300);
  // Start in the middle of the interval (no preference for either bound).
  double x = 0.5 * (s.opt.roll_min + s.opt.roll_max), f = 0;
  RollChoice c;
  c.report = s.run(*s.roll, &x, &f);
  c.phi_star = std::clamp(x, s.opt.roll_min, s.opt.roll_max);
  c.distance_sq = governor_predicted_distance_sq(s.model, xp, w, c.phi_star, s.opt.horizon, s.opt.authors_axis_swap);
  return c;
}

GovernorProjection ReferenceGovernor::project(const State& xp, double phi_star, double z_d) noexcept {
  Impl& s = *impl_;
  const double h = s.opt.horizon;
  // The predictions are affine in u: y(u) = y(0) + Y u, Y by unit inputs (exact for affine maps).
  const GovernorOneStep y0 = governor_one_step(s.model, xp, 0, 0, 0, h);
  double Y[3][3];
  for (int j = 0; j < 3; ++j) {
    const GovernorOneStep yj = governor_one_step(s.model, xp, j == 0, j == 1, j == 2, h);
    Y[0][j] = yj.phi1 - y0.phi1;
    Y[1][j] = yj.theta1 - y0.theta1;
    Y[2][j] = yj.z1 - y0.z1;
  }
  const double base[3] = {y0.phi1 - phi_star, y0.theta1, y0.z1 - z_d};
  // Compose with u = T (lo + s (hi - lo)): a = Y T diag(hi - lo), b = base + Y T lo.
  for (int i = 0; i < 3; ++i) {
    double YT[3];
    for (int j = 0; j < 3; ++j) YT[j] = Y[i][0] * s.T[0][j] + Y[i][1] * s.T[1][j] + Y[i][2] * s.T[2][j];
    s.b[i] = base[i];
    for (int j = 0; j < 3; ++j) {
      s.a[i][j] = YT[j] * (s.hi[j] - s.lo[j]);
      s.b[i] += YT[j] * s.lo[j];
    }
  }
  double x[3] = {0.5, 0.5, 0.5}, f = 0;
  GovernorProjection p;
  p.report = s.run(*s.proj, x, &f);
  for (double& v : x) v = std::clamp(v, 0.0, 1.0);
  double u[3];
  s.inputs_of(x, u);
  p.u_f = u[0], p.u_p = u[1], p.u_q = u[2];
  const double l = s.model.l;
  p.F[1] = u[1] / l;
  p.F[0] = 0.5 * (u[0] - p.F[1] - u[2] / l);
  p.F[2] = 0.5 * (u[0] - p.F[1] + u[2] / l);
  const GovernorOneStep y = governor_one_step(s.model, xp, u[0], u[1], u[2], h);
  p.phi1 = y.phi1, p.phi1_dot = y.phi1_dot, p.theta1 = y.theta1, p.z1 = y.z1;
  p.objective = s.w[0] * (y.phi1 - phi_star) * (y.phi1 - phi_star) + s.w[1] * y.theta1 * y.theta1 +
                s.w[2] * (y.z1 - z_d) * (y.z1 - z_d);
  return p;
}

GovernorOutput ReferenceGovernor::step(const State& xp, double z_d) noexcept {
  Impl& s = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  const int last = static_cast<int>(s.waypoints.size()) - 1;
  while (s.index < last) {
    const Waypoint& w = s.waypoints[static_cast<size_t>(s.index)];
    if (std::abs(w.x - xp(kX)) + std::abs(w.y - xp(kY)) > s.switching_radius) break;
    ++s.index;
  }
  GovernorOutput o;
  o.waypoint = s.index;
  const RollChoice c = choose_roll(xp, s.waypoints[static_cast<size_t>(s.index)]);
  const GovernorProjection p = project(xp, c.phi_star, z_d);
  o.phi_star = c.phi_star;
  o.phi_cmd = p.phi1;
  o.phi_cmd_dot = p.phi1_dot;
  o.status = worst(c.report.status, p.report.status);
  o.evaluations = c.report.evaluations + p.report.evaluations;
  o.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

}  // namespace ftmr
