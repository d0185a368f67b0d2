// Predictive reference governor (predictive_governor.hpp): single shooting of the closed loop
// (filter -> NDI FTC -> clipped rotors -> rigid body), NLopt COBYLA through ftmr::solvers.
#include "ftmr/baselines/predictive_governor.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "ftmr/core/validation.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "ftmr/solvers/nlopt_solver.hpp"

namespace ftmr {
namespace {

constexpr int kMaxBlocks = 16;
constexpr double kCrashAngle = 80.0 * M_PI / 180.0;  ///< rad: a predicted attitude beyond is a crash
constexpr double kCrashPenalty = 1e3;                ///< m: added to J for a predicted crash

bool bad(std::string* why, const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << key << ": expected " << cond << ", got " << got;
  return InvalidBecause(why, s.str());
}

}  // namespace

const char* to_string(PredictiveGovernorStatus s) noexcept {
  switch (s) {
    case PredictiveGovernorStatus::kOk: return "ok";
    case PredictiveGovernorStatus::kMaxEvaluations: return "max_evaluations";
    case PredictiveGovernorStatus::kFailed: return "failed";
    case PredictiveGovernorStatus::kInvalidState: return "invalid_state";
  }
  return "?";
}

int PredictiveGovernorOptions::substeps() const noexcept {
  if (!(model_step > 0) || !std::isfinite(period / model_step)) return 0;
  return static_cast<int>(std::lround(period / model_step));
}

bool PredictiveGovernorOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(period) && period > 0)) return bad(why, "period", "finite and > 0 (s)", period);
  if (!(horizon_steps >= 1 && horizon_steps <= 400)) return bad(why, "horizon_steps", "in [1, 400]", horizon_steps);
  if (!(blocks >= 1 && blocks <= std::min(horizon_steps, kMaxBlocks)))
    return bad(why, "blocks", "in [1, min(horizon_steps, 16)]", blocks);
  if (!(std::isfinite(model_step) && model_step > 0)) return bad(why, "model_step", "finite and > 0 (s)", model_step);
  const int n = substeps();
  if (!(n >= 1 && n <= 1000 && std::abs(n * model_step - period) <= 1e-9 * period))
    return bad(why, "model_step", "a divisor of period with period / model_step in [1, 1000] (s)", model_step);
  if (!(std::isfinite(roll_max) && roll_max < 0.5 * M_PI)) return bad(why, "roll_max", "finite and < pi/2 (rad)", roll_max);
  if (!(std::isfinite(roll_min) && roll_min > -0.5 * M_PI && roll_min < roll_max))
    return bad(why, "roll_min", "finite, > -pi/2 and < roll_max (rad)", roll_min);
  if (!(std::isfinite(weight_path) && weight_path >= 0)) return bad(why, "weight_path", "finite and >= 0", weight_path);
  if (!(std::isfinite(weight_attitude) && weight_attitude >= 0))
    return bad(why, "weight_attitude", "finite and >= 0 (m/rad^2)", weight_attitude);
  if (!(std::isfinite(weight_altitude) && weight_altitude >= 0))
    return bad(why, "weight_altitude", "finite and >= 0 (1/m)", weight_altitude);
  if (!(std::isfinite(weight_saturation) && weight_saturation >= 0))
    return bad(why, "weight_saturation", "finite and >= 0 (m/N^2)", weight_saturation);
  if (!(max_evaluations >= 1)) return bad(why, "max_evaluations", ">= 1", max_evaluations);
  if (!(std::isfinite(xtol) && xtol > 0)) return bad(why, "xtol", "finite and > 0 (rad)", xtol);
  return true;
}

// --------------------------------------------------------------------------- the governor

struct PredictiveGovernor::Impl {
  QuadFaultModel model;        ///< yaw_offset = 0: the governor works in P throughout
  PlantParams plant;           ///< rigid body of the model, inertia diag(I_x, I_y, I_z) in P
  NdiFtcOptions controller;
  double wn = 0;
  PredictiveGovernorOptions opt;
  std::vector<Waypoint> waypoints;
  double switching_radius = 0;
  int index = 0;
  std::vector<double> seq;     ///< K block values
  std::optional<solvers::NloptSolver> solver;
  mutable std::optional<NdiFtc> ftc;  ///< the prediction's controller, reset per prediction
  // Data of the current solve.
  const State* xp = nullptr;
  RollFilterState f;
  double z_d = 0;
  Waypoint w;
  int evals = 0;

  Impl(const QuadFaultModel& m, const Body& body) : model(m), plant(body) {}

  GovernorPrediction predict(const State& x0, const RollFilterState& f0, double zd, const Waypoint& wp,
                             const double* c) const noexcept {
    GovernorPrediction out;
    const int N = opt.horizon_steps, K = opt.blocks, S = opt.substeps();
    const double h = opt.model_step, Fmax = model.Fmax, l = model.l, b = model.b;
    ftc->reset();  // BSC filter restarted at the prediction's first sample
    State x = x0;
    double phi_f = f0.phi, phi_f_dot = f0.phi_dot;
    const double d0 = std::hypot(x0(kX) - wp.x, x0(kY) - wp.y);
    double path = 0, pitch = 0, alt = 0, sat = 0;
    long samples = 0;
    for (int k = 0; k < N && !out.crashed; ++k) {
      const int j = std::min(K - 1, (k * K) / N);  // block of period k: floor(j N / K) <= k
      const double phi_c = c[j];
      for (int s = 0; s < S; ++s) {
        // Filter of scenario/run.hpp, semi-implicit Euler over h, then the reference.
        double acc = wn * wn * (phi_c - phi_f) - 2 * wn * phi_f_dot;
        phi_f_dot += h * acc;
        phi_f += h * phi_f_dot;
        acc = wn * wn * (phi_c - phi_f) - 2 * wn * phi_f_dot;
        AttitudeReference ref;
        ref.phi = phi_f, ref.phi_dot = phi_f_dot, ref.phi_ddot = acc, ref.z = zd;
        const NdiOutput u = ftc->compute(x, ref, h);
        double F[3], excess = 0;
        for (int i = 0; i < 3; ++i) {
          const double Fc = u.thrust_paper(i);
          excess = std::fmax(excess, std::fmax(Fc - Fmax, -Fc));
          F[i] = std::clamp(Fc, 0.0, Fmax);
        }
        // Eq. (4)-(5) with F4 = 0: tau = [l F2, l (F3 - F1), b (F1 - F2 + F3)], f = [0 0 sum F].
        Vec6 wrench;
        wrench << l * F[1], l * (F[2] - F[0]), b * (F[0] - F[1] + F[2]), 0.0, 0.0, F[0] + F[1] + F[2];
        x = rk4_step(plant, x, wrench, h);
        ++samples;
        if (!x.allFinite() || std::abs(x(kPhi)) >= kCrashAngle || std::abs(x(kTheta)) >= kCrashAngle) {
          out.crashed = true;
          break;
        }
        path += std::hypot(x(kX) - wp.x, x(kY) - wp.y) - d0;
        const double e_phi = x(kPhi) - ref.phi;
        pitch += e_phi * e_phi + x(kTheta) * x(kTheta);
        alt += (x(kZ) - zd) * (x(kZ) - zd);
        sat += excess * excess;
      }
    }
    const double M = static_cast<double>(std::max(samples, 1L));
    if (out.crashed) {
      // Graded: a later crash costs less (1e3 at the horizon's end, 2e3 at its start), so the
      // optimiser still sees a descent direction when every nearby sequence crashes.
      const double total = static_cast<double>(N) * S;
      out.final_state = x.allFinite() ? x : x0;
      out.terminal_distance_m = d0;
      out.objective = kCrashPenalty * (2.0 - static_cast<double>(samples) / total);
      return out;
    }
    out.final_state = x;
    out.terminal_distance_m = std::hypot(x(kX) - wp.x, x(kY) - wp.y);
    out.objective = (out.terminal_distance_m - d0) + opt.weight_path * path / M + opt.weight_attitude * pitch / M +
                    opt.weight_altitude * alt / M + opt.weight_saturation * sat / M;
    return out;
  }

  static double objective(unsigned, const double* c, double*, void* data) {
    auto* s = static_cast<Impl*>(data);
    ++s->evals;
    return s->predict(*s->xp, s->f, s->z_d, s->w, c).objective;
  }
};

PredictiveGovernor::PredictiveGovernor(const QuadFaultModel& model, const NdiFtcOptions& controller, double filter_wn,
                                       const PredictiveGovernorOptions& options, std::vector<Waypoint> waypoints,
                                       double switching_radius) {
  ValidateOrThrow(options, "PredictiveGovernorOptions");
  ValidateOrThrow(controller, "PredictiveGovernor.controller");
  if (!(std::isfinite(filter_wn) && filter_wn > 0))
    throw std::invalid_argument("PredictiveGovernor.filter_wn: expected finite and > 0 (rad/s), got " +
                                std::to_string(filter_wn));
  if (waypoints.empty()) throw std::invalid_argument("PredictiveGovernor.waypoints: expected >= 1 waypoint, got 0");
  if (!(std::isfinite(switching_radius) && switching_radius > 0))
    throw std::invalid_argument("PredictiveGovernor.switching_radius: expected finite and > 0 (m), got " +
                                std::to_string(switching_radius));
  QuadFaultModel m = model;
  m.yaw_offset = 0.0;  // states are in P
  Body body;
  body.mass = m.m;
  body.inertia = Vec3(m.Ix, m.Iy, m.Iz).asDiagonal();
  body.gravity = m.g;
  body.drag_translational = m.kt;
  body.drag_yaw = m.kr;
  impl_ = std::make_unique<Impl>(m, body);
  Impl& s = *impl_;
  s.controller = controller;
  s.ftc.emplace(m, controller);  // throws std::invalid_argument naming the model key
  s.wn = filter_wn;
  s.opt = options;
  s.waypoints = std::move(waypoints);
  s.switching_radius = switching_radius;
  const unsigned K = static_cast<unsigned>(options.blocks);
  // Start at the middle of the interval (no preference).
  s.seq.assign(K, 0.5 * (options.roll_min + options.roll_max));
  s.solver.emplace(solvers::NloptAlgorithm::kLnCobyla, K);
  if (!s.solver->ok()) throw std::runtime_error("PredictiveGovernor: nlopt_create failed");
  s.solver->set_lower_bounds(options.roll_min).set_upper_bounds(options.roll_max);
  s.solver->set_min_objective(&Impl::objective, &s).set_xtol_abs(options.xtol).set_maxeval(options.max_evaluations);
  s.solver->set_initial_step(0.25 * (options.roll_max - options.roll_min));
}

PredictiveGovernor::~PredictiveGovernor() = default;
PredictiveGovernor::PredictiveGovernor(PredictiveGovernor&&) noexcept = default;
PredictiveGovernor& PredictiveGovernor::operator=(PredictiveGovernor&&) noexcept = default;

int PredictiveGovernor::waypoint_index() const noexcept { return impl_->index; }
const PredictiveGovernorOptions& PredictiveGovernor::options() const noexcept { return impl_->opt; }
const std::vector<double>& PredictiveGovernor::sequence() const noexcept { return impl_->seq; }

GovernorPrediction PredictiveGovernor::predict(const State& xp, const RollFilterState& f, double z_d,
                                               const Waypoint& w, const double* c) const noexcept {
  return impl_->predict(xp, f, z_d, w, c);
}

PredictiveGovernorOutput PredictiveGovernor::step(const State& xp, const RollFilterState& f, double z_d) noexcept {
  Impl& s = *impl_;
  PredictiveGovernorOutput o;
  const int last = static_cast<int>(s.waypoints.size()) - 1;
  if (!xp.allFinite() || !std::isfinite(f.phi) || !std::isfinite(f.phi_dot) || !std::isfinite(z_d)) {
    o.status = PredictiveGovernorStatus::kInvalidState;
    o.waypoint = s.index;
    o.phi_cmd = s.seq.front();
    return o;
  }
  while (s.index < last) {
    const Waypoint& w = s.waypoints[static_cast<size_t>(s.index)];
    if (std::abs(w.x - xp(kX)) + std::abs(w.y - xp(kY)) > s.switching_radius) break;
    ++s.index;
  }
  o.waypoint = s.index;
  s.xp = &xp;
  s.f = f;
  s.z_d = z_d;
  s.w = s.waypoints[static_cast<size_t>(s.index)];
  double x[kMaxBlocks];
  const size_t K = s.seq.size();
  for (size_t i = 0; i < K; ++i) x[i] = s.seq[i];
  // Start screen: the warm start against the constant sequences roll_min, the middle and
  // roll_max (3 predictions); COBYLA starts from the best (a local method on a non-convex J).
  double best = s.predict(xp, f, z_d, s.w, x).objective;
  for (int c = 0; c < 3; ++c) {
    double y[kMaxBlocks];
    const double v = s.opt.roll_min + 0.5 * c * (s.opt.roll_max - s.opt.roll_min);
    for (size_t i = 0; i < K; ++i) y[i] = v;
    const double Jc = s.predict(xp, f, z_d, s.w, y).objective;
    if (Jc < best) {
      best = Jc;
      for (size_t i = 0; i < K; ++i) x[i] = y[i];
    }
  }
  s.evals = 4;
  double J = 0;
  const solvers::NloptCode r = s.solver->optimize(x, &J);
  o.evaluations = s.evals;
  bool finite = true;
  for (size_t i = 0; i < K; ++i) finite = finite && std::isfinite(x[i]);
  if (solvers::budget_exhausted(r)) o.status = PredictiveGovernorStatus::kMaxEvaluations;
  else if (!(static_cast<int>(r) > 0 || r == solvers::NloptCode::kRoundoffLimited) || !finite)
    o.status = PredictiveGovernorStatus::kFailed;
  if (finite)
    for (size_t i = 0; i < K; ++i) s.seq[i] = std::clamp(x[i], s.opt.roll_min, s.opt.roll_max);
  const GovernorPrediction p = s.predict(xp, f, z_d, s.w, s.seq.data());
  o.objective = p.objective;
  o.predicted_distance_m = p.terminal_distance_m;
  o.phi_cmd = s.seq.front();
  // Warm start of the next period: shift by one period (in blocks: by the fraction K / N of a
  // block; with K = N exactly one block), last value repeated.
  const int N = s.opt.horizon_steps;
  if (N > 0 && static_cast<int>(K) == N) {
    for (size_t i = 0; i + 1 < K; ++i) s.seq[i] = s.seq[i + 1];
  } else if (K > 1) {
    // Block j spans N / K periods; sample the shifted sequence at the centre of each block.
    double y[kMaxBlocks];
    for (size_t j = 0; j < K; ++j) {
      const double centre = (static_cast<double>(j) + 0.5) * N / static_cast<double>(K) + 1.0;  // in periods
      const size_t src = std::min(K - 1, static_cast<size_t>(centre * static_cast<double>(K) / N));
      y[j] = s.seq[src];
    }
    for (size_t j = 0; j < K; ++j) s.seq[j] = y[j];
  }
  return o;
}

}  // namespace ftmr
