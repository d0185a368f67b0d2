#include "ftmr/scenario/scenarios.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "ftmr/sim/recorder.hpp"

namespace ftmr {
namespace {

[[noreturn]] void bad(const char* where, const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << where << "." << key << ": expected " << cond << ", got " << got;
  throw std::invalid_argument(s.str());
}

/// Runs fn(i) for i in [0, n) on `threads` threads (the caller included); every result is
/// written by index, so the outcome does not depend on the thread count. The first exception
/// is rethrown after all threads have stopped. `progress(done, n)` runs on the calling thread.
template <class Fn>
void parallel_for(long n, int threads, const Fn& fn, const std::function<void(long, long)>& progress = {}) {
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
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
      const long d = done.fetch_add(1) + 1;
      if (caller && progress) progress(d, n);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work, false);
  work(true);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress(done.load(), n);
}

/// eps_2 = this when re-planning is off: never triggered (|phi - phi_d| + |theta| < pi).
constexpr double kNoReplan = 1e6;

ClosedLoopOptions loop_options(double dt, double duration, double w0, double w1, double thr) {
  ClosedLoopOptions l;
  l.dt = dt;
  l.duration = duration;
  l.failed_rotor = 3;  // paper: R4
  l.t_fail = 0.0;      // the run starts at the fault state
  l.metrics_start = w0;
  l.metrics_end = w1;
  l.excess_threshold = thr;
  return l;
}

PlannerOptions hover_planner(double phi_pe, double horizon, bool replanning) {
  PlannerOptions p;
  p.phi_pe = phi_pe;
  p.asmp_horizon = horizon;
  p.num_waypoints = 0;
  if (!replanning) p.eps_attitude = kNoReplan;
  return p;
}

HoverMonteCarloSide summarise(std::vector<RunFigures> runs, const std::vector<int>& uncertified) {
  HoverMonteCarloSide s;
  std::vector<double> rmse, rmse_t, exc, sat;
  for (size_t i = 0; i < runs.size(); ++i) {
    rmse.push_back(runs[i].rmse_attitude_rad / kScenarioDeg);
    rmse_t.push_back(runs[i].rmse_target_rad / kScenarioDeg);
    exc.push_back(runs[i].sat_excess_max_N);
    sat.push_back(runs[i].sat_time_s);
    if (runs[i].crash_time_s) ++s.crashed;
    if (!uncertified.empty() && uncertified[i]) ++s.uncertified_asmp;
  }
  s.rmse_deg = sample_stats(rmse);
  s.rmse_target_deg = sample_stats(rmse_t);
  s.sat_excess_N = sample_stats(exc);
  s.sat_time_s = sample_stats(sat);
  s.runs = std::move(runs);
  return s;
}


WaypointSide waypoint_side(const ScenarioRunReport& r) {
  WaypointSide s;
  s.figures = figures_of(r);
  s.arrival_time_s = r.arrival_time_s;
  s.final_distance_m = r.final_distance_m;
  s.min_distance_m = r.min_distance_m;
  s.inside_at_end = r.inside_at_end;
  s.replans = r.planner_replans;
  s.collided = r.collided;
  s.collision_time_s = r.collision_time_s;
  s.collision_obstacle = r.collision_obstacle;
  s.min_clearance_m = r.min_clearance_m;
  s.t_end_s = r.loop.t_end_s;
  s.final_phase = r.final_phase;
  return s;
}

}  // namespace

GridMeans grid_means(const std::vector<const RunFigures*>& v, double duration) {
  GridMeans m;
  m.n = static_cast<int>(v.size());
  if (v.empty()) return m;
  int le45 = 0;
  for (const RunFigures* f : v) {
    m.att_err_max_deg += f->max_attitude_error_rad / kScenarioDeg;
    m.alt_err_abs_m += std::abs(f->alt_err_signed_m);
    m.sat_excess_max_N += f->sat_excess_max_N;
    m.sat_time_s += f->sat_time_s;
    if (f->max_attitude_error_rad <= 0.25 * M_PI + 1e-12) ++le45;
    if (f->crash_attitude || f->crash_ground) ++m.n_crash;
  }
  const double n = static_cast<double>(v.size());
  m.att_err_max_deg /= n;
  m.alt_err_abs_m /= n;
  m.sat_excess_max_N /= n;
  m.sat_time_s /= n;
  m.sat_time_percent = m.sat_time_s / duration * 100.0;
  m.frac_att_err_le_45deg = le45 / n;
  return m;
}

const char* to_string(GainPreset p) noexcept { return p == GainPreset::kPaper ? "paper" : "code"; }

NdiFtcOptions controller_options(VirtualControl law, GainPreset preset) {
  NdiFtcOptions o;
  o.law = law;
  o.smc = preset == GainPreset::kPaper ? SmcGains::paper() : SmcGains::reference_code();
  return o;
}

SampleStats sample_stats(const std::vector<double>& v) {
  SampleStats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  if (s.n > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
  }
  return s;
}

RunFigures figures_of(const ScenarioRunReport& r) {
  RunFigures f;
  f.status = r.loop.status;
  f.rmse_attitude_rad = r.loop.rmse_attitude_rad;
  f.rmse_target_rad = r.rmse_target_rad;
  f.max_attitude_error_rad = r.loop.max_attitude_error_rad;
  f.alt_err_signed_m = r.alt_err_signed_m;
  f.sat_excess_max_N = r.loop.sat_excess_max_N;
  f.sat_time_s = r.loop.sat_time_s;
  f.crash_attitude = r.loop.crash_attitude;
  f.crash_ground = r.loop.crash_ground;
  f.crash_time_s = r.loop.crash_time_s;
  f.controller_fail_steps = r.loop.controller_fail_steps;
  return f;
}

std::array<Table3Row, 3> paper_table3() noexcept {
  // Nam et al. Table 3 (deg).
  return {{{VirtualControl::kPD, 7.3386, 5.7271, 94.6234, 0.8243},
           {VirtualControl::kSMC, 6.7956, 5.7275, 7.1902, 0.6731},
           {VirtualControl::kBSC, 6.3579, 5.7648, 3.5616, 0.1973}}};
}

// ------------------------------------------------------------------------- scenario I

void HoverMonteCarloOptions::validate() const {
  const char* w = "HoverMonteCarloOptions";
  if (runs < 1) bad(w, "runs", ">= 1", runs);
  if (!std::isfinite(phi0_mean)) bad(w, "phi0_mean", "finite (rad)", phi0_mean);
  if (!(std::isfinite(phi0_sd) && phi0_sd >= 0)) bad(w, "phi0_sd", "finite and >= 0 (rad)", phi0_sd);
  if (!std::isfinite(theta0)) bad(w, "theta0", "finite (rad)", theta0);
  if (!(std::isfinite(z0) && z0 > 0)) bad(w, "z0", "finite and > 0 (m)", z0);
  if (!(std::isfinite(dt) && dt > 0)) bad(w, "dt", "finite and > 0 (s)", dt);
  if (!(std::isfinite(duration) && duration >= dt)) bad(w, "duration", "finite and >= dt (s)", duration);
  if (!(std::isfinite(metrics_start) && metrics_start >= 0)) bad(w, "metrics_start", "finite and >= 0 (s)", metrics_start);
  if (!(metrics_end > metrics_start)) bad(w, "metrics_end", "> metrics_start (s)", metrics_end);
  if (!(std::isfinite(phi_pe) && std::abs(phi_pe) < 0.5 * M_PI)) bad(w, "phi_pe", "finite, |phi_pe| < pi/2 (rad)", phi_pe);
  if (!std::isfinite(asmp_horizon)) bad(w, "asmp_horizon", "finite (s; <= 0 = certified)", asmp_horizon);
  if (controllers.empty()) bad(w, "controllers", "at least one law", 0);
  if (!(std::isfinite(excess_threshold) && excess_threshold >= 0))
    bad(w, "excess_threshold", "finite and >= 0 (N)", excess_threshold);
  if (threads < 1) bad(w, "threads", ">= 1", threads);
}

std::vector<double> hover_initial_rolls(const HoverMonteCarloOptions& o) {
  o.validate();
  std::mt19937_64 gen(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> v;
  v.reserve(static_cast<size_t>(o.runs));
  for (int i = 0; i < o.runs; ++i) v.push_back(o.phi0_mean + o.phi0_sd * normal(gen));
  return v;
}

HoverMonteCarloReport run_hover_monte_carlo(const Airframe& airframe, const HoverMonteCarloOptions& o) {
  o.validate();
  const QuadFaultModelResult qm = quad_fault_model(airframe, 3);
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  // Validate the planner configuration once (throws "phi_pe: ..." if not PE-feasible).
  { Planner check(qm.model, hover_planner(o.phi_pe, o.asmp_horizon, o.replanning)); }

  HoverMonteCarloReport rep;
  rep.phi0_rad = hover_initial_rolls(o);

  const size_t nc = o.controllers.size();
  const long nr = o.runs;
  std::vector<RunFigures> sa(nc * static_cast<size_t>(nr)), pl(sa.size());
  std::vector<int> uncert(sa.size(), 0);
  const ClosedLoopOptions loop = loop_options(o.dt, o.duration, o.metrics_start, o.metrics_end, o.excess_threshold);
  parallel_for(static_cast<long>(nc) * nr, o.threads, [&](long k) {
    const size_t c = static_cast<size_t>(k / nr);
    const size_t i = static_cast<size_t>(k % nr);
    const State x0 = fault_state(qm.model, rep.phi0_rad[i], o.theta0, o.z0);
    ScenarioRunOptions ro;
    ro.controller = controller_options(o.controllers[c], o.gains);
    ro.loop = loop;
    ro.reference = ReferenceSource::kStandaloneHover;
    sa[static_cast<size_t>(k)] = figures_of(run_scenario(airframe, x0, ro));
    ro.reference = ReferenceSource::kPlanner;
    ro.planner = hover_planner(o.phi_pe, o.asmp_horizon, o.replanning);
    const ScenarioRunReport r = run_scenario(airframe, x0, ro);
    pl[static_cast<size_t>(k)] = figures_of(r);
    uncert[static_cast<size_t>(k)] = r.initial_asmp_certified ? 0 : 1;
  });
  int crashed = 0;
  for (size_t c = 0; c < nc; ++c) {
    HoverMonteCarloController hc;
    hc.law = o.controllers[c];
    const auto b = static_cast<std::ptrdiff_t>(c * static_cast<size_t>(nr));
    hc.standalone = summarise(std::vector<RunFigures>(sa.begin() + b, sa.begin() + b + nr), {});
    hc.planner = summarise(std::vector<RunFigures>(pl.begin() + b, pl.begin() + b + nr),
                           std::vector<int>(uncert.begin() + b, uncert.begin() + b + nr));
    crashed += hc.standalone.crashed + hc.planner.crashed;
    rep.controllers.push_back(std::move(hc));
  }
  if (crashed > 0) {
    rep.status = ScenarioStatus::kPartial;
    rep.message = std::to_string(crashed) + " runs crashed (included in the statistics over their window)";
  } else {
    rep.message = "ok";
  }
  return rep;
}

// ------------------------------------------------------------------------- scenario I-2

int grid_count(const GridOptions& o) noexcept {
  if (!(o.step > 0) || !(o.hi >= o.lo)) return 0;
  return static_cast<int>(std::floor((o.hi - o.lo) / o.step + 1e-9)) + 1;
}

void GridOptions::validate() const {
  const char* w = "GridOptions";
  if (!(std::isfinite(lo) && std::abs(lo) < 0.5 * M_PI)) bad(w, "lo", "finite, |lo| < pi/2 (rad)", lo);
  if (!(std::isfinite(hi) && std::abs(hi) < 0.5 * M_PI && hi >= lo)) bad(w, "hi", "finite, >= lo, |hi| < pi/2 (rad)", hi);
  if (!(std::isfinite(step) && step > 0)) bad(w, "step", "finite and > 0 (rad)", step);
  if (!(std::isfinite(z0) && z0 > 0)) bad(w, "z0", "finite and > 0 (m)", z0);
  if (!(std::isfinite(dt) && dt > 0)) bad(w, "dt", "finite and > 0 (s)", dt);
  if (!(std::isfinite(duration) && duration >= dt)) bad(w, "duration", "finite and >= dt (s)", duration);
  if (phi_pe.empty()) bad(w, "phi_pe", "at least one candidate", 0);
  for (double p : phi_pe)
    if (!(std::isfinite(p) && std::abs(p) < 0.5 * M_PI)) bad(w, "phi_pe", "finite, |phi_pe| < pi/2 (rad)", p);
  if (!std::isfinite(asmp_horizon)) bad(w, "asmp_horizon", "finite (s)", asmp_horizon);
  if (!(std::isfinite(excess_threshold) && excess_threshold >= 0))
    bad(w, "excess_threshold", "finite and >= 0 (N)", excess_threshold);
  if (controllers.empty()) bad(w, "controllers", "at least one law", 0);
  if (threads < 1) bad(w, "threads", ">= 1", threads);
}

GridReport run_grid(const Airframe& airframe, const GridOptions& o, const std::function<void(long, long)>& progress) {
  o.validate();
  const QuadFaultModelResult qm = quad_fault_model(airframe, 3);
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  GridReport rep;
  rep.n = grid_count(o);
  for (int i = 0; i < rep.n; ++i) rep.values.push_back(o.lo + i * o.step);
  for (double p : o.phi_pe) {
    try {
      Planner check(qm.model, hover_planner(p, o.asmp_horizon, o.replanning));
      rep.phi_pe.push_back(p);
    } catch (const std::invalid_argument&) {
      rep.phi_pe_rejected.push_back(p);
    }
  }
  if (rep.phi_pe.empty())
    throw std::invalid_argument("GridOptions.phi_pe: expected at least one PE-feasible candidate, got none");
  const size_t np = rep.phi_pe.size();
  const long cells = static_cast<long>(rep.n) * rep.n;
  const size_t nc = o.controllers.size();
  std::vector<GridCell> all(nc * static_cast<size_t>(cells));
  const ClosedLoopOptions loop = loop_options(o.dt, o.duration, 0.0, std::numeric_limits<double>::infinity(),
                                              o.excess_threshold);
  parallel_for(
      static_cast<long>(nc) * cells, o.threads,
      [&](long k) {
        const size_t c = static_cast<size_t>(k / cells);
        const long cell = k % cells;
        GridCell& gc = all[static_cast<size_t>(k)];
        gc.phi0 = rep.values[static_cast<size_t>(cell / rep.n)];
        gc.theta0 = rep.values[static_cast<size_t>(cell % rep.n)];
        const State x0 = fault_state(qm.model, gc.phi0, gc.theta0, o.z0);
        ScenarioRunOptions ro;
        ro.controller = controller_options(o.controllers[c], o.gains);
        ro.loop = loop;
        ro.reference = ReferenceSource::kStandaloneHover;
        gc.standalone = figures_of(run_scenario(airframe, x0, ro));
        ro.reference = ReferenceSource::kPlanner;
        for (size_t p = 0; p < np; ++p) {
          ro.planner = hover_planner(rep.phi_pe[p], o.asmp_horizon, o.replanning);
          gc.planner.push_back(figures_of(run_scenario(airframe, x0, ro)));
        }
        // Elementwise best (FTMP_Simulation_Results.m, data/reference/README.md).
        RunFigures b = gc.planner[0];
        gc.best_att_index = 0;
        bool all_crashed = gc.planner[0].crash_time_s.has_value();
        for (size_t p = 1; p < np; ++p) {
          const RunFigures& f = gc.planner[p];
          if (f.max_attitude_error_rad < b.max_attitude_error_rad) {
            b.max_attitude_error_rad = f.max_attitude_error_rad;
            gc.best_att_index = static_cast<int>(p);
          }
          b.rmse_attitude_rad = std::fmin(b.rmse_attitude_rad, f.rmse_attitude_rad);
          b.rmse_target_rad = std::fmin(b.rmse_target_rad, f.rmse_target_rad);
          b.sat_time_s = std::fmin(b.sat_time_s, f.sat_time_s);
          b.sat_excess_max_N = std::fmin(b.sat_excess_max_N, f.sat_excess_max_N);
          if (std::abs(f.alt_err_signed_m) < std::abs(b.alt_err_signed_m)) b.alt_err_signed_m = f.alt_err_signed_m;
          all_crashed = all_crashed && f.crash_time_s.has_value();
        }
        if (!all_crashed) {
          b.crash_attitude = b.crash_ground = false;
          b.crash_time_s.reset();
          b.status = ClosedLoopStatus::kCompleted;
        }
        gc.planner_best = b;
      },
      progress ? std::function<void(long, long)>(progress) : std::function<void(long, long)>());

  int crashed = 0;
  for (size_t c = 0; c < nc; ++c) {
    GridController g;
    g.law = o.controllers[c];
    const auto b = static_cast<std::ptrdiff_t>(c * static_cast<size_t>(cells));
    g.cells.assign(all.begin() + b, all.begin() + b + cells);
    std::vector<const RunFigures*> sa, best;
    std::vector<std::vector<const RunFigures*>> per(np);
    for (const GridCell& gc : g.cells) {
      sa.push_back(&gc.standalone);
      best.push_back(&gc.planner_best);
      for (size_t p = 0; p < np; ++p) per[p].push_back(&gc.planner[p]);
    }
    g.standalone = grid_means(sa, o.duration);
    g.planner_best = grid_means(best, o.duration);
    for (size_t p = 0; p < np; ++p) g.planner.push_back(grid_means(per[p], o.duration));
    crashed += g.standalone.n_crash + g.planner_best.n_crash;
    rep.controllers.push_back(std::move(g));
  }
  std::ostringstream msg;
  if (!rep.phi_pe_rejected.empty()) {
    msg << "phi_PE candidates rejected by the Planner (not PE-feasible):";
    for (double p : rep.phi_pe_rejected) msg << " " << p / kScenarioDeg << " deg";
    msg << "; ";
    rep.status = ScenarioStatus::kPartial;
  }
  if (crashed > 0) {
    msg << crashed << " crashed cells (stand-alone + planner best, all controllers); ";
    rep.status = ScenarioStatus::kPartial;
  }
  rep.message = msg.str().empty() ? "ok" : msg.str();
  return rep;
}

// ------------------------------------------------------------------------- scenario II / III

WaypointScenarioOptions::WaypointScenarioOptions() { x0(kZ) = 3.0; }

void WaypointScenarioOptions::validate() const {
  const char* w = "WaypointScenarioOptions";
  if (!x0.allFinite()) bad(w, "x0", "a finite state", 0);
  if (!(x0(kZ) > 0)) bad(w, "x0.z", "> 0 (m)", x0(kZ));
  if (waypoints.empty() || waypoints.size() > static_cast<size_t>(kMaxWaypoints))
    bad(w, "waypoints", "1 .. 32 waypoints", static_cast<double>(waypoints.size()));
  for (const Waypoint& p : waypoints)
    if (!(std::isfinite(p.x) && std::isfinite(p.y))) bad(w, "waypoints", "finite coordinates (m)", p.x);
  if (!(std::isfinite(safe_zone_radius) && safe_zone_radius > 0)) bad(w, "safe_zone_radius", "> 0 (m)", safe_zone_radius);
  if (!(std::isfinite(switching_radius) && switching_radius > 0)) bad(w, "switching_radius", "> 0 (m)", switching_radius);
  if (!(std::isfinite(dt) && dt > 0)) bad(w, "dt", "finite and > 0 (s)", dt);
  if (!(std::isfinite(duration) && duration >= dt)) bad(w, "duration", "finite and >= dt (s)", duration);
  if (!(std::isfinite(phi_pe) && std::abs(phi_pe) < 0.5 * M_PI)) bad(w, "phi_pe", "finite, |phi_pe| < pi/2 (rad)", phi_pe);
  if (!std::isfinite(asmp_horizon)) bad(w, "asmp_horizon", "finite (s)", asmp_horizon);
  if (!(std::isfinite(position_gain) && position_gain > 0)) bad(w, "position_gain", "> 0 (rad/m)", position_gain);
  if (!(stop_after_arrival >= 0)) bad(w, "stop_after_arrival", ">= 0 (s)", stop_after_arrival);
  if (!(std::isfinite(obstacle_inflation) && obstacle_inflation >= 0))
    bad(w, "obstacle_inflation", "finite and >= 0 (m)", obstacle_inflation);
  if (controllers.empty()) bad(w, "controllers", "at least one law", 0);
}

WaypointReport run_waypoint_scenario(const Airframe& airframe, const WaypointScenarioOptions& o,
                                     const std::function<Recorder*(VirtualControl, bool)>& recorders) {
  o.validate();
  WaypointReport rep;
  const ClosedLoopOptions loop = loop_options(o.dt, o.duration, 0.0, std::numeric_limits<double>::infinity(), 1e-9);
  int failures = 0;
  for (VirtualControl law : o.controllers) {
    WaypointController wc;
    wc.law = law;
    ScenarioRunOptions ro;
    ro.controller = controller_options(law, o.gains);
    ro.loop = loop;
    ro.goal = o.waypoints.back();
    ro.track_goal = true;
    ro.safe_zone_radius = o.safe_zone_radius;
    ro.position_gain = o.position_gain;
    ro.obstacles = o.obstacles;
    ro.obstacle_inflation = o.obstacle_inflation;
    // With planner.
    ro.reference = ReferenceSource::kPlanner;
    ro.planner = o.planner_base;
    ro.planner.phi_pe = o.phi_pe;
    ro.planner.asmp_horizon = o.asmp_horizon;
    ro.planner.num_waypoints = static_cast<int>(o.waypoints.size());
    for (size_t i = 0; i < o.waypoints.size(); ++i) ro.planner.waypoints[i] = o.waypoints[i];
    ro.planner.safe_zone_radius = o.safe_zone_radius;
    ro.planner.switching_radius = o.switching_radius;
    Recorder* rec = recorders ? recorders(law, true) : nullptr;
    ro.stop_after_arrival = o.stop_after_arrival;  // ClosedLoopHooks::stop: one simulation
    const ScenarioRunReport r = run_scenario(airframe, o.x0, ro, rec);
    wc.planner = waypoint_side(r);
    if (!r.inside_at_end || r.loop.crash_time_s || r.collided) ++failures;
    if (o.run_standalone) {
      ScenarioRunOptions rs = ro;
      rs.reference = ReferenceSource::kStandalonePosition;
      rs.loop = loop;
      rs.stop_after_arrival = std::numeric_limits<double>::infinity();  // as before: full duration
      Recorder* rec2 = recorders ? recorders(law, false) : nullptr;
      wc.standalone = waypoint_side(run_scenario(airframe, o.x0, rs, rec2));
    }
    rep.controllers.push_back(std::move(wc));
  }
  if (failures > 0) {
    rep.status = ScenarioStatus::kPartial;
    rep.message = std::to_string(failures) +
                  " planner runs did not end inside the safe zone (or crashed / collided)";
  } else {
    rep.message = "ok";
  }
  return rep;
}

WaypointScenarioOptions scenario2_options() { return WaypointScenarioOptions{}; }

WaypointScenarioOptions scenario3_options(double inflation) {
  WaypointScenarioOptions o;
  // docs/authors-code.md A14: the authors' RRT* waypoints (0,0) -> ... -> (40,44).
  o.waypoints = {{2.95, 9.56}, {2.59, 24.14}, {15.81, 27.95}, {29.88, 27.92}, {34, 36}, {40, 44}};
  // The ten drawn obstacles [x_min, y_min, width, height] (m), docs/authors-code.md A13.
  o.obstacles = {{0, 35, 8, 5},   {10, 10, 7, 6}, {10, 0, 4, 8},  {19, 14, 7, 6}, {8, 17, 9, 7},
                 {10, 36, 7, 9},  {19, 30, 8, 5}, {20, 22, 12, 4}, {38, 20, 5, 6}, {36, 30, 5, 6}};
  o.obstacle_inflation = inflation;
  // Heading tolerance stays at the planner default 0 (exact eq. (34)): this route keeps only
  // 1.6-2 m from obstacles 7 and 9, and an accepted yaw error delta makes a leg of L = 14 m drift
  // L sin(delta) sideways (4.8 m at 20 deg); see PlannerOptions::heading_tolerance.
  // Cross-track control for the obstacle field: aim 2.5 m ahead on the route segment and switch
  // waypoints on the closest approach (PlannerOptions::lookahead_distance,
  // switch_on_closest_approach; the yaw-rate lag turns the PSMP mean force ~4 deg right, see
  // tests/planner/psmp_direction_test.cpp). Effect measured on this route: docs/results.md.
  o.planner_base.lookahead_distance = 2.5;
  o.planner_base.switch_on_closest_approach = true;
  o.duration = 200.0;
  o.dt = 5e-3;  // code: 5 ms
  return o;
}

RrtStarOptions scenario3_rrt_problem(std::uint32_t seed, double planning_inflation) {
  const WaypointScenarioOptions s3 = scenario3_options();
  RrtStarOptions o;
  o.x_min = -5;
  o.x_max = 50;
  o.y_min = -5;
  o.y_max = 50;
  for (const Obstacle& b : s3.obstacles) o.obstacles.push_back({b.x_min, b.y_min, b.width, b.height});
  o.inflation = planning_inflation;
  o.start = {s3.x0(kX), s3.x0(kY)};
  o.goal = {s3.waypoints.back().x, s3.waypoints.back().y};
  o.goal_tolerance = 0.5;
  o.range = 5.0;
  o.max_iterations = 3000;
  o.seed = seed;
  o.simplify = true;
  return o;
}

std::vector<Waypoint> waypoints_from_path(const PathReport& path) {
  std::vector<Waypoint> w;
  if (path.status != PathStatus::kSolved) return w;
  for (size_t i = 1; i < path.waypoints.size(); ++i) w.push_back({path.waypoints[i].x, path.waypoints[i].y});
  return w;
}

namespace {
/// Euclidean distance from (px, py) to the closed rectangle r.
double point_rect_distance(double px, double py, const Obstacle& r) noexcept {
  const double dx = std::fmax(std::fmax(r.x_min - px, 0.0), px - r.x_min - r.width);
  const double dy = std::fmax(std::fmax(r.y_min - py, 0.0), py - r.y_min - r.height);
  return std::hypot(dx, dy);
}
/// Euclidean distance from (px, py) to the segment a-b.
double point_segment_distance(double px, double py, const Waypoint& a, const Waypoint& b) noexcept {
  const double ux = b.x - a.x, uy = b.y - a.y, L2 = ux * ux + uy * uy;
  double t = L2 > 0 ? ((px - a.x) * ux + (py - a.y) * uy) / L2 : 0.0;
  t = std::fmin(1.0, std::fmax(0.0, t));
  return std::hypot(a.x + t * ux - px, a.y + t * uy - py);
}
/// Segment a-b meets the closed rectangle r (slab clipping of t in [0, 1]).
bool segment_meets_rect(const Waypoint& a, const Waypoint& b, const Obstacle& r) noexcept {
  double t0 = 0, t1 = 1;
  const double p[2] = {a.x, a.y}, d[2] = {b.x - a.x, b.y - a.y};
  const double lo[2] = {r.x_min, r.y_min}, hi[2] = {r.x_min + r.width, r.y_min + r.height};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0) {
      if (p[k] < lo[k] || p[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::fmax(t0, ta);
    t1 = std::fmin(t1, tb);
  }
  return t0 <= t1;
}
}  // namespace

double route_min_clearance(const Waypoint& start, const std::vector<Waypoint>& waypoints,
                           const std::vector<Obstacle>& obstacles) noexcept {
  // A segment and a convex polygon that do not meet are closest at an endpoint of the segment
  // or at a vertex of the polygon: min over those candidates.
  double best = std::numeric_limits<double>::infinity();
  Waypoint a = start;
  for (const Waypoint& b : waypoints) {
    for (const Obstacle& r : obstacles) {
      if (segment_meets_rect(a, b, r)) return 0.0;
      best = std::fmin(best, std::fmin(point_rect_distance(a.x, a.y, r), point_rect_distance(b.x, b.y, r)));
      const double xs[2] = {r.x_min, r.x_min + r.width}, ys[2] = {r.y_min, r.y_min + r.height};
      for (double x : xs)
        for (double y : ys) best = std::fmin(best, point_segment_distance(x, y, a, b));
    }
    a = b;
  }
  return best;
}

double route_length(const Waypoint& start, const std::vector<Waypoint>& waypoints) noexcept {
  double L = 0;
  Waypoint a = start;
  for (const Waypoint& b : waypoints) {
    L += std::hypot(b.x - a.x, b.y - a.y);
    a = b;
  }
  return L;
}

// ------------------------------------------------------------------------- scenario III: Table 4

void GovernorComparisonOptions::validate() const {
  const char* w = "GovernorComparisonOptions";
  base.validate();
  governor.validate();
  if (!(runs >= 1)) bad(w, "runs", ">= 1", runs);
  if (!(std::isfinite(position_noise_sd) && position_noise_sd >= 0))
    bad(w, "position_noise_sd", "finite and >= 0 (m)", position_noise_sd);
  if (!(std::isfinite(position_noise_period) && position_noise_period > 0))
    bad(w, "position_noise_period", "finite and > 0 (s)", position_noise_period);
  if (!(std::isfinite(governor_filter_wn) && governor_filter_wn > 0))
    bad(w, "governor_filter_wn", "finite and > 0 (rad/s)", governor_filter_wn);
  if (!(stop_after_arrival >= 0)) bad(w, "stop_after_arrival", ">= 0 (s)", stop_after_arrival);
}

std::array<Table4Row, 2> paper_table4() noexcept {
  // Nam et al. Table 4.
  return {{{"proposed motion planner", 0.0, 0.0136, 2.6141e-6, 1.2e-3},
           {"reference governor", 75.0, 0.0974, 4.068e-3, 0.21}}};
}

GovernorComparisonReport run_governor_comparison(const Airframe& airframe, const GovernorComparisonOptions& o,
                                                 const std::function<void(int, int)>& progress) {
  o.validate();
  const WaypointScenarioOptions& b = o.base;
  ScenarioRunOptions ro;
  ro.controller = controller_options(o.law, b.gains);
  ro.loop = loop_options(b.dt, b.duration, 0.0, std::numeric_limits<double>::infinity(), 1e-9);
  ro.goal = b.waypoints.back();
  ro.track_goal = true;
  ro.safe_zone_radius = b.safe_zone_radius;
  ro.obstacles = b.obstacles;
  ro.obstacle_inflation = b.obstacle_inflation;
  ro.stop_on_collision = o.stop_on_collision;
  ro.stop_after_arrival = o.stop_after_arrival;
  ro.planner = b.planner_base;
  ro.planner.phi_pe = b.phi_pe;
  ro.planner.asmp_horizon = b.asmp_horizon;
  ro.planner.num_waypoints = static_cast<int>(b.waypoints.size());
  for (size_t i = 0; i < b.waypoints.size(); ++i) ro.planner.waypoints[i] = b.waypoints[i];
  ro.planner.safe_zone_radius = b.safe_zone_radius;
  ro.planner.switching_radius = b.switching_radius;
  ro.governor = o.governor;
  ro.governor.switching_radius = b.switching_radius;
  ro.governor_filter_wn = o.governor_filter_wn;
  ro.position_noise_sd = o.position_noise_sd;
  ro.position_noise_period = o.position_noise_period;

  GovernorComparisonReport rep;
  std::vector<double> rmse[2];
  double sum[2] = {0, 0};
  ComparisonSide* sides[2] = {&rep.planner, &rep.governor};
  for (int k = 0; k < o.runs; ++k) {
    for (int side = 0; side < 2; ++side) {
      ScenarioRunOptions r = ro;
      r.reference = side == 0 ? ReferenceSource::kPlanner : ReferenceSource::kGovernor;
      r.noise_seed = o.noise_seed + static_cast<std::uint64_t>(k);
      const ScenarioRunReport rr = run_scenario(airframe, b.x0, r);
      ComparisonSide& cs = *sides[side];
      const WaypointSide ws = waypoint_side(rr);
      cs.per_run.push_back(ws);
      ++cs.runs;
      cs.collisions += rr.collided ? 1 : 0;
      cs.arrivals += rr.arrival_time_s ? 1 : 0;
      cs.crashes += rr.loop.crash_time_s ? 1 : 0;
      rmse[side].push_back(rr.loop.rmse_attitude_rad / kScenarioDeg);
      cs.compute_calls += rr.compute_calls;
      sum[side] += rr.compute_time_mean_s * static_cast<double>(rr.compute_calls);
      cs.compute_worst_s = std::fmax(cs.compute_worst_s, rr.compute_time_max_s);
      cs.governor_failed_solves += rr.governor_failed_solves;
      cs.per_run_compute_mean_s.push_back(rr.compute_time_mean_s);
      cs.per_run_compute_max_s.push_back(rr.compute_time_max_s);
    }
    if (progress) progress(k + 1, o.runs);
  }
  for (int side = 0; side < 2; ++side) {
    ComparisonSide& cs = *sides[side];
    cs.rmse_attitude_deg = sample_stats(rmse[side]);
    cs.collision_rate_percent = 100.0 * cs.collisions / static_cast<double>(cs.runs);
    cs.compute_mean_s = cs.compute_calls > 0 ? sum[side] / static_cast<double>(cs.compute_calls) : 0.0;
  }
  std::ostringstream msg;
  if (rep.planner.collisions > 0 || rep.planner.arrivals < rep.planner.runs) {
    rep.status = ScenarioStatus::kPartial;
    msg << "planner: " << rep.planner.collisions << " collisions, " << rep.planner.arrivals << "/" << rep.planner.runs
        << " arrivals; ";
  }
  msg << "governor: " << rep.governor.collisions << " collisions, " << rep.governor.arrivals << "/"
      << rep.governor.runs << " arrivals, " << rep.governor.governor_failed_solves << " failed solves";
  rep.message = msg.str();
  return rep;
}

}  // namespace ftmr
