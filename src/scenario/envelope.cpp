// Recovery envelopes (include/ftmr/scenario/envelope.hpp, docs/envelope.md).
#include "ftmr/scenario/envelope.hpp"

#include <algorithm>
#include <cstdint>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <Eigen/Geometry>

#include "ftmr/core/constants.hpp"
#include "ftmr/core/eigen_types.hpp"
#include "ftmr/core/format.hpp"
#include "ftmr/core/validation.hpp"
#include "ftmr/planner/planner.hpp"
#include "ftmr/scenario/run.hpp"

namespace ftmr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// eps_2 when re-planning is off: never triggered (|phi - phi_d| + |theta| < pi), as spec.cpp.
constexpr double kNoReplan = 1e6;

bool bad(std::string* why, const std::string& key, const std::string& cond, double got) {
  return InvalidBecause(why, key + ": expected " + cond + ", got " + format_number(got));
}

bool finite_angle(double a) { return std::isfinite(a) && std::abs(a) < kHalfPi; }

/// 6 significant digits: a limit message is read, not parsed.
std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// The planner of one candidate: minimal certified horizon, no waypoints (hover at the PE).
PlannerOptions planner_of(const EnvelopeOptions& o, double phi_pe) {
  PlannerOptions p;
  p.phi_pe = phi_pe;
  p.asmp_horizon = std::nullopt;
  p.asmp_horizon_fallback = o.asmp_horizon_fallback;
  p.horizon_search = o.horizon_search;
  p.num_waypoints = 0;
  if (!o.attitude_replanning) p.eps_attitude = kNoReplan;
  return p;
}

QuadFaultModel fault_model_of(const Airframe& airframe, const QuadFaultModelResult& qm) {
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  return qm.model;
}

QuadFaultModel fault_model_of(const Airframe& airframe, int failed_rotor) {
  return fault_model_of(airframe, quad_fault_model(airframe, failed_rotor));
}

/// Runs fn(i) for i in [0, n) on `threads` threads (the caller included), results written by
/// index (scenarios.cpp parallel_for); the first exception of fn or progress is rethrown after all threads stop.
template <class Fn>
void parallel_for(long n, int threads, const Fn& fn, const std::function<void(long, long)>& progress) {
  std::atomic<long> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](bool caller) {
    for (;;) {
      if (failed.load()) return;
      const long i = next.fetch_add(1);
      if (i >= n) return;
      try {
        fn(i);
        const long d = done.fetch_add(1) + 1;
        if (caller && progress) progress(d, n);  // may throw (a caller's cancellation): as fn
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work, false);
  work(true);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress(done.load(), n);
}

}  // namespace

namespace {

/// SplitMix64 (Steele, Lea, Flood 2014): the next output of state *x.
std::uint64_t splitmix64(std::uint64_t* x) noexcept {
  std::uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// [0, 1) from the top 53 bits.
double unit(std::uint64_t v) noexcept { return static_cast<double>(v >> 11) * 0x1.0p-53; }

}  // namespace

EnvelopeDraw envelope_draw(const EnvelopeUncertainty& u, long index, int draw) noexcept {
  std::uint64_t x = u.seed;
  x = splitmix64(&x) ^ static_cast<std::uint64_t>(index);
  x = splitmix64(&x) ^ static_cast<std::uint64_t>(draw);
  (void)splitmix64(&x);
  EnvelopeDraw d;
  d.mass = u.mass * (2 * unit(splitmix64(&x)) - 1);
  d.inertia = u.inertia * (2 * unit(splitmix64(&x)) - 1);
  d.thrust = u.thrust * (2 * unit(splitmix64(&x)) - 1);
  return d;
}

Airframe perturbed_airframe(const Airframe& airframe, const EnvelopeDraw& d) {
  Airframe a = airframe;
  a.body.mass *= 1 + d.mass;
  a.body.inertia *= 1 + d.inertia;
  for (Rotor& r : a.rotors) r.command_max *= 1 + d.thrust;  // F_max = k command_max (command_min 0)
  return a;
}

bool EnvelopeOptions::IsValid(std::string* why) const {
  if (!finite_angle(phi0_lo)) return bad(why, "phi0_lo", "finite, |.| < pi/2 (rad)", phi0_lo);
  if (!finite_angle(phi0_hi) || !(phi0_hi >= phi0_lo))
    return bad(why, "phi0_hi", ">= phi0_lo, |.| < pi/2 (rad)", phi0_hi);
  if (!finite_angle(theta0_lo)) return bad(why, "theta0_lo", "finite, |.| < pi/2 (rad)", theta0_lo);
  if (!finite_angle(theta0_hi) || !(theta0_hi >= theta0_lo))
    return bad(why, "theta0_hi", ">= theta0_lo, |.| < pi/2 (rad)", theta0_hi);
  if (!(std::isfinite(step) && step > 0)) return bad(why, "step", "finite and > 0 (rad)", step);
  if (failed_rotor < 0) return bad(why, "failed_rotor", ">= 0 (0-based index)", failed_rotor);
  if (controllers.empty()) return InvalidBecause(why, "controllers: expected at least one controller, got none");
  for (size_t i = 0; i < controllers.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (controllers[i] == controllers[j])
        return InvalidBecause(why, std::string("controllers: expected distinct laws, got ") +
                                       to_string(controllers[i]) + " twice");
  if (phi_pe.empty()) return InvalidBecause(why, "phi_pe: expected at least one candidate, got none");
  for (size_t i = 0; i < phi_pe.size(); ++i) {
    if (!finite_angle(phi_pe[i])) return bad(why, "phi_pe", "finite candidates, |.| < pi/2 (rad)", phi_pe[i]);
    for (size_t j = 0; j < i; ++j)
      if (phi_pe[i] == phi_pe[j]) return bad(why, "phi_pe", "distinct candidates (rad)", phi_pe[i]);
  }
  if (!(std::isfinite(bsc_filter_bandwidth) && bsc_filter_bandwidth > 0))
    return bad(why, "bsc_filter_bandwidth", "finite and > 0 (rad/s)", bsc_filter_bandwidth);
  if (!(std::isfinite(z0) && z0 > 0)) return bad(why, "z0", "finite and > 0 (m, above the ground z = 0)", z0);
  if (!std::isfinite(p0)) return bad(why, "p0", "finite (rad/s)", p0);
  if (!std::isfinite(q0)) return bad(why, "q0", "finite (rad/s)", q0);
  if (!std::isfinite(r0)) return bad(why, "r0", "finite (rad/s)", r0);
  if (!std::isfinite(vz0)) return bad(why, "vz0", "finite (m/s)", vz0);
  if (!(std::isfinite(dt) && dt > 0)) return bad(why, "dt", "finite and > 0 (s)", dt);
  if (!(std::isfinite(duration) && duration > 0)) return bad(why, "duration", "finite and > 0 (s)", duration);
  if (!(std::isfinite(excess_threshold) && excess_threshold >= 0))
    return bad(why, "excess_threshold", "finite and >= 0 (N)", excess_threshold);
  if (!(std::isfinite(pe_tolerance) && pe_tolerance > 0))
    return bad(why, "pe_tolerance", "finite and > 0 (rad)", pe_tolerance);
  // horizon_search.* and asmp_horizon_fallback: the planner's own checks (same field names).
  if (!planner_of(*this, phi_pe.front()).IsValid(why)) return false;
  for (const auto& [key, f] : {std::pair<const char*, double>{"uncertainty.mass", uncertainty.mass},
                                {"uncertainty.inertia", uncertainty.inertia},
                                {"uncertainty.thrust", uncertainty.thrust}})
    if (!(std::isfinite(f) && f >= 0 && f <= 0.5)) return bad(why, key, "a fraction in [0, 0.5]", f);
  if (uncertainty.draws < 0 || uncertainty.draws > 1000)
    return bad(why, "uncertainty.draws", "0..1000", uncertainty.draws);
  if (uncertainty.draws == 0 && (uncertainty.mass > 0 || uncertainty.inertia > 0 || uncertainty.thrust > 0))
    return InvalidBecause(why, "uncertainty.draws: expected >= 1 when a fraction is > 0, got 0");
  if (!(std::isfinite(early_end.attitude_fraction) && early_end.attitude_fraction > 0 &&
        early_end.attitude_fraction <= 1))
    return bad(why, "early_end.attitude_fraction", "in (0, 1] (of pe_tolerance)", early_end.attitude_fraction);
  if (!(std::isfinite(early_end.rate_fraction) && early_end.rate_fraction > 0))
    return bad(why, "early_end.rate_fraction", "finite and > 0 (of |psi_dot_PE|)", early_end.rate_fraction);
  if (!(std::isfinite(early_end.vz_tolerance) && early_end.vz_tolerance > 0))
    return bad(why, "early_end.vz_tolerance", "finite and > 0 (m/s)", early_end.vz_tolerance);
  if (!(std::isfinite(early_end.periods) && early_end.periods >= 0))
    return bad(why, "early_end.periods", "finite and >= 0 (PE periods)", early_end.periods);
  if (shard_count < 1) return bad(why, "shard_count", ">= 1", shard_count);
  if (shard_index < 0 || shard_index >= shard_count)
    return bad(why, "shard_index", "0 <= K < shard_count " + std::to_string(shard_count), shard_index);
  return true;
}

int envelope_axis_count(double lo, double hi, double step) noexcept {
  if (!(step > 0) || !(hi >= lo) || !std::isfinite(hi - lo)) return 0;
  const double n = std::floor((hi - lo) / step + 1e-9) + 1;
  return n < 2e9 ? static_cast<int>(n) : 0;
}

EnvelopeWork estimate_envelope_work(const EnvelopeOptions& o) noexcept {
  EnvelopeWork w;
  auto side = [](double lo, double hi, double step) {
    const double span = hi - lo;
    return (step > 0 && std::isfinite(step) && span >= 0 && std::isfinite(span)) ? std::floor(span / step + 1e-9) + 1
                                                                                  : kInf;
  };
  w.n_phi = side(o.phi0_lo, o.phi0_hi, o.step);
  w.n_theta = side(o.theta0_lo, o.theta0_hi, o.step);
  w.cases = w.n_phi * w.n_theta;
  const double n = o.shard_count >= 1 ? o.shard_count : 1;
  const double k = o.shard_index >= 0 ? o.shard_index : 0;
  // Cases with index % n == k among 0 .. cases - 1.
  w.shard_cases = std::isfinite(w.cases) ? std::max(0.0, std::ceil((w.cases - k) / n)) : kInf;
  w.steps_per_run = (o.dt > 0 && std::isfinite(o.dt) && o.duration >= 0 && std::isfinite(o.duration))
                        ? std::ceil(o.duration / o.dt)
                        : kInf;
  w.runs = w.shard_cases * static_cast<double>(o.controllers.size()) * static_cast<double>(o.phi_pe.size()) *
           std::max(1.0, static_cast<double>(o.uncertainty.draws));
  w.total_steps = w.runs * w.steps_per_run;
  return w;
}

std::string envelope_work_violation(const EnvelopeOptions& o, const WorkLimits& limits, const EnvelopeKeyNames& keys) {
  const EnvelopeWork w = estimate_envelope_work(o);
  std::ostringstream m;
  const double k = keys.in_degrees ? 1 / kRadPerDeg : 1.0;
  const char* unit = keys.in_degrees ? " deg" : " rad";
  if (!(w.cases <= limits.max_grid_cells)) {
    m << keys.step << " " << num(k * o.step) << unit << " over " << keys.range << " [" << num(k * o.phi0_lo) << ", "
      << num(k * o.phi0_hi) << "] x [" << num(k * o.theta0_lo) << ", " << num(k * o.theta0_hi) << "]" << unit
      << " gives " << num(w.n_phi) << " x " << num(w.n_theta) << " = " << num(w.cases) << " cells; the limit is "
      << num(limits.max_grid_cells) << " cells: use a larger step or a smaller range";
    return m.str();
  }
  const std::string steps_of = keys.duration + " " + num(o.duration) + " s at " + keys.dt + " " + num(o.dt) +
                               " s gives " + num(w.steps_per_run) + " steps per run";
  if (!(w.steps_per_run <= limits.max_steps_per_run)) {
    m << steps_of << "; the limit is " << num(limits.max_steps_per_run) << " steps per run";
    return m.str();
  }
  if (!(w.total_steps <= limits.max_total_steps)) {
    m << steps_of << ", x " << num(w.runs) << " runs = " << num(w.total_steps) << " steps; the limit is "
      << num(limits.max_total_steps) << " steps in one invocation: shard the sweep (--shard K/N)";
    return m.str();
  }
  return "";
}

const char* to_string(EnvelopeClass c) noexcept {
  switch (c) {
    case EnvelopeClass::kCertified: return "certified";
    case EnvelopeClass::kSimulatedOnly: return "simulated_only";
    case EnvelopeClass::kFailed: return "failed";
    case EnvelopeClass::kCertifiedButFailed: return "certified_but_failed";
  }
  return "?";
}

const char* to_string(EnvelopeStatus s) noexcept {
  switch (s) {
    case EnvelopeStatus::kOk: return "ok";
    case EnvelopeStatus::kCertifiedButFailed: return "certified_but_failed";
    case EnvelopeStatus::kPartial: return "partial";
    case EnvelopeStatus::kEmpty: return "empty";
  }
  return "?";
}

EnvelopeVerdict envelope_verdict(const EnvelopeCase& cs, size_t c) {
  EnvelopeVerdict v;
  const std::vector<EnvelopeRun>& runs = cs.runs.at(c);
  int best_rec = -1, best_any = -1;
  for (size_t p = 0; p < runs.size(); ++p) {
    const bool cert = cs.certificates.at(p).certified;
    const EnvelopeRun& r = runs[p];
    v.certified = v.certified || cert;
    v.simulated_recovered = v.simulated_recovered || r.recovered;
    if (cert && !r.recovered) v.certified_but_failed = true;
    const int ip = static_cast<int>(p);
    if (best_any < 0 || r.max_attitude_error_rad < runs[static_cast<size_t>(best_any)].max_attitude_error_rad)
      best_any = ip;
    if (r.recovered &&
        (best_rec < 0 || r.max_attitude_error_rad < runs[static_cast<size_t>(best_rec)].max_attitude_error_rad))
      best_rec = ip;
  }
  v.best = best_rec >= 0 ? best_rec : std::max(best_any, 0);
  if (v.certified_but_failed) v.klass = EnvelopeClass::kCertifiedButFailed;
  else if (v.certified) v.klass = EnvelopeClass::kCertified;
  else if (v.simulated_recovered) v.klass = EnvelopeClass::kSimulatedOnly;
  else v.klass = EnvelopeClass::kFailed;
  return v;
}

EnvelopeReport envelope_grid(const EnvelopeOptions& o, std::vector<double> usable, std::vector<double> rejected) {
  ValidateOrThrow(o, "EnvelopeOptions");
  if (usable.empty())
    throw std::invalid_argument("EnvelopeOptions.phi_pe: expected at least one PE-feasible candidate, got none");
  for (const std::vector<double>* v : {&usable, &rejected})
    for (double p : *v)
      if (std::find(o.phi_pe.begin(), o.phi_pe.end(), p) == o.phi_pe.end())
        throw std::invalid_argument("EnvelopeOptions.phi_pe: expected the candidate " + format_number(p) +
                                    " rad in the list, got a list without it");
  EnvelopeReport rep;
  rep.options = o;
  rep.n_phi = envelope_axis_count(o.phi0_lo, o.phi0_hi, o.step);
  rep.n_theta = envelope_axis_count(o.theta0_lo, o.theta0_hi, o.step);
  if (rep.n_phi < 1 || rep.n_theta < 1)
    throw std::invalid_argument("EnvelopeOptions.step: expected a grid of at least one cell, got none");
  rep.total_cases = static_cast<long>(rep.n_phi) * rep.n_theta;
  for (int i = 0; i < rep.n_phi; ++i) rep.phi0.push_back(o.phi0_lo + i * o.step);
  for (int i = 0; i < rep.n_theta; ++i) rep.theta0.push_back(o.theta0_lo + i * o.step);
  rep.phi_pe = std::move(usable);
  rep.phi_pe_rejected = std::move(rejected);
  return rep;
}

EnvelopeReport envelope_layout(const Airframe& airframe, const EnvelopeOptions& o) {
  ValidateOrThrow(o, "EnvelopeOptions");
  const QuadFaultModel model = fault_model_of(airframe, o.failed_rotor);
  std::vector<double> usable, rejected;
  for (double p : o.phi_pe) {
    try {
      Planner check(model, planner_of(o, p));
      usable.push_back(p);
    } catch (const std::invalid_argument&) {
      rejected.push_back(p);
    }
  }
  if (usable.empty())
    throw std::invalid_argument("EnvelopeOptions.phi_pe: expected at least one PE-feasible candidate for airframe '" +
                                airframe.name + "', got none");
  return envelope_grid(o, std::move(usable), std::move(rejected));
}

EnvelopeCase run_envelope_case(const Airframe& airframe, const EnvelopeReport& layout, long index) {
  if (index < 0 || index >= layout.total_cases)
    throw std::invalid_argument("run_envelope_case: index " + std::to_string(index) + " outside 0.." +
                                std::to_string(layout.total_cases - 1));
  const EnvelopeOptions& o = layout.options;
  const QuadFaultModelResult nominal = quad_fault_model(airframe, o.failed_rotor);  // once per case
  const QuadFaultModel model = fault_model_of(airframe, nominal);
  const double phi0 = layout.phi0[static_cast<size_t>(index / layout.n_theta)];
  const double theta0 = layout.theta0[static_cast<size_t>(index % layout.n_theta)];
  // Initial state (frame B): attitude of the cell in P, body rates given in P (w_B = R_BP w_P,
  // R_BP = Rz(yaw_offset), planner/quad_fault_model.hpp), vertical speed vz0.
  State x0 = fault_state(model, phi0, theta0, o.z0);
  const Vec3 w_B = Eigen::AngleAxisd(model.yaw_offset, Vec3::UnitZ()).toRotationMatrix() * Vec3(o.p0, o.q0, o.r0);
  x0(kP) = w_B(0);
  x0(kQ) = w_B(1);
  x0(kR) = w_B(2);
  x0(kVz) = o.vz0;
  const State xp = state_in_paper_frame(model, x0);
  // The roll state of the Planner's first plan (Planner::replan: eq. (2), phi_ddot0 = 0).
  RollInitial in;
  in.phi = xp(kPhi);
  in.phi_dot = xp(kP) + (xp(kQ) * std::sin(xp(kPhi)) + xp(kR) * std::cos(xp(kPhi))) * std::tan(xp(kTheta));
  in.phi_ddot = 0.0;

  // The true vehicles of the draws (none: the nominal airframe) and their models.
  const EnvelopeUncertainty& unc = o.uncertainty;
  std::vector<Airframe> plants;
  std::vector<QuadFaultModel> truths;
  std::vector<QuadFaultModelResult> plant_models;
  std::vector<EnvelopeDraw> draws;
  for (int d = 0; d < unc.draws; ++d) {
    draws.push_back(envelope_draw(unc, index, d));
    plants.push_back(perturbed_airframe(airframe, draws.back()));
    plant_models.push_back(quad_fault_model(plants.back(), o.failed_rotor));
    truths.push_back(fault_model_of(plants.back(), plant_models.back()));
  }

  EnvelopeCase cs;
  cs.index = index;
  for (double p : layout.phi_pe) {
    const AsmpHorizon h = minimal_certified_horizon(model, 0.0, in, p, xp(kR), o.horizon_search);
    EnvelopeCertificate c;
    c.certified = static_cast<bool>(h);
    c.horizon_s = h ? h.T : 0.0;
    c.certificates = h.certificates;
    if (!h) c.reason = h.message;
    if (h && unc.draws > 0) {
      // The nominal plan of horizon T against eq. (29) with each true vehicle's model.
      const AsmpTrajectory plan = make_asmp(0.0, h.T, in, p);
      for (int d = 0; d < unc.draws; ++d) {
        const AsmpFeasibility f = asmp_feasibility(truths[static_cast<size_t>(d)], plan, xp(kR));
        if (f) {
          ++c.draws_certified;
        } else if (c.reason.empty()) {
          std::ostringstream m;
          m << "draw " << d << " (mass " << num(100 * draws[static_cast<size_t>(d)].mass) << " %, inertia "
            << num(100 * draws[static_cast<size_t>(d)].inertia) << " %, F_max "
            << num(100 * draws[static_cast<size_t>(d)].thrust) << " %): the nominal plan fails eq. (29) for the true "
            << "vehicle: " << f.message;
          c.reason = m.str();
        }
      }
      c.certified = c.draws_certified == unc.draws;
    }
    cs.certificates.push_back(std::move(c));
  }
  auto fly = [&](const Airframe& plant, const QuadFaultModelResult& pm, const ScenarioRunOptions& ro, double p) {
    const ScenarioRunReport r = simulate_run(plant, pm, x0, ro);
    cs.steps += r.loop.steps;
    EnvelopeRun e;
    e.t_end_s = r.loop.t_end_s;
    e.ended_early = r.pe_hold_stop;
    e.status = r.loop.status;
    e.crash_time_s = r.loop.crash_time_s;
    e.max_attitude_error_rad = r.loop.max_attitude_error_rad;
    e.sat_time_s = r.loop.sat_time_s;
    e.sat_excess_max_N = r.loop.sat_excess_max_N;
    const State xf = state_in_paper_frame(model, r.loop.final_state);
    e.final_pe_error_rad = std::abs(xf(kPhi) - p) + std::abs(xf(kTheta));
    if (!std::isfinite(e.final_pe_error_rad)) e.final_pe_error_rad = kInf;
    e.recovered = !r.loop.crash_time_s && r.loop.status != ClosedLoopStatus::kSimulatorRejected &&
                  e.final_pe_error_rad <= o.pe_tolerance;
    return e;
  };
  for (VirtualControl law : o.controllers) {
    std::vector<EnvelopeRun> per;
    for (double p : layout.phi_pe) {
      ScenarioRunOptions ro;
      ro.controller = controller_options(law, o.gains);
      ro.controller.allocation = o.allocation;
      ro.controller.bsc.filter_bandwidth = o.bsc_filter_bandwidth;
      ro.reference = ReferenceSource::kPlanner;
      ro.planner = planner_of(o, p);
      ro.loop.dt = o.dt;
      ro.loop.duration = o.duration;
      ro.loop.failed_rotor = o.failed_rotor;
      ro.loop.excess_threshold = o.excess_threshold;
      ro.stop.pe_hold.enabled = o.early_end.enabled;
      ro.stop.pe_hold.attitude_tolerance = o.early_end.attitude_fraction * o.pe_tolerance;
      ro.stop.pe_hold.rate_fraction = o.early_end.rate_fraction;
      ro.stop.pe_hold.vz_tolerance = o.early_end.vz_tolerance;
      ro.stop.pe_hold.periods = o.early_end.periods;
      if (unc.draws == 0) {
        per.push_back(fly(airframe, nominal, ro, p));
        continue;
      }
      ro.loop.controller_model = model;  // the onboard software knows the nominal vehicle only
      EnvelopeRun worst;
      int recovered = 0;
      for (int d = 0; d < unc.draws; ++d) {
        const EnvelopeRun e = fly(plants[static_cast<size_t>(d)], plant_models[static_cast<size_t>(d)], ro, p);
        recovered += e.recovered ? 1 : 0;
        const bool worse = d == 0 || (!e.recovered && worst.recovered) ||
                           (e.recovered == worst.recovered && e.max_attitude_error_rad > worst.max_attitude_error_rad);
        if (worse) {
          worst = e;
          worst.worst_draw = d;
        }
      }
      worst.draws_recovered = recovered;
      worst.recovered = recovered == unc.draws;
      per.push_back(worst);
    }
    cs.runs.push_back(std::move(per));
  }
  return cs;
}

EnvelopeCaseCheck check_envelope_cases(const std::vector<EnvelopeCase>& cases, long total) {
  EnvelopeCaseCheck ck;
  std::vector<int> seen(static_cast<size_t>(std::max(0L, total)), 0);
  for (const EnvelopeCase& c : cases) {
    if (c.index < 0 || c.index >= total) {
      ck.out_of_range.push_back(c.index);
      continue;
    }
    if (seen[static_cast<size_t>(c.index)]++ == 1) ck.duplicate.push_back(c.index);
  }
  for (long i = 0; i < total; ++i)
    if (seen[static_cast<size_t>(i)] == 0) ck.missing.push_back(i);
  std::sort(ck.duplicate.begin(), ck.duplicate.end());
  std::sort(ck.out_of_range.begin(), ck.out_of_range.end());
  return ck;
}

EnvelopeReport assemble_envelope(EnvelopeReport rep, std::vector<EnvelopeCase> cases) {
  const size_t nc = rep.options.controllers.size(), np = rep.phi_pe.size();
  std::sort(cases.begin(), cases.end(), [](const EnvelopeCase& a, const EnvelopeCase& b) { return a.index < b.index; });
  for (size_t i = 0; i < cases.size(); ++i) {
    const EnvelopeCase& c = cases[i];
    if (c.index < 0 || c.index >= rep.total_cases)
      throw std::invalid_argument("case " + std::to_string(c.index) + ": expected an index in 0.." +
                                  std::to_string(rep.total_cases - 1));
    if (i > 0 && cases[i - 1].index == c.index)
      throw std::invalid_argument("case " + std::to_string(c.index) + ": expected once, got twice");
    bool sizes = c.certificates.size() == np && c.runs.size() == nc;
    for (const auto& r : c.runs) sizes = sizes && r.size() == np;
    if (!sizes)
      throw std::invalid_argument("case " + std::to_string(c.index) + ": expected " + std::to_string(np) +
                                  " phi_PE candidates x " + std::to_string(nc) + " controllers");
  }
  rep.cases = std::move(cases);
  rep.summaries.clear();
  long cbf_total = 0;
  for (size_t c = 0; c < nc; ++c) {
    EnvelopeSummary s;
    s.law = rep.options.controllers[c];
    double att = 0;
    for (const EnvelopeCase& cs : rep.cases) {
      const EnvelopeVerdict v = envelope_verdict(cs, c);
      ++s.cells;
      s.certified += v.certified;
      s.simulated_recovered += v.simulated_recovered;
      s.certified_and_recovered += v.certified && v.simulated_recovered;
      s.certified_class += v.klass == EnvelopeClass::kCertified;
      s.simulated_only += v.klass == EnvelopeClass::kSimulatedOnly;
      s.failed += v.klass == EnvelopeClass::kFailed;
      if (v.certified_but_failed) {
        ++s.certified_but_failed;
        s.certified_but_failed_cases.push_back(cs.index);
      }
      att += cs.runs[c][static_cast<size_t>(v.best)].max_attitude_error_rad;
    }
    if (s.simulated_recovered > 0)
      s.certified_share = static_cast<double>(s.certified_and_recovered) / static_cast<double>(s.simulated_recovered);
    if (s.cells > 0) s.mean_max_attitude_error_rad = att / static_cast<double>(s.cells);
    cbf_total += s.certified_but_failed;
    rep.summaries.push_back(std::move(s));
  }
  std::ostringstream msg;
  rep.status = EnvelopeStatus::kOk;
  if (cbf_total > 0) {
    rep.status = EnvelopeStatus::kCertifiedButFailed;
    msg << cbf_total << " (cell, controller) pairs are certified by eq. (29) but did not recover in simulation "
        << "(modelling gap or bug: see certified_but_failed_cases)";
  }
  if (!rep.phi_pe_rejected.empty()) {
    if (rep.status == EnvelopeStatus::kOk) rep.status = EnvelopeStatus::kPartial;
    if (!msg.str().empty()) msg << "; ";
    msg << "phi_PE candidates rejected by the Planner (not PE-feasible):";
    for (double p : rep.phi_pe_rejected) msg << " " << num(p / kRadPerDeg) << " deg";
  }
  rep.message = msg.str().empty() ? "ok" : msg.str();
  if (rep.cases.empty()) {
    rep.status = EnvelopeStatus::kEmpty;
    rep.message = "no cell in this shard (shard " + std::to_string(rep.options.shard_index) + "/" +
                  std::to_string(rep.options.shard_count) + " of " + std::to_string(rep.total_cases) +
                  " cells): nothing to summarise";
  }
  return rep;
}

EnvelopeReport run_envelope(const Airframe& airframe, const EnvelopeOptions& o, const EnvelopeHooks& hooks) {
  if (hooks.threads < 1) throw std::invalid_argument("EnvelopeHooks.threads: expected >= 1, got " +
                                                     std::to_string(hooks.threads));
  EnvelopeReport layout = envelope_layout(airframe, o);
  const long K = o.shard_index, N = o.shard_count;
  const long n = layout.total_cases > K ? (layout.total_cases - K + N - 1) / N : 0;
  std::vector<EnvelopeCase> cases(static_cast<size_t>(n));
  parallel_for(
      n, hooks.threads,
      [&](long j) { cases[static_cast<size_t>(j)] = run_envelope_case(airframe, layout, K + j * N); },
      hooks.progress);
  return assemble_envelope(std::move(layout), std::move(cases));
}

}  // namespace ftmr
