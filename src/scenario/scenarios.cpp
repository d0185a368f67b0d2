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
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

/// Runs fn(i) for i in [0, n) on `threads` threads (the caller included); every result is
/// written by index, so the outcome does not depend on the thread count. The first exception
/// of fn or of progress (e.g. a caller cancelling) is rethrown after all threads have stopped.
/// `progress(done, n)` runs on the calling thread.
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

/// The fault model of spec.loop.failed_rotor; std::invalid_argument naming the airframe.
QuadFaultModel fault_model(const Airframe& airframe, const ScenarioSpec& spec) {
  const QuadFaultModelResult qm = quad_fault_model(airframe, spec.loop.failed_rotor);
  if (qm.status == QuadFaultModelStatus::kNotSymmetricQuadrotor || qm.status == QuadFaultModelStatus::kNoSuchRotor)
    throw std::invalid_argument("airframe '" + airframe.name + "': " + qm.message);
  return qm.model;
}

/// The case indices of the hooks' shard among 0 .. n - 1 (index % N == K), increasing.
std::vector<long> shard_cases(long n, const ScenarioHooks& hooks) {
  if (hooks.shard_count < 1 || hooks.shard_index < 0 || hooks.shard_index >= hooks.shard_count)
    throw std::invalid_argument("ScenarioHooks.shard_index / shard_count: expected 0 <= K < N, got " +
                                std::to_string(hooks.shard_index) + "/" + std::to_string(hooks.shard_count));
  std::vector<long> v;
  for (long i = hooks.shard_index; i < n; i += hooks.shard_count) v.push_back(i);
  return v;
}

/// A replayed case must be case `index` with `runs` runs, `flags` flags and `comparison`
/// comparison runs (each of run `index`).
void check_case(const ScenarioCase& cs, long index, size_t runs, size_t flags, size_t comparison = 0) {
  bool ok = cs.index == index && cs.runs.size() == runs && cs.flags.size() == flags &&
            cs.comparison.size() == comparison;
  for (const ComparisonRun& r : cs.comparison) ok = ok && r.index == index;
  if (!ok)
    throw std::invalid_argument("ScenarioHooks.replay: case " + std::to_string(index) + ": expected index " +
                                std::to_string(index) + " with " + std::to_string(runs) + " runs, " +
                                std::to_string(flags) + " flags and " + std::to_string(comparison) +
                                " comparison runs of that index (the spec's controllers, candidates and sides), got "
                                "index " + std::to_string(cs.index) + " with " + std::to_string(cs.runs.size()) +
                                " runs, " + std::to_string(cs.flags.size()) + " flags and " +
                                std::to_string(cs.comparison.size()) + " comparison runs");
}

/// Elementwise best over the candidates (FTMP_Simulation_Results.m, data/reference/README.md).
void best_of_candidates(GridCell& gc) {
  const size_t np = gc.planner.size();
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
}

void say(const ScenarioHooks& hooks, const std::string& line) {
  if (hooks.progress) hooks.progress(line);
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

const char* to_string(ScenarioStatus s) noexcept {
  switch (s) {
    case ScenarioStatus::kOk: return "ok";
    case ScenarioStatus::kPartial: return "partial";
    case ScenarioStatus::kNoResult: return "no_result";
    case ScenarioStatus::kEmpty: return "empty";
  }
  return "?";
}

namespace {

bool rejected(const RunFigures& f) noexcept { return f.status == ClosedLoopStatus::kSimulatorRejected; }

/// Counts the runs the simulator rejected; prefixes the message and downgrades the status:
/// kNoResult when every run was rejected, kPartial when some were.
template <class Status>
void account_rejections(long n_rejected, long n_runs, Status* status, std::string* message) {
  if (n_rejected == 0) return;
  const std::string what = std::to_string(n_rejected) + " of " + std::to_string(n_runs) +
                           " runs were rejected by the simulator (non-finite command or state; no figures)";
  if (n_rejected >= n_runs) {
    *status = ScenarioStatus::kNoResult;
    *message = "no result: " + what;
  } else {
    *status = ScenarioStatus::kPartial;
    *message = (*message == "ok" || message->empty()) ? what : what + "; " + *message;
  }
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

// ------------------------------------------------------------------------- scenario I

std::vector<double> hover_initial_rolls(const MonteCarloSpec& o) {
  if (o.runs < 1) throw std::invalid_argument("MonteCarloSpec.runs: expected >= 1, got " + std::to_string(o.runs));
  std::mt19937_64 gen(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> v;
  v.reserve(static_cast<size_t>(o.runs));
  for (int i = 0; i < o.runs; ++i) v.push_back(o.phi0_mean + o.phi0_sd * normal(gen));
  return v;
}

HoverMonteCarloReport run_hover_monte_carlo(const Airframe& airframe, const ScenarioSpec& spec,
                                            const ScenarioHooks& hooks) {
  ValidateOrThrow(spec, "ScenarioSpec");
  const MonteCarloSpec& o = spec.monte_carlo;
  const QuadFaultModel model = fault_model(airframe, spec);
  const PlannerOptions planner = planner_options(spec, spec.planner.phi_pe);
  // Validate the planner configuration once (throws "phi_pe: ..." if not PE-feasible).
  { Planner check(model, planner); }
  say(hooks, "scenario " + spec.name + ": " + std::to_string(o.runs) + " runs x " +
                 std::to_string(spec.controllers.size()) + " controllers x 2 ...");

  HoverMonteCarloReport rep;
  const std::vector<double> draws = hover_initial_rolls(o);
  const size_t nc = spec.controllers.size();
  const long nr = o.runs;
  rep.total_cases = nr;
  const std::vector<long> mine = shard_cases(nr, hooks);
  std::vector<ScenarioCase> cases(mine.size());
  parallel_for(static_cast<long>(mine.size()), hooks.threads, [&](long j) {
    const long i = mine[static_cast<size_t>(j)];
    ScenarioCase& cs = cases[static_cast<size_t>(j)];
    if (hooks.replay && hooks.replay(i, &cs)) {
      check_case(cs, i, 2 * nc, nc);
      return;
    }
    cs.index = i;
    cs.runs.resize(2 * nc);
    cs.flags.assign(nc, 0);
    const State x0 = fault_state(model, draws[static_cast<size_t>(i)], o.theta0, spec.x0(kZ));
    for (size_t c = 0; c < nc; ++c) {
      ScenarioRunOptions ro;
      ro.controller = controller_options(spec, spec.controllers[c]);
      ro.loop = spec.loop;
      ro.reference = ReferenceSource::kStandaloneHover;
      cs.runs[2 * c] = figures_of(simulate_run(airframe, x0, ro));
      ro.reference = ReferenceSource::kPlanner;
      ro.planner = planner;
      const ScenarioRunReport r = simulate_run(airframe, x0, ro);
      cs.runs[2 * c + 1] = figures_of(r);
      cs.flags[c] = r.initial_asmp_certified ? 0 : 1;
    }
  });
  for (long i : mine) {
    rep.phi0_rad.push_back(draws[static_cast<size_t>(i)]);
    rep.run_index.push_back(i);
  }
  const size_t m = mine.size();
  std::vector<RunFigures> sa(nc * m), pl(sa.size());
  std::vector<int> uncert(sa.size(), 0);
  for (size_t c = 0; c < nc; ++c)
    for (size_t j = 0; j < m; ++j) {
      sa[c * m + j] = cases[j].runs[2 * c];
      pl[c * m + j] = cases[j].runs[2 * c + 1];
      uncert[c * m + j] = cases[j].flags[c];
    }
  rep.cases = std::move(cases);
  int crashed = 0;
  for (size_t c = 0; c < nc; ++c) {
    HoverMonteCarloController hc;
    hc.law = spec.controllers[c];
    const auto b = static_cast<std::ptrdiff_t>(c * m);
    const auto e = b + static_cast<std::ptrdiff_t>(m);
    hc.standalone = summarise(std::vector<RunFigures>(sa.begin() + b, sa.begin() + e), {});
    hc.planner = summarise(std::vector<RunFigures>(pl.begin() + b, pl.begin() + e),
                           std::vector<int>(uncert.begin() + b, uncert.begin() + e));
    if (spec.paper == PaperFigures::kTable3ScenarioI)
      if (const auto t = paper_table3(hc.law)) {
        hc.paper_standalone_rmse_deg = t->scen1_standalone;
        hc.paper_planner_rmse_deg = t->scen1_planner;
      }
    crashed += hc.standalone.crashed + hc.planner.crashed;
    rep.controllers.push_back(std::move(hc));
  }
  if (crashed > 0) {
    rep.status = ScenarioStatus::kPartial;
    rep.message = std::to_string(crashed) + " runs crashed (included in the statistics over their window)";
  } else {
    rep.message = "ok";
  }
  long n_rejected = 0;
  for (size_t k = 0; k < sa.size(); ++k) n_rejected += rejected(sa[k]) + rejected(pl[k]);
  account_rejections(n_rejected, static_cast<long>(2 * sa.size()), &rep.status, &rep.message);
  return rep;
}

// ------------------------------------------------------------------------- scenario I-2

int grid_count(const GridSpec& o) noexcept {
  if (!(o.step > 0) || !(o.hi >= o.lo)) return 0;
  return static_cast<int>(std::floor((o.hi - o.lo) / o.step + 1e-9)) + 1;
}

GridReport run_grid(const Airframe& airframe, const ScenarioSpec& spec, const ScenarioHooks& hooks) {
  ValidateOrThrow(spec, "ScenarioSpec");
  const GridSpec& o = spec.grid;
  const QuadFaultModel model = fault_model(airframe, spec);
  GridReport rep;
  rep.n = grid_count(o);
  for (int i = 0; i < rep.n; ++i) rep.values.push_back(o.lo + i * o.step);
  std::vector<PlannerOptions> planners;
  for (double p : o.phi_pe) {
    try {
      const PlannerOptions po = planner_options(spec, p);
      Planner check(model, po);
      rep.phi_pe.push_back(p);
      planners.push_back(po);
    } catch (const std::invalid_argument&) {
      rep.phi_pe_rejected.push_back(p);
    }
  }
  if (rep.phi_pe.empty())
    throw std::invalid_argument("ScenarioSpec.grid.phi_pe: expected at least one PE-feasible candidate, got none");
  const size_t np = rep.phi_pe.size();
  const long cells = static_cast<long>(rep.n) * rep.n;
  const size_t nc = spec.controllers.size();
  say(hooks, "scenario " + spec.name + ": " + std::to_string(rep.n) + " x " + std::to_string(rep.n) + " cells x " +
                 std::to_string(nc) + " controllers x (1 + " + std::to_string(o.phi_pe.size()) + ") runs");
  rep.total_cases = cells;
  const std::vector<long> mine = shard_cases(cells, hooks);
  const size_t per = 1 + np;  // runs per controller in a case
  std::vector<ScenarioCase> cases(mine.size());
  const QuadFaultModelResult plant = quad_fault_model(airframe, spec.loop.failed_rotor);  // once, not per run
  long last_pct = -1;
  const std::function<void(long, long)> progress = [&](long done, long total) {
    const long pct = done * 100 / std::max(1L, total);
    if (pct / 5 != last_pct / 5) {
      say(hooks, "  " + std::to_string(pct) + " % (" + std::to_string(done) + "/" + std::to_string(total) + ")");
      last_pct = pct;
    }
  };
  parallel_for(
      static_cast<long>(mine.size()), hooks.threads,
      [&](long j) {
        const long cell = mine[static_cast<size_t>(j)];
        ScenarioCase& cs = cases[static_cast<size_t>(j)];
        if (hooks.replay && hooks.replay(cell, &cs)) {
          check_case(cs, cell, nc * per, 0);
          return;
        }
        cs.index = cell;
        cs.runs.resize(nc * per);
        const State x0 = fault_state(model, rep.values[static_cast<size_t>(cell / rep.n)],
                                     rep.values[static_cast<size_t>(cell % rep.n)], spec.x0(kZ));
        for (size_t c = 0; c < nc; ++c) {
          ScenarioRunOptions ro;
          ro.controller = controller_options(spec, spec.controllers[c]);
          ro.loop = spec.loop;
          ro.stop.pe_hold = o.early_end;
          ro.reference = ReferenceSource::kStandaloneHover;
          cs.runs[c * per] = figures_of(simulate_run(airframe, plant, x0, ro));
          ro.reference = ReferenceSource::kPlanner;
          for (size_t p = 0; p < np; ++p) {
            ro.planner = planners[p];
            cs.runs[c * per + 1 + p] = figures_of(simulate_run(airframe, plant, x0, ro));
          }
        }
      },
      hooks.progress ? progress : std::function<void(long, long)>());
  std::vector<GridCell> all;  // [controller][case]
  all.reserve(nc * mine.size());
  for (size_t c = 0; c < nc; ++c)
    for (const ScenarioCase& cs : cases) {
      GridCell gc;
      gc.index = cs.index;
      gc.phi0 = rep.values[static_cast<size_t>(cs.index / rep.n)];
      gc.theta0 = rep.values[static_cast<size_t>(cs.index % rep.n)];
      gc.standalone = cs.runs[c * per];
      gc.planner.assign(cs.runs.begin() + static_cast<std::ptrdiff_t>(c * per + 1),
                        cs.runs.begin() + static_cast<std::ptrdiff_t>(c * per + per));
      best_of_candidates(gc);
      all.push_back(std::move(gc));
    }
  const long ncells = static_cast<long>(mine.size());
  rep.cases = std::move(cases);

  int crashed = 0;
  for (size_t c = 0; c < nc; ++c) {
    GridController g;
    g.law = spec.controllers[c];
    if (spec.paper == PaperFigures::kAuthorsGrid) g.authors = authors_grid_means(g.law);
    const auto b = static_cast<std::ptrdiff_t>(c * static_cast<size_t>(ncells));
    g.cells.assign(all.begin() + b, all.begin() + b + ncells);
    std::vector<const RunFigures*> sa, best;
    std::vector<std::vector<const RunFigures*>> per(np);
    for (const GridCell& gc : g.cells) {
      sa.push_back(&gc.standalone);
      best.push_back(&gc.planner_best);
      for (size_t p = 0; p < np; ++p) per[p].push_back(&gc.planner[p]);
    }
    g.standalone = grid_means(sa, spec.loop.duration);
    g.planner_best = grid_means(best, spec.loop.duration);
    for (size_t p = 0; p < np; ++p) g.planner.push_back(grid_means(per[p], spec.loop.duration));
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
  long n_rejected = 0, n_runs = 0;
  for (const GridCell& gc : all) {
    n_rejected += rejected(gc.standalone);
    for (const RunFigures& f : gc.planner) n_rejected += rejected(f);
    n_runs += 1 + static_cast<long>(gc.planner.size());
  }
  account_rejections(n_rejected, n_runs, &rep.status, &rep.message);
  return rep;
}

// ------------------------------------------------------------------------- scenario II / III

FaultStart fault_start(const Airframe& airframe, const ScenarioSpec& spec) {
  FaultStart f;
  f.x0 = spec.x0;
  if (spec.kind != ScenarioKind::kWaypoint || !spec.waypoint.pre_failure) return f;
  HealthyFlightReport h = fly_healthy(airframe, spec.x0, *spec.waypoint.pre_failure);
  if (!h)
    throw std::runtime_error("ScenarioSpec.waypoint.pre_failure: the healthy flight before the failure did not "
                             "complete (" + h.message + ")");
  f.x0 = h.final_state;
  f.pre_failure = std::move(h);
  return f;
}

WaypointReport run_waypoint_scenario(const Airframe& airframe, const ScenarioSpec& spec, const ScenarioHooks& hooks) {
  ValidateOrThrow(spec, "ScenarioSpec");
  if (spec.planner.num_waypoints < 1)
    throw std::invalid_argument("ScenarioSpec.planner.waypoints: expected at least one waypoint, got none");
  const WaypointSpec& o = spec.waypoint;
  say(hooks, "scenario " + spec.name + ": " + std::to_string(spec.controllers.size()) + " controllers ...");
  WaypointReport rep;
  const FaultStart start = fault_start(airframe, spec);
  rep.pre_failure = start.pre_failure;
  int failures = 0;
  for (VirtualControl law : spec.controllers) {
    WaypointController wc;
    wc.law = law;
    if (spec.paper == PaperFigures::kTable3ScenarioII)
      if (const auto t = paper_table3(law)) {
        wc.paper_standalone_rmse_deg = t->scen2_standalone;
        wc.paper_planner_rmse_deg = t->scen2_planner;
      }
    ScenarioRunOptions ro;
    ro.controller = controller_options(spec, law);
    ro.loop = spec.loop;
    ro.planner = planner_options(spec, spec.planner.phi_pe);  // the route and the planner
    ro.position_gain = o.position_gain;
    ro.field = o.field;
    // With planner.
    ro.reference = ReferenceSource::kPlanner;
    ro.stop.after_arrival = o.stop_after_arrival;  // ClosedLoopHooks::stop: one simulation
    Recorder* rec = hooks.recorders ? hooks.recorders(law, true) : nullptr;
    const ScenarioRunReport r = simulate_run(airframe, start.x0, ro, rec);
    wc.planner = waypoint_side(r);
    if (!r.inside_at_end || r.loop.crash_time_s || r.collided) ++failures;
    if (o.run_standalone) {
      ScenarioRunOptions rs = ro;
      rs.reference = ReferenceSource::kStandalonePosition;
      rs.stop.after_arrival = std::numeric_limits<double>::infinity();  // full duration
      Recorder* rec2 = hooks.recorders ? hooks.recorders(law, false) : nullptr;
      wc.standalone = waypoint_side(simulate_run(airframe, start.x0, rs, rec2));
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
  long n_rejected = 0, n_runs = 0;
  for (const WaypointController& wc : rep.controllers) {
    n_rejected += rejected(wc.planner.figures);
    ++n_runs;
    if (wc.standalone) {
      n_rejected += rejected(wc.standalone->figures);
      ++n_runs;
    }
  }
  account_rejections(n_rejected, n_runs, &rep.status, &rep.message);
  return rep;
}

RrtStarOptions rrt_star_problem(const ScenarioSpec& spec) {
  if (!spec.waypoint.rrt_star)
    throw std::invalid_argument("ScenarioSpec.waypoint.rrt_star: expected an RRT* problem ([rrt_star] table), got none");
  if (spec.planner.num_waypoints < 1)
    throw std::invalid_argument("ScenarioSpec.planner.waypoints: expected a goal (the last waypoint), got none");
  RrtStarOptions o = *spec.waypoint.rrt_star;
  o.obstacles.clear();
  for (const Obstacle& b : spec.waypoint.field.obstacles) o.obstacles.push_back({b.x_min, b.y_min, b.width, b.height});
  o.start = {spec.x0(kX), spec.x0(kY)};
  const Waypoint& goal = spec.planner.waypoints[static_cast<size_t>(spec.planner.num_waypoints - 1)];
  o.goal = {goal.x, goal.y};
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

namespace {

/// The options both sides of a comparison share (route, field, noise, stops, law).
ScenarioRunOptions comparison_run_options(const ScenarioSpec& spec) {
  ValidateOrThrow(spec, "ScenarioSpec");
  if (!spec.governor_comparison)
    throw std::invalid_argument(
        "ScenarioSpec.governor_comparison: expected a comparison ([governor_comparison] table), got none");
  const GovernorComparisonSpec& o = *spec.governor_comparison;
  if (spec.planner.num_waypoints < 1)
    throw std::invalid_argument("ScenarioSpec.planner.waypoints: expected at least one waypoint, got none");
  ScenarioRunOptions ro;
  ro.controller = controller_options(spec, o.law);
  ro.loop = spec.loop;
  ro.planner = planner_options(spec, spec.planner.phi_pe);  // the route of both sides
  ro.field = spec.waypoint.field;
  ro.stop = o.stop;
  ro.governor = o.governor;
  ro.noise = o.noise;
  return ro;
}

/// Run k (noise seed noise.seed + k) of one side, timed.
ComparisonRun fly_comparison_run(const Airframe& airframe, const State& x0, const ScenarioRunOptions& ro,
                                 ReferenceSource source, long k) {
  ScenarioRunOptions r = ro;
  r.reference = source;
  r.noise.seed = ro.noise.seed + static_cast<std::uint64_t>(k);
  const ScenarioRunReport rr = simulate_run(airframe, x0, r);
  ComparisonRun c;
  c.index = k;
  c.side = waypoint_side(rr);
  c.compute_calls = rr.compute_calls;
  c.governor_failed_solves = rr.governor_failed_solves;
  c.timed = true;
  c.compute_mean_s = rr.compute_time_mean_s;
  c.compute_max_s = rr.compute_time_max_s;
  return c;
}

/// What a side accumulates before finish_side.
struct SideSums {
  std::vector<double> rmse_deg;
  double timed_sum_s = 0;  ///< sum of the call times of the timed runs
  long timed_calls = 0;
};

/// Adds run `r` into cs.
void add_run(ComparisonSide& cs, SideSums& sums, const ComparisonRun& r) {
  ++cs.runs;
  cs.collisions += r.side.collided ? 1 : 0;
  cs.arrivals += r.side.arrival_time_s ? 1 : 0;
  cs.crashes += r.side.figures.crash_time_s ? 1 : 0;
  sums.rmse_deg.push_back(r.side.figures.rmse_attitude_rad / kScenarioDeg);
  cs.compute_calls += r.compute_calls;
  cs.governor_failed_solves += r.governor_failed_solves;
  if (r.timed) {
    ++cs.timed_runs;
    sums.timed_sum_s += r.compute_mean_s * static_cast<double>(r.compute_calls);
    sums.timed_calls += r.compute_calls;
    cs.compute_worst_s = std::fmax(cs.compute_worst_s, r.compute_max_s);
  }
  cs.per_run.push_back(r);
}

void finish_side(ComparisonSide& cs, const SideSums& sums) {
  cs.rmse_attitude_deg = sample_stats(sums.rmse_deg);
  cs.collision_rate_percent = cs.runs > 0 ? 100.0 * cs.collisions / static_cast<double>(cs.runs) : 0.0;
  cs.compute_mean_s = sums.timed_calls > 0 ? sums.timed_sum_s / static_cast<double>(sums.timed_calls) : 0.0;
}

}  // namespace

GovernorComparisonReport run_governor_comparison(const Airframe& airframe, const ScenarioSpec& spec,
                                                 const ScenarioHooks& hooks) {
  const ScenarioRunOptions ro = comparison_run_options(spec);
  const GovernorComparisonSpec& o = *spec.governor_comparison;
  say(hooks, "scenario " + spec.name + ": planner vs reference governor (" + to_string(o.governor.variant) + "), " +
                 std::to_string(o.runs) + " runs each ...");

  GovernorComparisonReport rep;
  const FaultStart start = fault_start(airframe, spec);
  rep.pre_failure = start.pre_failure;
  rep.total_cases = o.runs;
  SideSums sums[2];
  ComparisonSide* sides[2] = {&rep.planner, &rep.governor};
  const std::vector<long> mine = shard_cases(o.runs, hooks);
  for (long k : mine) {
    ScenarioCase cs;
    if (hooks.replay && hooks.replay(k, &cs)) {
      check_case(cs, k, 0, 0, 2);
      for (ComparisonRun& r : cs.comparison) r.timed = false;  // figures from a shard: not measured here
    } else {
      cs.index = k;
      for (int side = 0; side < 2; ++side)
        cs.comparison.push_back(fly_comparison_run(
            airframe, start.x0, ro, side == 0 ? ReferenceSource::kPlanner : ReferenceSource::kGovernor, k));
    }
    for (int side = 0; side < 2; ++side) add_run(*sides[side], sums[side], cs.comparison[static_cast<size_t>(side)]);
    rep.cases.push_back(std::move(cs));
    say(hooks, "  run " + std::to_string(k + 1) + "/" + std::to_string(o.runs));
  }
  for (int side = 0; side < 2; ++side) {
    ComparisonSide& cs = *sides[side];
    finish_side(cs, sums[side]);
    if (spec.paper == PaperFigures::kTable4) cs.paper = paper_table4()[static_cast<size_t>(side)];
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

GovernorSweepReport run_governor_horizon_sweep(const Airframe& airframe, const ScenarioSpec& spec,
                                               const ScenarioHooks& hooks) {
  const ScenarioRunOptions base = comparison_run_options(spec);
  const GovernorComparisonSpec& o = *spec.governor_comparison;
  if (o.horizon_sweep_s.empty())
    throw std::invalid_argument("ScenarioSpec.governor_comparison.horizon_sweep_s: expected >= 1 horizon, got none");
  GovernorSweepReport rep;
  rep.variant = o.governor.variant;
  const FaultStart start = fault_start(airframe, spec);
  rep.pre_failure = start.pre_failure;
  std::ostringstream msg;
  for (double h : o.horizon_sweep_s) {
    ScenarioRunOptions ro = base;
    GovernorSweepPoint pt;
    pt.horizon_s = h;
    if (ro.governor.variant == GovernorVariant::kPredictive) {
      pt.horizon_steps = static_cast<int>(std::lround(h / ro.governor.predictive.period));
      ro.governor.predictive.horizon_steps = pt.horizon_steps;
      ro.governor.predictive.blocks = std::min(ro.governor.predictive.blocks, pt.horizon_steps);
    } else {
      pt.horizon_steps = 1;
      ro.governor.options.horizon = h;
    }
    say(hooks, "scenario " + spec.name + ": governor (" + to_string(o.governor.variant) + ") horizon " +
                   std::to_string(h) + " s, " + std::to_string(o.runs) + " runs ...");
    SideSums sums;
    for (int k = 0; k < o.runs; ++k)
      add_run(pt.governor, sums, fly_comparison_run(airframe, start.x0, ro, ReferenceSource::kGovernor, k));
    finish_side(pt.governor, sums);
    msg << (rep.points.empty() ? "" : "; ") << h << " s: " << pt.governor.collisions << " collisions, "
        << pt.governor.arrivals << "/" << pt.governor.runs << " arrivals";
    rep.points.push_back(pt);
  }
  rep.message = msg.str();
  return rep;
}

}  // namespace ftmr
