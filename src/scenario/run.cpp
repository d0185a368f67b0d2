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

namespace ftmr {
namespace {

[[noreturn]] void bad(const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << "ScenarioRunOptions." << key << ": expected " << cond << ", got " << got;
  throw std::invalid_argument(s.str());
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

const char* to_string(ReferenceSource s) noexcept {
  switch (s) {
    case ReferenceSource::kStandaloneHover: return "standalone_hover";
    case ReferenceSource::kStandalonePosition: return "standalone_position";
    case ReferenceSource::kPlanner: return "planner";
    case ReferenceSource::kGovernor: return "governor";
  }
  return "?";
}

void ScenarioRunOptions::validate() const {
  std::string why;
  if (!controller.IsValid(&why)) throw std::invalid_argument("ScenarioRunOptions.controller." + why);
  if (!loop.IsValid(&why)) throw std::invalid_argument("ScenarioRunOptions.loop." + why);
  if (reference == ReferenceSource::kPlanner) planner.validate();
  if (reference == ReferenceSource::kGovernor) {
    governor.validate();
    if (planner.num_waypoints < 1) bad("planner.num_waypoints", ">= 1 (the governor's route)", planner.num_waypoints);
  }
  if (!(std::isfinite(governor_filter_wn) && governor_filter_wn > 0))
    bad("governor_filter_wn", "finite and > 0 (rad/s)", governor_filter_wn);
  if (!(std::isfinite(position_noise_sd) && position_noise_sd >= 0))
    bad("position_noise_sd", "finite and >= 0 (m)", position_noise_sd);
  if (!(std::isfinite(position_noise_period) && position_noise_period > 0))
    bad("position_noise_period", "finite and > 0 (s)", position_noise_period);
  if (!(std::isfinite(goal.x) && std::isfinite(goal.y))) bad("goal", "finite coordinates (m)", goal.x);
  if (!(std::isfinite(safe_zone_radius) && safe_zone_radius > 0))
    bad("safe_zone_radius", "finite and > 0 (m)", safe_zone_radius);
  if (!(std::isfinite(position_gain) && position_gain > 0))
    bad("position_gain", "finite and > 0 (rad/m)", position_gain);
  if (std::isinf(z_ref)) bad("z_ref", "finite or NaN (= z(0)) (m)", z_ref);
  if (!(std::isfinite(obstacle_inflation) && obstacle_inflation >= 0))
    bad("obstacle_inflation", "finite and >= 0 (m)", obstacle_inflation);
  if (!(stop_after_arrival >= 0)) bad("stop_after_arrival", ">= 0 (s; +inf = never)", stop_after_arrival);
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    if (!(std::isfinite(o.x_min) && std::isfinite(o.y_min) && std::isfinite(o.width) &&
          std::isfinite(o.height) && o.width > 0 && o.height > 0))
      bad("obstacles", "finite x_min, y_min and width, height > 0 (m) at index", static_cast<double>(i));
  }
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

ScenarioRunReport run_scenario(const Airframe& airframe, const State& x0, const ScenarioRunOptions& options,
                               Recorder* recorder) {
  options.validate();
  if (!x0.allFinite()) throw std::invalid_argument("x0: expected a finite state, got a non-finite entry");
  const QuadFaultModelResult qm = quad_fault_model(airframe, options.loop.failed_rotor);
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  const QuadFaultModel& model = qm.model;

  ScenarioRunReport rep;
  rep.reference = options.reference;
  const double z_ref = std::isnan(options.z_ref) ? x0(kZ) : options.z_ref;

  std::optional<Planner> planner;
  if (options.reference == ReferenceSource::kPlanner) planner.emplace(model, options.planner);  // throws

  std::optional<ReferenceGovernor> governor;
  if (options.reference == ReferenceSource::kGovernor)
    governor.emplace(model, options.governor,
                     std::vector<Waypoint>(options.planner.waypoints.begin(),
                                           options.planner.waypoints.begin() + options.planner.num_waypoints));

  Waypoint goal = options.goal;
  if ((planner || governor) && options.planner.num_waypoints > 0)
    goal = options.planner.waypoints[static_cast<size_t>(options.planner.num_waypoints - 1)];

  // Per-sample bookkeeping (the reference function is called once per sample t_k).
  const double t_eps = 1e-9 * options.loop.dt;
  double alt_abs_max = -1;
  double target_sq = 0;
  long target_n = 0;
  double min_dist = std::numeric_limits<double>::infinity();
  double last_dist = 0;
  double min_clear = std::numeric_limits<double>::infinity();
  bool first_plan_seen = false;
  bool collided = false;
  const ClosedLoopOptions loop = options.loop;

  // Position noise (piecewise constant) and the governor's command filter.
  std::mt19937_64 noise_rng(options.noise_seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Vec3 noise_xyz = Vec3::Zero();
  double next_noise_t = 0.0;
  double next_governor_t = 0.0;
  double phi_cmd = 0.0, phi_f = x0(kPhi), phi_f_dot = 0.0, last_t = 0.0;
  bool governor_started = false;
  double compute_sum = 0.0;
  using Clock = std::chrono::steady_clock;

  ReferenceFn ref_fn = [&](double t, const State& x) -> AttitudeReference {
    const State xp = state_in_paper_frame(model, x);
    State xm = xp;  // measured state seen by the reference source
    if (options.position_noise_sd > 0) {
      if (t >= next_noise_t - t_eps) {
        for (int i = 0; i < 3; ++i) noise_xyz(i) = options.position_noise_sd * noise(noise_rng);
        next_noise_t += options.position_noise_period;
        while (next_noise_t <= t + t_eps) next_noise_t += options.position_noise_period;
      }
      xm(kX) += noise_xyz(0);
      xm(kY) += noise_xyz(1);
      xm(kZ) += noise_xyz(2);
    }
    AttitudeReference ref;
    switch (options.reference) {
      case ReferenceSource::kStandaloneHover:
        ref.z = z_ref;
        break;
      case ReferenceSource::kStandalonePosition: {
        // docs/authors-code.md A9: phi_d = K[(x_d - x) sin psi - (y_d - y) cos psi],
        // theta_d = K[(x_d - x) cos psi + (y_d - y) sin psi].
        const double ex = goal.x - xm(kX), ey = goal.y - xm(kY);
        const double s = std::sin(xm(kPsi)), c = std::cos(xm(kPsi));
        ref.phi = options.position_gain * (ex * s - ey * c);
        ref.theta = options.position_gain * (ex * c + ey * s);
        ref.z = z_ref;
        break;
      }
      case ReferenceSource::kPlanner: {
        const auto c0 = Clock::now();
        const PlannerOutput out = planner->step(t, xm);
        const double dt_c = std::chrono::duration<double>(Clock::now() - c0).count();
        ++rep.compute_calls;
        compute_sum += dt_c;
        rep.compute_time_max_s = std::fmax(rep.compute_time_max_s, dt_c);
        ref = out.ref;
        if (out.status != PlanStatus::kOk) ++rep.planner_infeasible_samples;
        if (!first_plan_seen) {
          first_plan_seen = true;
          rep.initial_asmp_horizon_s = planner->asmp().T;
          rep.initial_asmp_certified = asmp_feasibility(model, planner->asmp(), xm(kR)).status == PlanStatus::kOk;
        }
        break;
      }
      case ReferenceSource::kGovernor: {
        if (t >= next_governor_t - t_eps) {
          const auto c0 = Clock::now();
          const GovernorOutput g = governor->step(xm, z_ref);
          const double dt_c = std::chrono::duration<double>(Clock::now() - c0).count();
          ++rep.compute_calls;
          compute_sum += dt_c;
          rep.compute_time_max_s = std::fmax(rep.compute_time_max_s, dt_c);
          if (g.status != GovernorStatus::kOk) ++rep.governor_failed_solves;
          phi_cmd = g.phi_cmd;
          next_governor_t += options.governor.period;
          while (next_governor_t <= t + t_eps) next_governor_t += options.governor.period;
        }
        // Second-order filter (semi-implicit Euler over the time since the last sample).
        const double wn = options.governor_filter_wn;
        const double h = governor_started ? t - last_t : 0.0;
        governor_started = true;
        last_t = t;
        double acc = wn * wn * (phi_cmd - phi_f) - 2 * wn * phi_f_dot;
        if (h > 0) {
          phi_f_dot += h * acc;
          phi_f += h * phi_f_dot;
          acc = wn * wn * (phi_cmd - phi_f) - 2 * wn * phi_f_dot;
        }
        ref.phi = phi_f;
        ref.phi_dot = phi_f_dot;
        ref.phi_ddot = acc;
        ref.z = z_ref;
        break;
      }
    }
    const bool in_window = t >= loop.metrics_start - t_eps && t <= loop.metrics_end + t_eps;
    if (in_window) {
      double phi_t = 0, theta_t = 0;
      if (options.reference == ReferenceSource::kPlanner) phi_t = options.planner.phi_pe;
      if (options.reference == ReferenceSource::kStandalonePosition) phi_t = ref.phi, theta_t = ref.theta;
      const double a = phi_t - xp(kPhi), b = theta_t - xp(kTheta);
      target_sq += a * a + b * b;
      ++target_n;
      const double ez = ref.z - xp(kZ);
      if (std::abs(ez) > alt_abs_max) {
        alt_abs_max = std::abs(ez);
        rep.alt_err_signed_m = ez;
      }
    }
    if (options.track_goal) {
      const double d = std::hypot(goal.x - xp(kX), goal.y - xp(kY));
      last_dist = d;
      min_dist = std::fmin(min_dist, d);
      if (d <= options.safe_zone_radius && !rep.arrival_time_s) rep.arrival_time_s = t;
    }
    if (!options.obstacles.empty()) {
      for (size_t i = 0; i < options.obstacles.size(); ++i) {
        const Obstacle& o = options.obstacles[i];
        min_clear = std::fmin(min_clear, rect_distance(o, xp(kX), xp(kY)));
        if (!collided && point_in_obstacle(o, xp(kX), xp(kY), options.obstacle_inflation)) {
          collided = true;
          rep.collided = true;
          rep.collision_time_s = t;
          rep.collision_obstacle = static_cast<int>(i);
        }
      }
    }
    return ref;
  };

  // Early stop at the sample where the bookkeeping above (run by ref_fn for the same sample)
  // records the first collision, or stop_after_arrival after the arrival (nearest step).
  ClosedLoopHooks hooks;
  hooks.recorder = recorder;
  const bool stop_arrival = options.track_goal && std::isfinite(options.stop_after_arrival);
  if (options.stop_on_collision || stop_arrival) {
    hooks.stop = [&](double t, const State&) {
      if (options.stop_on_collision && collided) return true;
      return stop_arrival && rep.arrival_time_s &&
             t >= *rep.arrival_time_s + options.stop_after_arrival - 0.5 * loop.dt;
    };
  }
  rep.loop = run_closed_loop(airframe, options.controller, x0, ref_fn, loop, hooks);
  rep.final_distance_m = options.track_goal ? last_dist : 0.0;
  rep.min_distance_m = options.track_goal ? min_dist : 0.0;
  rep.inside_at_end = options.track_goal && last_dist <= options.safe_zone_radius;
  rep.min_clearance_m = options.obstacles.empty() ? 0.0 : min_clear;
  if (planner) {
    rep.planner_replans = planner->replan_count();
    rep.final_phase = planner->phase();
  }
  rep.compute_time_mean_s = rep.compute_calls > 0 ? compute_sum / static_cast<double>(rep.compute_calls) : 0.0;
  if (alt_abs_max < 0) rep.alt_err_signed_m = 0;
  rep.rmse_target_rad = target_n > 0 ? std::sqrt(target_sq / static_cast<double>(target_n)) : 0.0;
  return rep;
}

}  // namespace ftmr
