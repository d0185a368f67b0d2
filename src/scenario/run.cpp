#include "ftmr/scenario/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "ftmr/sim/dynamics.hpp"
#include "ftmr/sim/recorder.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

bool bad(std::string* why, const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << key << ": expected " << cond << ", got " << got;
  return InvalidBecause(why, s.str());
}

/// Distance (m) from (x, y) to the rectangle o (0 inside).
double rect_distance(const Obstacle& o, double x, double y) noexcept {
  const double dx = std::fmax(0.0, std::fmax(o.x_min - x, x - (o.x_min + o.width)));
  const double dy = std::fmax(0.0, std::fmax(o.y_min - y, y - (o.y_min + o.height)));
  return std::hypot(dx, dy);
}

}  // namespace

bool point_in_obstacle(const Obstacle& o, double x, double y, double inflation) noexcept {
  return x >= o.x_min - inflation && x <= o.x_min + o.width + inflation && y >= o.y_min - inflation &&
         y <= o.y_min + o.height + inflation;
}

const char* to_string(GovernorVariant v) noexcept {
  return v == GovernorVariant::kPredictive ? "predictive" : "one_step";
}

const char* to_string(ReferenceSource s) noexcept {
  switch (s) {
    case ReferenceSource::kStandaloneHover: return "standalone_hover";
    case ReferenceSource::kStandalonePosition: return "standalone_position";
    case ReferenceSource::kPlanner: return "planner";
    case ReferenceSource::kGovernor: return "governor";
  }
  return "?";
}

bool ScenarioRunOptions::IsValid(std::string* why) const {
  if (!IsMemberValid(controller, "controller", why)) return false;
  if (!IsMemberValid(loop, "loop", why)) return false;
  if (!IsMemberValid(planner, "planner", why)) return false;  // the route of every source
  if (reference == ReferenceSource::kGovernor) {
    if (governor.variant == GovernorVariant::kOneStep && !IsMemberValid(governor.options, "governor.options", why))
      return false;
    if (governor.variant == GovernorVariant::kPredictive &&
        !IsMemberValid(governor.predictive, "governor.predictive", why))
      return false;
    if (!has_route()) return bad(why, "planner.num_waypoints", ">= 1 (the governor's route)", planner.num_waypoints);
  }
  if (reference == ReferenceSource::kStandalonePosition && !has_route())
    return bad(why, "planner.num_waypoints", ">= 1 (the position law's goal)", planner.num_waypoints);
  if (!(std::isfinite(governor.filter_wn) && governor.filter_wn > 0))
    return bad(why, "governor.filter_wn", "finite and > 0 (rad/s)", governor.filter_wn);
  if (!(std::isfinite(noise.sd) && noise.sd >= 0)) return bad(why, "noise.sd", "finite and >= 0 (m)", noise.sd);
  if (!(std::isfinite(noise.period) && noise.period > 0)) return bad(why, "noise.period", "finite and > 0 (s)", noise.period);
  if (!(std::isfinite(position_gain) && position_gain > 0))
    return bad(why, "position_gain", "finite and > 0 (rad/m)", position_gain);
  if (z_ref && !std::isfinite(*z_ref)) return bad(why, "z_ref", "finite (m; unset = z(0))", *z_ref);
  if (!(std::isfinite(field.inflation) && field.inflation >= 0))
    return bad(why, "field.inflation", "finite and >= 0 (m)", field.inflation);
  if (!(stop.after_arrival >= 0)) return bad(why, "stop.after_arrival", ">= 0 (s; +inf = never)", stop.after_arrival);
  if (!(std::isfinite(stop.pe_hold.attitude_tolerance) && stop.pe_hold.attitude_tolerance > 0))
    return bad(why, "stop.pe_hold.attitude_tolerance", "finite and > 0 (rad)", stop.pe_hold.attitude_tolerance);
  if (!(std::isfinite(stop.pe_hold.rate_fraction) && stop.pe_hold.rate_fraction > 0))
    return bad(why, "stop.pe_hold.rate_fraction", "finite and > 0 (of |psi_dot_PE|)", stop.pe_hold.rate_fraction);
  if (!(std::isfinite(stop.pe_hold.vz_tolerance) && stop.pe_hold.vz_tolerance > 0))
    return bad(why, "stop.pe_hold.vz_tolerance", "finite and > 0 (m/s)", stop.pe_hold.vz_tolerance);
  if (!(std::isfinite(stop.pe_hold.periods) && stop.pe_hold.periods >= 0))
    return bad(why, "stop.pe_hold.periods", "finite and >= 0 (PE periods)", stop.pe_hold.periods);
  for (size_t i = 0; i < field.obstacles.size(); ++i) {
    const Obstacle& o = field.obstacles[i];
    if (!(std::isfinite(o.x_min) && std::isfinite(o.y_min) && std::isfinite(o.width) &&
          std::isfinite(o.height) && o.width > 0 && o.height > 0))
      return bad(why, "field.obstacles", "finite x_min, y_min and width, height > 0 (m) at index", static_cast<double>(i));
  }
  return true;
}

State state_in_paper_frame(const QuadFaultModel& model, const State& x) noexcept {
  if (model.yaw_offset == 0.0) return x;
  const PaperFrameState X = to_paper_frame(model, x);
  State y = x;
  y(kPhi) = X.phi;
  y(kTheta) = X.theta;
  y(kPsi) = X.psi;
  y(kP) = X.p;
  y(kQ) = X.q;
  y(kR) = X.r;
  return y;
}

State fault_state(const QuadFaultModel& model, double phi0, double theta0, double z0) noexcept {
  State x = State::Zero();
  x(kZ) = z0;
  // R_WB = R_WP Rz(-yaw_offset) (P = B rotated by yaw_offset about z, R_BP = Rz(yaw_offset)).
  const Mat3 R_WP = rotation_WB(phi0, theta0, 0.0);
  const Mat3 R_WB = R_WP * Eigen::AngleAxisd(-model.yaw_offset, Vec3::UnitZ()).toRotationMatrix();
  // ZYX Euler angles of R_WB (eq. (1)).
  x(kTheta) = -std::asin(std::clamp(R_WB(2, 0), -1.0, 1.0));
  x(kPhi) = std::atan2(R_WB(2, 1), R_WB(2, 2));
  x(kPsi) = std::atan2(R_WB(1, 0), R_WB(0, 0));
  return x;
}

namespace {

using Clock = std::chrono::steady_clock;

/// The reference source of a run: position noise on the measured state, then the stand-alone
/// law, the Planner or the governor (with its roll-command filter). Times the planner /
/// governor calls. Called once per sample with the state in the paper frame P.
class ReferenceSourceRun {
 public:
  ReferenceSourceRun(const QuadFaultModel& model, const ScenarioRunOptions& o, const State& x0, double z_ref,
                     ScenarioRunReport& rep)
      : model_(model), o_(o), rep_(rep), z_ref_(z_ref), t_eps_(1e-9 * o.loop.dt), noise_rng_(o.noise.seed),
        phi_f_(x0(kPhi)) {
    if (o.reference == ReferenceSource::kPlanner) planner_.emplace(model, o.planner);  // throws
    if (o.reference == ReferenceSource::kGovernor) {
      std::vector<Waypoint> route(o.planner.waypoints.begin(), o.planner.waypoints.begin() + o.planner.num_waypoints);
      if (o.governor.variant == GovernorVariant::kPredictive)
        predictive_.emplace(model, o.controller, o.governor.filter_wn, o.governor.predictive, std::move(route),
                            o.planner.switching_radius);
      else
        governor_.emplace(model, o.governor.options, std::move(route), o.planner.switching_radius);
    }
  }

  AttitudeReference operator()(double t, const State& xp) {
    State xm = xp;  // measured state seen by the reference source
    if (o_.noise.sd > 0) {
      if (t >= next_noise_t_ - t_eps_) {
        for (int i = 0; i < 3; ++i) noise_xyz_(i) = o_.noise.sd * noise_(noise_rng_);
        next_noise_t_ += o_.noise.period;
        while (next_noise_t_ <= t + t_eps_) next_noise_t_ += o_.noise.period;
      }
      xm(kX) += noise_xyz_(0);
      xm(kY) += noise_xyz_(1);
      xm(kZ) += noise_xyz_(2);
    }
    AttitudeReference ref;
    switch (o_.reference) {
      case ReferenceSource::kStandaloneHover:
        ref.z = z_ref_;
        break;
      case ReferenceSource::kStandalonePosition: {
        // docs/authors-code.md A9: phi_d = K[(x_d - x) sin psi - (y_d - y) cos psi],
        // theta_d = K[(x_d - x) cos psi + (y_d - y) sin psi].
        const Waypoint& goal = o_.planner.waypoints[static_cast<size_t>(o_.planner.num_waypoints - 1)];
        const double ex = goal.x - xm(kX), ey = goal.y - xm(kY);
        const double s = std::sin(xm(kPsi)), c = std::cos(xm(kPsi));
        ref.phi = o_.position_gain * (ex * s - ey * c);
        ref.theta = o_.position_gain * (ex * c + ey * s);
        ref.z = z_ref_;
        break;
      }
      case ReferenceSource::kPlanner: {
        const auto c0 = Clock::now();
        const PlannerOutput out = planner_->step(t, xm);
        timed(std::chrono::duration<double>(Clock::now() - c0).count());
        ref = out.ref;
        if (out.status != PlanStatus::kOk) ++rep_.planner_infeasible_samples;
        if (!first_plan_seen_) {
          first_plan_seen_ = true;
          rep_.initial_asmp_horizon_s = planner_->asmp().T;
          rep_.initial_asmp_certified = asmp_feasibility(model_, planner_->asmp(), xm(kR)).status == PlanStatus::kOk;
        }
        break;
      }
      case ReferenceSource::kGovernor: {
        if (t >= next_governor_t_ - t_eps_) {
          const double period = o_.governor.period();
          if (predictive_) {
            const RollFilterState fs{phi_f_, phi_f_dot_};
            const auto c0 = Clock::now();
            const PredictiveGovernorOutput g = predictive_->step(xm, fs, z_ref_);
            timed(std::chrono::duration<double>(Clock::now() - c0).count());
            // An exhausted evaluation budget is the predictive governor's normal end (its
            // max_evaluations bounds the time per period); only a failed solve counts.
            if (g.status == PredictiveGovernorStatus::kFailed || g.status == PredictiveGovernorStatus::kInvalidState)
              ++rep_.governor_failed_solves;
            phi_cmd_ = g.phi_cmd;
          } else {
            const auto c0 = Clock::now();
            const GovernorOutput g = governor_->step(xm, z_ref_);
            timed(std::chrono::duration<double>(Clock::now() - c0).count());
            if (g.status != GovernorStatus::kOk) ++rep_.governor_failed_solves;
            phi_cmd_ = g.phi_cmd;
          }
          next_governor_t_ += period;
          while (next_governor_t_ <= t + t_eps_) next_governor_t_ += period;
        }
        // Second-order filter (semi-implicit Euler over the time since the last sample).
        const double wn = o_.governor.filter_wn;
        const double h = governor_started_ ? t - last_t_ : 0.0;
        governor_started_ = true;
        last_t_ = t;
        double acc = wn * wn * (phi_cmd_ - phi_f_) - 2 * wn * phi_f_dot_;
        if (h > 0) {
          phi_f_dot_ += h * acc;
          phi_f_ += h * phi_f_dot_;
          acc = wn * wn * (phi_cmd_ - phi_f_) - 2 * wn * phi_f_dot_;
        }
        ref.phi = phi_f_;
        ref.phi_dot = phi_f_dot_;
        ref.phi_ddot = acc;
        ref.z = z_ref_;
        break;
      }
    }
    return ref;
  }

  /// True if the reference of the last sample is the fixed attitude target of PeHoldStop: the
  /// planner's final hold at phi_PE (PlannerPhase::kArrived: after the ASMP without a route, or
  /// in the safe zone; the PE hold before a PSMP leg is not final), or the stand-alone hover.
  bool at_target() const noexcept {
    if (o_.reference == ReferenceSource::kStandaloneHover) return true;
    return o_.reference == ReferenceSource::kPlanner && planner_ && planner_->phase() == PlannerPhase::kArrived;
  }

  /// Planner figures and the mean computation time, at the end of the run.
  void finish() {
    if (planner_) {
      rep_.planner_replans = planner_->replan_count();
      rep_.final_phase = planner_->phase();
    }
    rep_.compute_time_mean_s = rep_.compute_calls > 0 ? compute_sum_ / static_cast<double>(rep_.compute_calls) : 0.0;
  }

 private:
  void timed(double dt_c) {
    ++rep_.compute_calls;
    compute_sum_ += dt_c;
    rep_.compute_time_max_s = std::fmax(rep_.compute_time_max_s, dt_c);
  }

  const QuadFaultModel& model_;
  const ScenarioRunOptions& o_;
  ScenarioRunReport& rep_;
  const double z_ref_, t_eps_;
  std::optional<Planner> planner_;
  std::optional<ReferenceGovernor> governor_;
  std::optional<PredictiveGovernor> predictive_;
  bool first_plan_seen_ = false;
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  Vec3 noise_xyz_ = Vec3::Zero();
  double next_noise_t_ = 0.0, next_governor_t_ = 0.0;
  double phi_cmd_ = 0.0, phi_f_, phi_f_dot_ = 0.0, last_t_ = 0.0;
  bool governor_started_ = false;
  double compute_sum_ = 0.0;
};

/// The scenario metrics of a run (file comment of run.hpp): target RMSE and altitude error in
/// the metrics window, goal distance and arrival, obstacle clearance and collisions. Sees every
/// sample (t_k, x_k in P, reference at t_k); writes into the report.
class RunBookkeeping {
 public:
  RunBookkeeping(const ScenarioRunOptions& o, ScenarioRunReport& rep) : o_(o), rep_(rep), t_eps_(1e-9 * o.loop.dt) {
    if (o.has_route()) goal_ = o.planner.waypoints[static_cast<size_t>(o.planner.num_waypoints - 1)];
  }

  void observe(double t, const State& xp, const AttitudeReference& ref) {
    const bool in_window = t >= o_.loop.metrics_start - t_eps_ && t <= o_.loop.metrics_end + t_eps_;
    if (in_window) {
      double phi_t = 0, theta_t = 0;
      if (o_.reference == ReferenceSource::kPlanner) phi_t = o_.planner.phi_pe;
      if (o_.reference == ReferenceSource::kStandalonePosition) phi_t = ref.phi, theta_t = ref.theta;
      const double a = phi_t - xp(kPhi), b = theta_t - xp(kTheta);
      target_sq_ += a * a + b * b;
      ++target_n_;
      const double ez = ref.z - xp(kZ);
      if (std::abs(ez) > alt_abs_max_) {
        alt_abs_max_ = std::abs(ez);
        rep_.alt_err_signed_m = ez;
      }
    }
    if (o_.has_route()) {
      const double d = std::hypot(goal_.x - xp(kX), goal_.y - xp(kY));
      last_dist_ = d;
      min_dist_ = std::fmin(min_dist_, d);
      if (d <= o_.planner.safe_zone_radius && !rep_.arrival_time_s) rep_.arrival_time_s = t;
    }
    for (size_t i = 0; i < o_.field.obstacles.size(); ++i) {
      const Obstacle& ob = o_.field.obstacles[i];
      min_clear_ = std::fmin(min_clear_, rect_distance(ob, xp(kX), xp(kY)));
      if (!rep_.collided && point_in_obstacle(ob, xp(kX), xp(kY), o_.field.inflation)) {
        rep_.collided = true;
        rep_.collision_time_s = t;
        rep_.collision_obstacle = static_cast<int>(i);
      }
    }
  }

  /// The early stops of RunStops at sample t (after observe() of the same sample).
  bool stop(double t) const {
    if (o_.stop.on_collision && rep_.collided) return true;
    return o_.has_route() && std::isfinite(o_.stop.after_arrival) && rep_.arrival_time_s &&
           t >= *rep_.arrival_time_s + o_.stop.after_arrival - 0.5 * o_.loop.dt;
  }
  bool needs_stop_hook() const {
    return o_.stop.on_collision || (o_.has_route() && std::isfinite(o_.stop.after_arrival));
  }

  void finish() {
    rep_.final_distance_m = o_.has_route() ? last_dist_ : 0.0;
    rep_.min_distance_m = o_.has_route() ? min_dist_ : 0.0;
    rep_.inside_at_end = o_.has_route() && last_dist_ <= o_.planner.safe_zone_radius;
    rep_.min_clearance_m = o_.field.obstacles.empty() ? 0.0 : min_clear_;
    if (alt_abs_max_ < 0) rep_.alt_err_signed_m = 0;
    rep_.rmse_target_rad = target_n_ > 0 ? std::sqrt(target_sq_ / static_cast<double>(target_n_)) : 0.0;
  }

 private:
  const ScenarioRunOptions& o_;
  ScenarioRunReport& rep_;
  const double t_eps_;
  Waypoint goal_;
  double alt_abs_max_ = -1;
  double target_sq_ = 0;
  long target_n_ = 0;
  double min_dist_ = std::numeric_limits<double>::infinity();
  double last_dist_ = 0;
  double min_clear_ = std::numeric_limits<double>::infinity();
};

/// PeHoldStop (run.hpp): the hold of the PE of the run's attitude target, sample by sample.
class PeHold {
 public:
  PeHold(const QuadFaultModel& model, const ScenarioRunOptions& o, ScenarioRunReport& rep)
      : h_(o.stop.pe_hold), rep_(rep), half_dt_(0.5 * o.loop.dt) {
    if (!h_.enabled) return;
    if (o.reference != ReferenceSource::kPlanner && o.reference != ReferenceSource::kStandaloneHover) return;
    phi_t_ = o.reference == ReferenceSource::kPlanner ? o.planner.phi_pe : 0.0;
    const PeriodicEquilibrium pe = periodic_equilibrium(model, phi_t_);
    if (!pe || !(pe.period > 0) || !std::isfinite(pe.period)) return;
    q_t_ = pe.q;
    r_t_ = pe.r;
    rate_tol_ = h_.rate_fraction * std::abs(pe.psi_dot);
    hold_s_ = h_.periods * pe.period;
    active_ = true;
  }

  bool active() const noexcept { return active_; }

  /// Sample t (state in P); at_target: the reference is the target's (ReferenceSourceRun).
  void observe(double t, const State& xp, bool at_target) noexcept {
    if (!active_) return;
    const bool holds = at_target && std::abs(xp(kPhi) - phi_t_) + std::abs(xp(kTheta)) <= h_.attitude_tolerance &&
                       std::abs(xp(kP)) + std::abs(xp(kQ) - q_t_) + std::abs(xp(kR) - r_t_) <= rate_tol_ &&
                       std::abs(xp(kVz)) <= h_.vz_tolerance;
    if (!holds) {
      since_.reset();
      done_ = false;
      return;
    }
    if (!since_) since_ = t;
    done_ = t - *since_ >= hold_s_ - half_dt_;
  }

  /// True once the hold is long enough (after observe() of the same sample); records it.
  bool stop() {
    if (!done_) return false;
    rep_.pe_hold_stop = true;
    rep_.pe_hold_since_s = since_;
    return true;
  }

 private:
  const PeHoldStop& h_;
  ScenarioRunReport& rep_;
  const double half_dt_;
  bool active_ = false, done_ = false;
  double phi_t_ = 0, q_t_ = 0, r_t_ = 0, rate_tol_ = 0, hold_s_ = 0;
  std::optional<double> since_;
};

}  // namespace

ScenarioRunReport simulate_run(const Airframe& airframe, const State& x0, const ScenarioRunOptions& options,
                               Recorder* recorder) {
  ValidateOrThrow(options, "ScenarioRunOptions");
  return simulate_run(airframe, quad_fault_model(airframe, options.loop.failed_rotor), x0, options, recorder);
}

ScenarioRunReport simulate_run(const Airframe& airframe, const QuadFaultModelResult& qm, const State& x0,
                               const ScenarioRunOptions& options, Recorder* recorder) {
  ValidateOrThrow(options, "ScenarioRunOptions");
  if (!x0.allFinite()) throw std::invalid_argument("x0: expected a finite state, got a non-finite entry");
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  // The onboard software's model: the planner and the FTC use loop.controller_model when set
  // (model mismatch: the plant is always `airframe`), the airframe's own model otherwise.
  const QuadFaultModel& model = options.loop.controller_model ? *options.loop.controller_model : qm.model;

  ScenarioRunReport rep;
  rep.reference = options.reference;
  const double z_ref = options.z_ref.value_or(x0(kZ));
  ReferenceSourceRun source(model, options, x0, z_ref, rep);
  RunBookkeeping book(options, rep);
  PeHold hold(model, options, rep);
  // All see every sample t_k (the closed loop calls the reference once per sample).
  const ReferenceFn ref_fn = [&](double t, const State& x) {
    const State xp = state_in_paper_frame(model, x);
    const AttitudeReference ref = source(t, xp);
    book.observe(t, xp, ref);
    hold.observe(t, xp, source.at_target());
    return ref;
  };
  ClosedLoopHooks hooks;
  hooks.recorder = recorder;
  // Early stop at the sample where the bookkeeping records the first collision, or
  // stop.after_arrival after the arrival (nearest step), or once the PE of the target is held.
  const bool book_stops = book.needs_stop_hook();
  if (book_stops || hold.active())
    hooks.stop = [&, book_stops](double t, const State&) { return (book_stops && book.stop(t)) || hold.stop(); };
  rep.loop = run_closed_loop(airframe, qm, options.controller, x0, ref_fn, options.loop, hooks);
  source.finish();
  book.finish();
  return rep;
}

}  // namespace ftmr
