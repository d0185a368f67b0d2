#include "ftmr/planner/planner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include "ftmr/core/constants.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {


double wrap_pi(double x) noexcept {
  x = std::fmod(x + kPi, 2 * kPi);
  if (x < 0) x += 2 * kPi;
  return x - kPi;
}

bool bad(std::string* why, const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << key << ": expected " << cond << ", got " << got;
  return InvalidBecause(why, s.str());
}

}  // namespace

const char* to_string(PlannerPhase p) noexcept {
  switch (p) {
    case PlannerPhase::kIdle: return "idle";
    case PlannerPhase::kAsmp: return "asmp";
    case PlannerPhase::kPeHold: return "pe_hold";
    case PlannerPhase::kPsmp: return "psmp";
    case PlannerPhase::kArrived: return "arrived";
  }
  return "unknown";
}

bool PlannerOptions::IsValid(std::string* why) const {
  auto fin = [](double v) { return std::isfinite(v); };
  if (!fin(phi_pe) || !(std::abs(phi_pe) < 0.5 * kPi)) return bad(why, "phi_pe", "finite |phi_pe| < pi/2", phi_pe);
  if (asmp_horizon && !(fin(*asmp_horizon) && *asmp_horizon > 0))
    return bad(why, "asmp_horizon", "finite and > 0 (s; std::nullopt = minimal certified)", *asmp_horizon);
  if (!fin(asmp_horizon_fallback) || !(asmp_horizon_fallback > 0))
    return bad(why, "asmp_horizon_fallback", "> 0", asmp_horizon_fallback);
  const HorizonSearch& h = horizon_search;
  if (!(h.T_min > 0)) return bad(why, "horizon_search.T_min", "> 0", h.T_min);
  if (!(h.T_max > h.T_min) || !fin(h.T_max)) return bad(why, "horizon_search.T_max", "finite > T_min", h.T_max);
  if (h.grid < 2) return bad(why, "horizon_search.grid", ">= 2", h.grid);
  if (!(h.tol > 0)) return bad(why, "horizon_search.tol", "> 0", h.tol);
  if (num_waypoints < 0 || num_waypoints > kMaxWaypoints)
    return bad(why, "num_waypoints", "0 <= n <= 32", num_waypoints);
  for (int i = 0; i < num_waypoints; ++i)
    if (!fin(waypoints[static_cast<size_t>(i)].x) || !fin(waypoints[static_cast<size_t>(i)].y))
      return bad(why, "waypoints", "finite coordinates", static_cast<double>(i));
  if (!fin(safe_zone_radius) || !(safe_zone_radius > 0)) return bad(why, "safe_zone_radius", "> 0", safe_zone_radius);
  if (!fin(switching_radius) || !(switching_radius > 0)) return bad(why, "switching_radius", "> 0", switching_radius);
  if (!fin(hold_time) || !(hold_time >= 0)) return bad(why, "hold_time", ">= 0", hold_time);
  if (!fin(eps_attitude) || !(eps_attitude > 0)) return bad(why, "eps_attitude", "> 0", eps_attitude);
  if (!fin(eps_pe) || !(eps_pe > 0)) return bad(why, "eps_pe", "> 0", eps_pe);
  if (!fin(eps_position) || !(eps_position > 0)) return bad(why, "eps_position", "> 0", eps_position);
  if (!fin(min_replan_interval) || !(min_replan_interval >= 0))
    return bad(why, "min_replan_interval", ">= 0", min_replan_interval);
  if (!(amplitude_fraction > 0 && amplitude_fraction <= 1))
    return bad(why, "amplitude_fraction", "0 < fraction <= 1", amplitude_fraction);
  if (!(max_amplitude > 0)) return bad(why, "max_amplitude", "> 0 rad (+inf = none)", max_amplitude);
  if (!fin(psmp_fixed_amplitude) || !(psmp_fixed_amplitude >= 0 && psmp_fixed_amplitude < 0.5 * kPi))
    return bad(why, "psmp_fixed_amplitude", "0 <= a < pi/2 (rad; 0 = design by (34)-(35))", psmp_fixed_amplitude);
  if (!fin(psmp_frequency_factor) || !(psmp_frequency_factor >= 0.5 && psmp_frequency_factor <= 2))
    return bad(why, "psmp_frequency_factor", "0.5 <= factor <= 2 (1 = eq. (34))", psmp_frequency_factor);
  if (!fin(psmp_leg_time)) return bad(why, "psmp_leg_time", "finite (<= 0 = fastest)", psmp_leg_time);
  if (!fin(heading_tolerance) || !(heading_tolerance >= 0 && heading_tolerance < kPi))
    return bad(why, "heading_tolerance", "0 <= tol < pi", heading_tolerance);
  if (!fin(lookahead_distance) || !(lookahead_distance >= 0))
    return bad(why, "lookahead_distance", "finite >= 0", lookahead_distance);
  return true;
}

Planner::Planner(const QuadFaultModel& model, const PlannerOptions& options) : q_(model), opt_(options) {
  ValidateOrThrow(opt_, "PlannerOptions");
  pe_ = periodic_equilibrium(q_, opt_.phi_pe);
  if (!pe_) {
    std::ostringstream s;
    s << "PlannerOptions.phi_pe: expected a feasible periodic equilibrium, got " << opt_.phi_pe
      << " rad (" << pe_.message << ")";
    throw std::invalid_argument(s.str());
  }
  if (opt_.num_waypoints > 0 && !(q_.kt > 0))
    throw std::invalid_argument("QuadFaultModel.kt: expected > 0 for PSMP legs (eq. (34)), got 0");
  psmp_free_ = psmp_free_amplitude(q_, pe_, opt_.amplitude_fraction);  // a planner constant
}

void Planner::reset() noexcept {
  phase_ = PlannerPhase::kIdle;
  wp_ = 0;
  replans_ = 0;
  last_replan_ = -1e300;
  route_started_ = false;
  wp_min_dist_ = 1e300;
}

double Planner::goal_distance(const State& x) const noexcept {
  const Waypoint& g = opt_.waypoints[static_cast<size_t>(opt_.num_waypoints - 1)];
  return std::hypot(g.x - x(kX), g.y - x(kY));
}

PlanReport Planner::replan(double t, const State& x, double phi_ddot0) noexcept {
  PlanReport rep;
  if (phase_ == PlannerPhase::kIdle) z_d_ = x(kZ);
  RollInitial in;
  in.phi = x(kPhi);
  // Eq. (2): phi_dot = p + (q sin(phi) + r cos(phi)) tan(theta).
  in.phi_dot = x(kP) + (x(kQ) * std::sin(x(kPhi)) + x(kR) * std::cos(x(kPhi))) * std::tan(x(kTheta));
  in.phi_ddot = std::isfinite(phi_ddot0) ? phi_ddot0 : 0.0;
  double T = opt_.asmp_horizon.value_or(0.0);
  const char* msg = "";
  bool have_feas = false;
  if (!opt_.asmp_horizon) {
    const AsmpHorizon h = minimal_certified_horizon(q_, t, in, opt_.phi_pe, x(kR), opt_.horizon_search);
    if (h) {
      T = h.T;
      feas_ = h.feasibility;  // the certificate at T, already evaluated by the search
      have_feas = true;
    } else {
      T = opt_.asmp_horizon_fallback;
      msg = "no certified ASMP horizon: fallback horizon used";
    }
  }
  asmp_ = make_asmp(t, T, in, opt_.phi_pe);
  if (!have_feas) feas_ = asmp_feasibility(q_, asmp_, x(kR));
  certified_ = static_cast<bool>(feas_);
  if (!certified_ && *msg == '\0') msg = feas_.message;
  phase_ = PlannerPhase::kAsmp;
  last_replan_ = t;
  ++replans_;
  rep.pe = pe_;
  rep.asmp = asmp_;
  rep.feasibility = feas_;
  if (opt_.num_waypoints > 0) {
    const Waypoint& w = opt_.waypoints[static_cast<size_t>(wp_)];
    // Prospective leg: yaw extrapolated at psi_dot_PE from the ASMP end (F.1).
    const double t_start = t + T + opt_.hold_time;
    rep.psmp = design_psmp(q_, pe_, t, x(kX), x(kY), x(kPsi), w.x, w.y, t_start, opt_.psmp_leg_time,
                           opt_.amplitude_fraction, opt_.max_amplitude, opt_.psmp_fixed_amplitude,
                           opt_.psmp_frequency_factor, &psmp_free_);
  }
  rep.status = certified_ ? PlanStatus::kOk : PlanStatus::kInfeasible;
  rep.message = msg;
  return rep;
}

bool Planner::design_leg(double t, const State& x) noexcept {
  const Waypoint& w = opt_.waypoints[static_cast<size_t>(wp_)];
  if (!route_started_) {
    seg_x0_ = x(kX);
    seg_y0_ = x(kY);
    route_started_ = true;
  }
  // Aim point: look-ahead L along the segment S0 -> W from the projection of the position,
  // clamped at W; the design point keeps the distance |W - x| (for (34)) in the aim direction.
  double ax = w.x, ay = w.y;
  const double dwx = w.x - x(kX), dwy = w.y - x(kY), dw = std::hypot(dwx, dwy);
  const double sx = w.x - seg_x0_, sy = w.y - seg_y0_, sl = std::hypot(sx, sy);
  if (opt_.lookahead_distance > 0 && sl > 1e-9 && dw > 1e-9) {
    const double ux = sx / sl, uy = sy / sl;
    const double along = (x(kX) - seg_x0_) * ux + (x(kY) - seg_y0_) * uy;
    const double s = std::min(std::max(along, 0.0) + opt_.lookahead_distance, sl);
    const double tx = seg_x0_ + s * ux - x(kX), ty = seg_y0_ + s * uy - x(kY), tl = std::hypot(tx, ty);
    if (tl > 1e-9) {
      ax = x(kX) + dw * tx / tl;
      ay = x(kY) + dw * ty / tl;
    }
  }
  // Final leg: duration >= m / k_t, so the (F.7) mean speed is <= (k_t/m) d and the drag coast
  // after stopping (speed * m / k_t <= d) ends near the goal instead of overshooting it.
  double leg_time = opt_.psmp_leg_time;
  if (wp_ == opt_.num_waypoints - 1) leg_time = std::max(leg_time, q_.m / q_.kt);
  PsmpPlan p = design_psmp(q_, pe_, t, x(kX), x(kY), x(kPsi), ax, ay, t, leg_time,
                           opt_.amplitude_fraction, opt_.max_amplitude, opt_.psmp_fixed_amplitude,
                           opt_.psmp_frequency_factor, &psmp_free_);
  if (!p) return false;
  // Start at once if the yaw is already close to the desired psi(t_p) (avoids waiting one orbit).
  const double err = wrap_pi(p.heading + 0.5 * kPi - x(kPsi));
  if (std::abs(err) <= opt_.heading_tolerance) p.t_p = t;
  psmp_ = p;
  next_boundary_ = p.t_p + 2 * kPi / std::abs(p.omega);
  leg_x0_ = x(kX);
  leg_y0_ = x(kY);
  wp_min_dist_ = dw;
  ++replans_;
  return true;
}

PlannerOutput Planner::step(double t, const State& x) noexcept {
  PlannerOutput out;
  if (phase_ == PlannerPhase::kIdle) {
    (void)replan(t, x, 0.0);
    out.replanned = true;
  }
  const double att_err_pe = std::abs(x(kPhi) - opt_.phi_pe) + std::abs(x(kTheta));
  switch (phase_) {
    case PlannerPhase::kAsmp: {
      out.ref = asmp_.reference(t, z_d_);
      const double err = std::abs(x(kPhi) - out.ref.phi) + std::abs(x(kTheta));
      if (err > opt_.eps_attitude && t - last_replan_ >= opt_.min_replan_interval) {
        (void)replan(t, x, out.ref.phi_ddot);
        out.ref = asmp_.reference(t, z_d_);
        out.replanned = true;
      }
      if (t >= asmp_.t0 + asmp_.T) {
        phase_ = opt_.num_waypoints == 0 ? PlannerPhase::kArrived : PlannerPhase::kPeHold;
        hold_start_ = t;
      }
      break;
    }
    case PlannerPhase::kPeHold: {
      out.ref.phi = opt_.phi_pe;
      out.ref.z = z_d_;
      if (att_err_pe > opt_.eps_attitude && t - last_replan_ >= opt_.min_replan_interval) {
        (void)replan(t, x, 0.0);
        out.ref = asmp_.reference(t, z_d_);
        out.replanned = true;
        break;
      }
      if (goal_distance(x) <= opt_.safe_zone_radius) {
        phase_ = PlannerPhase::kArrived;
        break;
      }
      if (t - hold_start_ >= opt_.hold_time && att_err_pe <= opt_.eps_pe) {
        if (design_leg(t, x)) {
          phase_ = PlannerPhase::kPsmp;
          out.replanned = true;
          out.ref = psmp_.reference(t, z_d_);
        } else {
          out.status = PlanStatus::kInfeasible;
          out.reason = psmp_.message;
        }
      }
      break;
    }
    case PlannerPhase::kPsmp: {
      {
        const Waypoint& w = opt_.waypoints[static_cast<size_t>(wp_)];
        wp_min_dist_ = std::min(wp_min_dist_, std::hypot(w.x - x(kX), w.y - x(kY)));
      }
      if (t >= next_boundary_ || t < psmp_.t_p) {
        // Period end (phi_d = phi_PE, phi_d' = 0) or still waiting for t_p: events may act here.
        bool redo = false;
        const double dg = goal_distance(x);
        const bool last = wp_ == opt_.num_waypoints - 1;
        if (last && dg <= opt_.safe_zone_radius) {
          phase_ = PlannerPhase::kArrived;
          out.ref.phi = opt_.phi_pe;
          out.ref.z = z_d_;
          break;
        }
        if (t >= next_boundary_) {
          const Waypoint& w = opt_.waypoints[static_cast<size_t>(wp_)];
          if (!last && ((opt_.switch_on_closest_approach && wp_min_dist_ <= opt_.switching_radius) ||
                        std::hypot(w.x - x(kX), w.y - x(kY)) <= opt_.switching_radius)) {
            seg_x0_ = w.x;  // next segment starts at the reached waypoint
            seg_y0_ = w.y;
            ++wp_;
            redo = true;
          }
          // Planned mean path: leg start + (F.7) velocity along the heading.
          const double s = psmp_.mean_speed * (t - psmp_.t_p);
          const double ex = x(kX) - (leg_x0_ + s * std::cos(psmp_.heading));
          const double ey = x(kY) - (leg_y0_ + s * std::sin(psmp_.heading));
          if (opt_.replan_every_orbit || std::hypot(ex, ey) > opt_.eps_position) redo = true;
          if (redo) {
            if (design_leg(t, x)) {
              out.replanned = true;
            } else {
              out.status = PlanStatus::kInfeasible;
              out.reason = psmp_.message;
            }
          } else {
            next_boundary_ += 2 * kPi / std::abs(psmp_.omega);
          }
        }
      }
      if (att_err_pe > opt_.eps_attitude + 2 * psmp_.a && t - last_replan_ >= opt_.min_replan_interval) {
        (void)replan(t, x, 0.0);
        out.ref = asmp_.reference(t, z_d_);
        out.replanned = true;
        break;
      }
      out.ref = psmp_.reference(t, z_d_);
      break;
    }
    case PlannerPhase::kArrived:
    case PlannerPhase::kIdle:
      out.ref.phi = opt_.phi_pe;
      out.ref.z = z_d_;
      break;
  }
  if (phase_ == PlannerPhase::kAsmp && !certified_ && out.status == PlanStatus::kOk) {
    out.status = PlanStatus::kInfeasible;
    out.reason = feas_.message;
  }
  out.phase = phase_;
  out.waypoint = wp_;
  return out;
}

}  // namespace ftmr
