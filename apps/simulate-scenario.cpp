// simulate-scenario: the simulation scenarios of Nam et al. Section 5 for the quadrotor that has
// lost rotor R4, under the NDI FTC (PD / SMC / BSC), stand-alone and with the fault-tolerant
// motion planner (Algorithm 1):
//   I    hover Monte Carlo, phi0 ~ N(20 deg, 10 deg): attitude RMSE mean +- sd (Table 3);
//   I-2  initial-condition grid phi0, theta0 in [-40, 40] deg: maximum attitude error,
//        saturation excess/time, crashes (Figs. 14-19), compared with the authors' data;
//   II   waypoint flight to (25, -10) with a 2 m safe zone: arrival time, final distance;
//   III  the waypoint route through the obstacle field (the authors' precomputed list, or
//        planned here with OMPL RRT*: --waypoints rrtstar): collisions, arrival.
// Summary on stdout (JSON with --json, never NaN: null + reason), progress on stderr,
// per-run / per-cell CSV and time series into --out (written to a temp name, then renamed).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/scenario/scenarios.hpp"
#include "ftmr/sim/recorder.hpp"

using json = nlohmann::json;
using namespace ftmr;

namespace {

constexpr double kDeg = kScenarioDeg;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json opt_num(const std::optional<double>& v, const char* reason_if_empty, json* reason_sink, const char* key) {
  if (v && std::isfinite(*v)) return json(*v);
  if (reason_sink) (*reason_sink)[key] = reason_if_empty;
  return json(nullptr);
}

/// Writes `text` to path + ".tmp", then renames it to path.
void write_atomic(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("--out: cannot write '" + tmp.string() + "'");
    f << text;
    f.flush();
    if (!f) {
      f.close();
      std::filesystem::remove(tmp);
      throw std::runtime_error("--out: write failed for '" + tmp.string() + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("--out: cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  }
}

json figures_json(const RunFigures& f) {
  json j;
  j["status"] = to_string(f.status);
  j["rmse_attitude_deg"] = num(f.rmse_attitude_rad / kDeg);
  j["rmse_target_deg"] = num(f.rmse_target_rad / kDeg);
  j["att_err_max_deg"] = num(f.max_attitude_error_rad / kDeg);
  j["alt_err_signed_m"] = num(f.alt_err_signed_m);
  j["sat_excess_max_N"] = num(f.sat_excess_max_N);
  j["sat_time_s"] = num(f.sat_time_s);
  j["crash_attitude"] = f.crash_attitude;
  j["crash_ground"] = f.crash_ground;
  j["crash_time_s"] = f.crash_time_s ? num(*f.crash_time_s) : json(nullptr);
  j["controller_fail_steps"] = f.controller_fail_steps;
  return j;
}

json stats_json(const SampleStats& s) {
  return {{"n", s.n}, {"mean", num(s.mean)}, {"sd", num(s.sd)}, {"min", num(s.min)}, {"max", num(s.max)}};
}

json means_json(const GridMeans& m) {
  return {{"n", m.n},
          {"att_err_max_deg_mean", num(m.att_err_max_deg)},
          {"alt_err_abs_m_mean", num(m.alt_err_abs_m)},
          {"sat_excess_max_N_mean", num(m.sat_excess_max_N)},
          {"sat_time_s_mean", num(m.sat_time_s)},
          {"sat_time_percent", num(m.sat_time_percent)},
          {"frac_att_err_le_45deg", num(m.frac_att_err_le_45deg)},
          {"n_crash", m.n_crash}};
}

const Table3Row* table3_row(VirtualControl law) {
  static const std::array<Table3Row, 3> t = paper_table3();
  for (const Table3Row& r : t)
    if (r.law == law) return &r;
  return nullptr;
}

// docs/authors-code.md A19 (grid I-2 means): authors' means over 81 x 81 (deg, %).
struct AuthorsGrid {
  double sa_att, pl_att, sa_sat_pct, pl_sat_pct;
};
AuthorsGrid authors_grid(VirtualControl law) {
  switch (law) {
    case VirtualControl::kPD: return {43.1, 20.8, 4.05, 0.75};
    case VirtualControl::kSMC: return {41.6, 20.5, 30.1, 0.54};
    case VirtualControl::kBSC: return {41.3, 20.3, 22.6, 0.71};
  }
  return {0, 0, 0, 0};
}

// Text-report number: fixed notation with `digits` decimals ("" if not finite).
std::string txt_num(double v, int digits = 2) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string csv_num(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

struct Cli {
  std::string scenario = "I";
  std::string airframe = std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml";
  std::string controller = "all";
  int runs = 100;
  bool runs_given = false;           // --runs on the command line (III --compare-governor: default 25)
  bool compare_governor = false;
  std::uint64_t noise_seed = 1;
  double noise_sd = 0.01;
  std::string governor_set = "exact";
  std::uint64_t seed = 1;
  double grid_step_deg = 1.0;
  double grid_range_deg = 40.0;
  std::string upstream = std::string(FTMR_DATA_DIR) + "/reference/upstream_grid.json";
  std::string out;
  bool as_json = false;
  std::string gains = "paper";
  int threads = 2;
  bool replan = false;
  double dt = 0, duration = 0;
  double window_end = 6.0;
  double excess_threshold = 1e-9;
  double inflation = 0.2;
  double phi_pe_deg = 40.0;
  double asmp_horizon = -1;  // < 0: scenario default
  int record_every = 10;     // II, III time series: keep every k-th step
  double heading_tol_deg = -1;  // < 0: scenario default (II and III: 0, PlannerOptions default)
  std::string waypoints = "authors";  // III: authors | rrtstar
  std::uint32_t rrt_seed = 1;
  double rrt_inflation = kScenario3PlanningInflation;
  int rrt_iterations = 3000;
};

std::vector<VirtualControl> laws_of(const std::string& s) {
  if (s == "PD") return {VirtualControl::kPD};
  if (s == "SMC") return {VirtualControl::kSMC};
  if (s == "BSC") return {VirtualControl::kBSC};
  if (s == "all") return {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC};
  throw std::invalid_argument("--controller: expected PD, SMC, BSC or all, got '" + s + "'");
}

int run(const Cli& c) {
  const std::vector<VirtualControl> laws = laws_of(c.controller);
  GainPreset gains;
  if (c.gains == "paper") gains = GainPreset::kPaper;
  else if (c.gains == "code") gains = GainPreset::kCode;
  else throw std::invalid_argument("--gains: expected paper or code, got '" + c.gains + "'");
  if (c.runs < 1) throw std::invalid_argument("--runs: expected >= 1, got " + std::to_string(c.runs));
  if (c.record_every < 1)
    throw std::invalid_argument("--record-every: expected >= 1, got " + std::to_string(c.record_every));
  if (c.threads < 1) throw std::invalid_argument("--threads: expected >= 1, got " + std::to_string(c.threads));
  if (!(c.dt >= 0 && std::isfinite(c.dt))) throw std::invalid_argument("--dt: expected >= 0 (0 = scenario default)");
  if (!(c.duration >= 0 && std::isfinite(c.duration)))
    throw std::invalid_argument("--duration: expected >= 0 (0 = scenario default)");
  std::filesystem::path out;
  if (!c.out.empty()) {
    out = c.out;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec || !std::filesystem::is_directory(out))
      throw std::invalid_argument("--out: expected a writable directory, got '" + c.out + "'");
  }
  Airframe airframe;
  try {
    airframe = load_airframe(c.airframe);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("--airframe: ") + e.what());
  }
  // CSV command columns are in N when the commands are rotor thrusts (thrust_coefficient 1).
  bool thrust_commands = true;
  for (const Rotor& r : airframe.rotors) thrust_commands = thrust_commands && r.thrust_coefficient == 1.0;
  const std::string cmd_unit = thrust_commands ? "N" : "";

  json j;
  j["scenario"] = c.scenario;
  j["airframe"] = c.airframe;
  j["gains"] = to_string(gains);
  std::ostringstream text;

  if (c.scenario == "I") {
    HoverMonteCarloOptions o;
    o.runs = c.runs;
    o.seed = c.seed;
    o.controllers = laws;
    o.gains = gains;
    o.threads = c.threads;
    o.replanning = c.replan;
    o.metrics_end = c.window_end;
    o.excess_threshold = c.excess_threshold;
    o.phi_pe = c.phi_pe_deg * kDeg;
    if (c.dt > 0) o.dt = c.dt;
    if (c.duration > 0) o.duration = c.duration;
    if (c.asmp_horizon >= 0) o.asmp_horizon = c.asmp_horizon;
    std::cerr << "scenario I: " << o.runs << " runs x " << laws.size() << " controllers x 2 ...\n";
    const HoverMonteCarloReport r = run_hover_monte_carlo(airframe, o);
    j["status"] = r.status == ScenarioStatus::kOk ? "ok" : "partial";
    j["message"] = r.message;
    j["settings"] = {{"runs", o.runs}, {"seed", o.seed}, {"phi0_mean_deg", o.phi0_mean / kDeg},
                     {"phi0_sd_deg", o.phi0_sd / kDeg}, {"dt_s", o.dt}, {"duration_s", o.duration},
                     {"rmse_window_s", {o.metrics_start, o.metrics_end}}, {"phi_pe_deg", o.phi_pe / kDeg},
                     {"asmp_horizon_s", o.asmp_horizon}, {"replanning", o.replanning}};
    text << "Scenario I (" << o.runs << " runs, seed " << o.seed << ", RMSE window [" << o.metrics_start << ", "
         << o.metrics_end << "] s), attitude RMSE deg mean +- sd   [paper Table 3]\n";
    for (const HoverMonteCarloController& hc : r.controllers) {
      const Table3Row* t = table3_row(hc.law);
      json cj;
      cj["standalone"] = {{"rmse_deg", stats_json(hc.standalone.rmse_deg)},
                          {"rmse_target_deg", stats_json(hc.standalone.rmse_target_deg)},
                          {"sat_excess_max_N", stats_json(hc.standalone.sat_excess_N)},
                          {"sat_time_s", stats_json(hc.standalone.sat_time_s)},
                          {"crashed", hc.standalone.crashed},
                          {"paper_table3_rmse_deg", t ? json(t->scen1_standalone) : json(nullptr)}};
      cj["planner"] = {{"rmse_deg", stats_json(hc.planner.rmse_deg)},
                       {"rmse_target_deg", stats_json(hc.planner.rmse_target_deg)},
                       {"sat_excess_max_N", stats_json(hc.planner.sat_excess_N)},
                       {"sat_time_s", stats_json(hc.planner.sat_time_s)},
                       {"crashed", hc.planner.crashed},
                       {"uncertified_first_asmp", hc.planner.uncertified_asmp},
                       {"paper_table3_rmse_deg", t ? json(t->scen1_planner) : json(nullptr)}};
      j["controllers"][to_string(hc.law)] = cj;
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "  %-4s stand-alone %6.3f +- %6.3f [%6.3f]   planner vs phi_PE %6.3f +- %6.3f [%6.3f]   "
                    "planner tracking %6.3f +- %6.3f\n",
                    to_string(hc.law), hc.standalone.rmse_deg.mean, hc.standalone.rmse_deg.sd,
                    t ? t->scen1_standalone : 0.0, hc.planner.rmse_target_deg.mean, hc.planner.rmse_target_deg.sd,
                    t ? t->scen1_planner : 0.0, hc.planner.rmse_deg.mean, hc.planner.rmse_deg.sd);
      text << buf;
    }
    if (!out.empty()) {
      std::ostringstream csv;
      csv << "controller,run,phi0_deg,side,rmse_deg,rmse_target_deg,att_err_max_deg,sat_excess_max_N,sat_time_s,crash_time_s\n";
      for (const HoverMonteCarloController& hc : r.controllers)
        for (size_t i = 0; i < r.phi0_rad.size(); ++i)
          for (int side = 0; side < 2; ++side) {
            const RunFigures& f = side == 0 ? hc.standalone.runs[i] : hc.planner.runs[i];
            csv << to_string(hc.law) << "," << i << "," << csv_num(r.phi0_rad[i] / kDeg) << ","
                << (side == 0 ? "standalone" : "planner") << "," << csv_num(f.rmse_attitude_rad / kDeg) << ","
                << csv_num(f.rmse_target_rad / kDeg) << ","
                << csv_num(f.max_attitude_error_rad / kDeg) << "," << csv_num(f.sat_excess_max_N) << ","
                << csv_num(f.sat_time_s) << "," << (f.crash_time_s ? csv_num(*f.crash_time_s) : "") << "\n";
          }
      write_atomic(out / "scenario_I_runs.csv", csv.str());
    }
  } else if (c.scenario == "I-2") {
    GridOptions o;
    if (!(std::isfinite(c.grid_step_deg) && c.grid_step_deg > 0))
      throw std::invalid_argument("--grid-step: expected > 0 (deg), got " + std::to_string(c.grid_step_deg));
    if (!(std::isfinite(c.grid_range_deg) && c.grid_range_deg >= 0 && c.grid_range_deg < 90))
      throw std::invalid_argument("--grid-range: expected 0 <= range < 90 (deg)");
    o.step = c.grid_step_deg * kDeg;
    o.lo = -c.grid_range_deg * kDeg;
    o.hi = c.grid_range_deg * kDeg;
    o.controllers = laws;
    o.gains = gains;
    o.threads = c.threads;
    o.replanning = c.replan;
    o.excess_threshold = c.excess_threshold;
    if (c.dt > 0) o.dt = c.dt;
    if (c.duration > 0) o.duration = c.duration;
    if (c.asmp_horizon >= 0) o.asmp_horizon = c.asmp_horizon;
    const int n = grid_count(o);
    std::cerr << "scenario I-2: " << n << " x " << n << " cells x " << laws.size() << " controllers x (1 + "
              << o.phi_pe.size() << ") runs\n";
    long last_pct = -1;
    const GridReport r = run_grid(airframe, o, [&](long done, long total) {
      const long pct = done * 100 / std::max(1L, total);
      if (pct / 5 != last_pct / 5) {
        std::cerr << "  " << pct << " % (" << done << "/" << total << ")\n";
        last_pct = pct;
      }
    });
    j["status"] = r.status == ScenarioStatus::kOk ? "ok" : "partial";
    j["message"] = r.message;
    json pe = json::array(), rej = json::array();
    for (double p : r.phi_pe) pe.push_back(p / kDeg);
    for (double p : r.phi_pe_rejected) rej.push_back(p / kDeg);
    j["settings"] = {{"cells_per_axis", r.n}, {"step_deg", c.grid_step_deg}, {"range_deg", c.grid_range_deg},
                     {"dt_s", o.dt}, {"duration_s", o.duration}, {"phi_pe_deg", pe},
                     {"phi_pe_rejected_deg", rej}, {"asmp_horizon_s", o.asmp_horizon},
                     {"replanning", o.replanning}, {"excess_threshold_N", o.excess_threshold}};
    const UpstreamComparison up = compare_with_upstream(r, o, c.upstream);
    j["upstream"] = {{"path", c.upstream}, {"status", to_string(up.status)}, {"message", up.message},
                     {"cells", up.cells}};
    text << "Scenario I-2 (" << r.n << " x " << r.n << ", step " << c.grid_step_deg
         << " deg): means, stand-alone -> planner best   [authors' 81x81 means, docs/authors-code.md A19]\n";
    for (const GridController& g : r.controllers) {
      const AuthorsGrid a = authors_grid(g.law);
      json cj;
      cj["standalone"] = means_json(g.standalone);
      cj["planner_best"] = means_json(g.planner_best);
      for (size_t p = 0; p < r.phi_pe.size(); ++p)
        cj["planner_by_phi_pe"][csv_num(r.phi_pe[p] / kDeg)] = means_json(g.planner[p]);
      cj["authors_81x81"] = {{"standalone_att_err_deg", a.sa_att}, {"planner_att_err_deg", a.pl_att},
                             {"standalone_sat_time_percent", a.sa_sat_pct},
                             {"planner_sat_time_percent", a.pl_sat_pct}};
      j["controllers"][to_string(g.law)] = cj;
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "  %-4s att_err_max %6.2f -> %6.2f deg [%5.1f -> %5.1f]   sat time %6.2f -> %5.2f %% [%5.2f -> "
                    "%4.2f]   sat excess %5.3f -> %5.3f N   crashes %d -> %d\n",
                    to_string(g.law), g.standalone.att_err_max_deg, g.planner_best.att_err_max_deg, a.sa_att, a.pl_att,
                    g.standalone.sat_time_percent, g.planner_best.sat_time_percent, a.sa_sat_pct, a.pl_sat_pct,
                    g.standalone.sat_excess_max_N, g.planner_best.sat_excess_max_N, g.standalone.n_crash,
                    g.planner_best.n_crash);
      text << buf;
    }
    if (up) {
      text << "  upstream comparison at the same " << up.cells << " cells (theirs | ours):\n";
      for (const UpstreamControllerComparison& cc : up.controllers) {
        json uj;
        uj["standalone"] = {{"theirs", means_json(cc.standalone.theirs)}, {"ours", means_json(cc.standalone.ours)}};
        uj["planner_best"] = {{"theirs", means_json(cc.planner_best.theirs)},
                              {"ours", means_json(cc.planner_best.ours)}};
        for (const auto& pp : cc.planner_by_phi_pe)
          uj["planner_by_phi_pe"][csv_num(pp.first / kDeg)] = {{"theirs", means_json(pp.second.theirs)},
                                                               {"ours", means_json(pp.second.ours)}};
        j["upstream"]["controllers"][to_string(cc.law)] = uj;
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "    %-4s stand-alone att %6.2f | %6.2f deg, excess %5.3f | %5.3f N, sat %5.2f | %5.2f %%;  "
                      "planner att %6.2f | %6.2f deg, excess %5.3f | %5.3f N, sat %5.2f | %5.2f %%\n",
                      to_string(cc.law), cc.standalone.theirs.att_err_max_deg, cc.standalone.ours.att_err_max_deg,
                      cc.standalone.theirs.sat_excess_max_N, cc.standalone.ours.sat_excess_max_N,
                      cc.standalone.theirs.sat_time_percent, cc.standalone.ours.sat_time_percent,
                      cc.planner_best.theirs.att_err_max_deg, cc.planner_best.ours.att_err_max_deg,
                      cc.planner_best.theirs.sat_excess_max_N, cc.planner_best.ours.sat_excess_max_N,
                      cc.planner_best.theirs.sat_time_percent, cc.planner_best.ours.sat_time_percent);
        text << buf;
      }
    } else {
      text << "  upstream comparison skipped: " << up.message << "\n";
    }
    if (!out.empty()) {
      for (const GridController& g : r.controllers) {
        std::ostringstream csv;
        csv << "phi0_deg,theta0_deg,side,att_err_max_deg,alt_err_signed_m,sat_excess_max_N,sat_time_s,crash_"
               "attitude,crash_ground,crash_time_s\n";
        auto row = [&](const GridCell& cell, const std::string& side, const RunFigures& f) {
          csv << csv_num(cell.phi0 / kDeg) << "," << csv_num(cell.theta0 / kDeg) << "," << side << ","
              << csv_num(f.max_attitude_error_rad / kDeg) << "," << csv_num(f.alt_err_signed_m) << ","
              << csv_num(f.sat_excess_max_N) << "," << csv_num(f.sat_time_s) << "," << int(f.crash_attitude) << ","
              << int(f.crash_ground) << "," << (f.crash_time_s ? csv_num(*f.crash_time_s) : "") << "\n";
        };
        for (const GridCell& cell : g.cells) {
          row(cell, "standalone", cell.standalone);
          for (size_t p = 0; p < r.phi_pe.size(); ++p)
            row(cell, "planner_" + csv_num(r.phi_pe[p] / kDeg), cell.planner[p]);
          row(cell, "planner_best", cell.planner_best);
        }
        write_atomic(out / ("scenario_I-2_" + std::string(to_string(g.law)) + ".csv"), csv.str());
      }
    }
  } else if (c.scenario == "II" || c.scenario == "III") {
    const bool three = c.scenario == "III";
    if (!(std::isfinite(c.inflation) && c.inflation >= 0))
      throw std::invalid_argument("--inflation: expected >= 0 (m)");
    WaypointScenarioOptions o = three ? scenario3_options(c.inflation) : scenario2_options();
    o.controllers = laws;
    o.gains = gains;
    o.phi_pe = c.phi_pe_deg * kDeg;
    if (c.dt > 0) o.dt = c.dt;
    if (c.duration > 0) o.duration = c.duration;
    if (c.asmp_horizon >= 0) o.asmp_horizon = c.asmp_horizon;
    if (!(std::isfinite(c.heading_tol_deg) && c.heading_tol_deg < 180))
      throw std::invalid_argument("--heading-tol: expected < 180 (deg; < 0 = scenario default), got " +
                                  std::to_string(c.heading_tol_deg));
    if (c.heading_tol_deg >= 0) o.planner_base.heading_tolerance = c.heading_tol_deg * kDeg;
    if (c.waypoints != "authors" && c.waypoints != "rrtstar")
      throw std::invalid_argument("--waypoints: expected authors or rrtstar, got '" + c.waypoints + "'");
    if (!three && c.waypoints != "authors")
      throw std::invalid_argument("--waypoints: expected authors for scenario II (rrtstar plans scenario III only)");
    const Waypoint start{o.x0(kX), o.x0(kY)};
    json route;
    route["source"] = c.waypoints;
    if (three && c.waypoints == "rrtstar") {
      RrtStarOptions rp = scenario3_rrt_problem(c.rrt_seed, c.rrt_inflation);
      rp.max_iterations = c.rrt_iterations;
      if (!(std::isfinite(c.rrt_inflation) && c.rrt_inflation >= 0))
        throw std::invalid_argument("--rrt-inflation: expected finite and >= 0 (m), got " + std::to_string(c.rrt_inflation));
      if (c.rrt_iterations < 1)
        throw std::invalid_argument("--rrt-iterations: expected >= 1, got " + std::to_string(c.rrt_iterations));
      if (c.rrt_seed < 1) throw std::invalid_argument("--rrt-seed: expected >= 1, got 0");
      std::cerr << "scenario III: RRT* (seed " << c.rrt_seed << ", inflation " << c.rrt_inflation << " m, "
                << c.rrt_iterations << " iterations) ...\n";
      const PathReport pr = plan_rrt_star(rp);
      route["rrt_status"] = to_string(pr.status);
      route["rrt_message"] = pr.message;
      route["rrt_seed"] = c.rrt_seed;
      route["rrt_planning_inflation_m"] = c.rrt_inflation;
      route["rrt_iterations"] = pr.iterations;
      route["rrt_planning_time_ms"] = num(pr.planning_time_ms);
      route["rrt_raw_waypoints"] = pr.raw_waypoints;
      route["rrt_raw_length_m"] = num(pr.raw_length_m);
      if (pr.status != PathStatus::kSolved)
        throw std::invalid_argument("--waypoints rrtstar: RRT* did not solve scenario III: " + pr.message);
      o.waypoints = waypoints_from_path(pr);
      if (o.waypoints.size() > static_cast<size_t>(kMaxWaypoints))
        throw std::invalid_argument("--waypoints rrtstar: " + std::to_string(o.waypoints.size()) +
                                    " waypoints, expected <= " + std::to_string(kMaxWaypoints));
    }
    route["length_m"] = num(route_length(start, o.waypoints));
    if (three) route["min_clearance_m"] = num(route_min_clearance(start, o.waypoints, o.obstacles));
    if (c.compare_governor) {
      if (!three) throw std::invalid_argument("--compare-governor: expected --scenario III, got " + c.scenario);
      GovernorComparisonOptions g;
      g.base = o;
      g.runs = c.runs_given ? c.runs : 25;
      if (g.runs < 1) throw std::invalid_argument("--runs: expected >= 1, got " + std::to_string(g.runs));
      g.noise_seed = c.noise_seed;
      g.position_noise_sd = c.noise_sd;
      g.law = laws.size() == 1 ? laws.front() : VirtualControl::kPD;  // "all": PD as in Fig. 22
      if (c.governor_set == "exact") g.governor.input_set = GovernorInputSet::kExactRotorLimits;
      else if (c.governor_set == "code") g.governor.input_set = GovernorInputSet::kCodeBox;
      else throw std::invalid_argument("--governor-set: expected exact or code, got '" + c.governor_set + "'");
      std::cerr << "scenario III: planner vs reference governor, " << g.runs << " runs each ...\n";
      const GovernorComparisonReport r = run_governor_comparison(airframe, g, [](int k, int n) {
        std::cerr << "  run " << k << "/" << n << "\n";
      });
      j["status"] = r.status == ScenarioStatus::kOk ? "ok" : "partial";
      j["message"] = r.message;
      j["route"] = route;
      j["settings"] = {{"runs", g.runs}, {"noise_seed", g.noise_seed}, {"position_noise_sd_m", g.position_noise_sd},
                       {"position_noise_period_s", g.position_noise_period}, {"controller", to_string(g.law)},
                       {"dt_s", o.dt}, {"duration_s", o.duration}, {"governor_period_s", g.governor.period},
                       {"governor_horizon_s", g.governor.horizon}, {"governor_input_set", to_string(g.governor.input_set)},
                       {"governor_method", to_string(g.governor.method)}, {"governor_filter_wn", g.governor_filter_wn},
                       {"stop_on_collision", g.stop_on_collision}, {"stop_after_arrival_s", g.stop_after_arrival}};
      const auto paper = paper_table4();
      auto side = [&](const char* name, const ComparisonSide& s, const Table4Row& p) {
        json sj;
        sj["runs"] = s.runs;
        sj["collisions"] = s.collisions;
        sj["collision_rate_percent"] = num(s.collision_rate_percent);
        sj["arrivals"] = s.arrivals;
        sj["crashes"] = s.crashes;
        sj["rmse_attitude_deg_mean"] = num(s.rmse_attitude_deg.mean);
        sj["rmse_attitude_deg_sd"] = num(s.rmse_attitude_deg.sd);
        sj["compute_mean_s"] = num(s.compute_mean_s);
        sj["compute_worst_s"] = num(s.compute_worst_s);
        sj["compute_calls"] = s.compute_calls;
        sj["governor_failed_solves"] = s.governor_failed_solves;
        sj["paper_table4"] = {{"collision_rate_percent", p.collision_percent}, {"rmse_attitude_deg", p.rmse_deg},
                              {"mean_s", p.mean_s}, {"worst_s", p.worst_s}};
        json runs = json::array();
        for (size_t i = 0; i < s.per_run.size(); ++i) {
          const WaypointSide& w = s.per_run[i];
          runs.push_back({{"collided", w.collided}, {"collision_obstacle", w.collision_obstacle},
                          {"arrived", w.arrival_time_s.has_value()}, {"final_distance_m", num(w.final_distance_m)},
                          {"min_clearance_m", num(w.min_clearance_m)}, {"t_end_s", num(w.t_end_s)},
                          {"rmse_attitude_deg", num(w.figures.rmse_attitude_rad / kDeg)},
                          {"compute_mean_s", num(s.per_run_compute_mean_s[i])},
                          {"compute_max_s", num(s.per_run_compute_max_s[i])}});
        }
        sj["per_run"] = runs;
        j["comparison"][name] = sj;
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "  %-18s %5.1f %% (%d/%d) [%4.0f %%]  %8.4f deg [%6.4f]  %9.3g s [%9.3g]  %9.3g s [%6.3g]  "
                      "arrivals %d/%d\n",
                      name, s.collision_rate_percent, s.collisions, s.runs, p.collision_percent, s.rmse_attitude_deg.mean,
                      p.rmse_deg, s.compute_mean_s, p.mean_s, s.compute_worst_s, p.worst_s, s.arrivals, s.runs);
        text << buf;
      };
      text << "Scenario III, Table 4: " << to_string(g.law) << ", " << g.runs << " runs, position noise "
           << g.position_noise_sd << " m / " << g.position_noise_period * 1e3 << " ms (seed " << g.noise_seed
           << "), governor set " << to_string(g.governor.input_set) << "; [paper]\n"
           << "  side               collision rate          attitude RMSE          mean time/step         "
              "worst time/step\n";
      side("planner", r.planner, paper[0]);
      side("governor", r.governor, paper[1]);
      text << "  (planner: Planner::step() per " << o.dt * 1e3 << " ms sample; governor: both NLopt solves per "
           << g.governor.period * 1e3 << " ms period; timings are machine-dependent)\n  " << r.message << "\n";
      if (!out.empty()) write_atomic(out / "scenario_III_governor_comparison.json", j.dump(1) + "\n");
      if (c.as_json) std::cout << j.dump(1) << "\n";
      else std::cout << text.str();
      return 0;
    }
    std::map<std::string, std::unique_ptr<Recorder>> recs;
    auto recorder_for = [&](VirtualControl law, bool planner) -> Recorder* {
      if (out.empty()) return nullptr;
      const std::string key = std::string(to_string(law)) + (planner ? "_planner" : "_standalone");
      auto rec = std::make_unique<Recorder>(4, static_cast<size_t>(o.duration / o.dt) + 2, cmd_unit);
      Recorder* p = rec.get();
      recs[key] = std::move(rec);
      return p;
    };
    std::cerr << "scenario " << c.scenario << ": " << laws.size() << " controllers ...\n";
    const WaypointReport r = run_waypoint_scenario(airframe, o, recorder_for);
    j["status"] = r.status == ScenarioStatus::kOk ? "ok" : "partial";
    j["message"] = r.message;
    json wps = json::array();
    for (const Waypoint& w : o.waypoints) wps.push_back({w.x, w.y});
    j["settings"] = {{"start_m", {o.x0(kX), o.x0(kY), o.x0(kZ)}}, {"waypoints_m", wps},
                     {"safe_zone_radius_m", o.safe_zone_radius}, {"dt_s", o.dt}, {"duration_s", o.duration},
                     {"phi_pe_deg", o.phi_pe / kDeg}, {"asmp_horizon_s", o.asmp_horizon},
                     {"heading_tolerance_deg", o.planner_base.heading_tolerance / kDeg},
                     {"obstacles", o.obstacles.size()}, {"obstacle_inflation_m", o.obstacle_inflation}};
    j["route"] = route;
    text << "Scenario " << c.scenario << " (goal (" << o.waypoints.back().x << ", " << o.waypoints.back().y
         << "), safe zone " << o.safe_zone_radius << " m)   "
         << (three ? "[paper Table 4: planner 0 % collisions]\n" : "[paper Table 3 scenario II RMSE]\n");
    if (three) {
      text << "  route: " << c.waypoints << ", " << o.waypoints.size() << " waypoints, " << txt_num(route_length(start, o.waypoints))
           << " m";
      text << ", route clearance " << txt_num(route_min_clearance(start, o.waypoints, o.obstacles)) << " m";
      if (route.contains("rrt_planning_time_ms"))
        text << ", RRT* " << route["rrt_iterations"].get<long>() << " iterations in "
             << txt_num(route["rrt_planning_time_ms"].get<double>(), 1) << " ms (seed " << c.rrt_seed << ", planning inflation "
             << c.rrt_inflation << " m)";
      text << "\n";
    }
    auto side_json = [&](const WaypointSide& s) {
      json sj = figures_json(s.figures);
      json reasons;
      sj["arrival_time_s"] = opt_num(s.arrival_time_s, "never within the safe zone", &reasons, "arrival_time_s");
      sj["final_distance_m"] = num(s.final_distance_m);
      sj["min_distance_m"] = num(s.min_distance_m);
      sj["inside_at_end"] = s.inside_at_end;
      sj["t_end_s"] = num(s.t_end_s);
      sj["replans"] = s.replans;
      sj["final_phase"] = to_string(s.final_phase);
      if (!o.obstacles.empty()) {
        sj["collided"] = s.collided;
        sj["collision_time_s"] = opt_num(s.collision_time_s, "no collision", &reasons, "collision_time_s");
        sj["collision_obstacle"] = s.collision_obstacle;
        sj["min_clearance_m"] = num(s.min_clearance_m);
      }
      if (!reasons.is_null()) sj["null_reasons"] = reasons;
      return sj;
    };
    for (const WaypointController& wc : r.controllers) {
      const Table3Row* t = table3_row(wc.law);
      json cj;
      cj["planner"] = side_json(wc.planner);
      if (!three && t) cj["planner"]["paper_table3_rmse_deg"] = t->scen2_planner;
      if (wc.standalone) {
        cj["standalone"] = side_json(*wc.standalone);
        if (!three && t) cj["standalone"]["paper_table3_rmse_deg"] = t->scen2_standalone;
      }
      j["controllers"][to_string(wc.law)] = cj;
      auto line = [&](const char* name, const WaypointSide& s, double paper) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "  %-4s %-11s arrival %s, final distance %7.2f m, RMSE %7.3f deg [%s], excess %6.3f N, "
                      "sat %6.2f s%s%s\n",
                      to_string(wc.law), name, s.arrival_time_s ? (txt_num(*s.arrival_time_s) + " s").c_str() : "never",
                      s.final_distance_m, s.figures.rmse_attitude_rad / kDeg,
                      three ? "-" : txt_num(paper).c_str(), s.figures.sat_excess_max_N, s.figures.sat_time_s,
                      s.figures.crash_time_s ? (", crashed at " + txt_num(*s.figures.crash_time_s) + " s").c_str() : "",
                      !three ? ""
                      : s.collided ? (", collided at " + txt_num(*s.collision_time_s) + " s").c_str()
                                   : (", no collision, min clearance " + txt_num(s.min_clearance_m) + " m").c_str());
        text << buf;
      };
      line("planner", wc.planner, t ? t->scen2_planner : 0);
      if (wc.standalone) line("stand-alone", *wc.standalone, t ? t->scen2_standalone : 0);
    }
    for (const auto& kv : recs) {
      // Keep every k-th step (and the last one) of the time series.
      Recorder thin(4, kv.second->size() / static_cast<size_t>(c.record_every) + 2, cmd_unit);
      const std::vector<Sample>& s = kv.second->samples();
      for (size_t i = 0; i < s.size(); ++i)
        if (i % static_cast<size_t>(c.record_every) == 0 || i + 1 == s.size())
          thin.record(s[i].t, s[i].x, s[i].commanded, s[i].applied, s[i].excess);
      thin.write_csv((out / ("scenario_" + c.scenario + "_" + kv.first + ".csv")).string());
    }
  } else {
    throw std::invalid_argument("--scenario: expected I, I-2, II or III, got '" + c.scenario + "'");
  }
  if (!out.empty()) write_atomic(out / ("scenario_" + c.scenario + "_summary.json"), j.dump(1) + "\n");
  if (c.as_json) std::cout << j.dump(1) << "\n";
  else std::cout << text.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate the fault scenarios of Nam et al. Section 5 (I, I-2, II, III)"};
  Cli c;
  app.add_option("--scenario", c.scenario, "I | I-2 | II | III")->capture_default_str();
  app.add_option("--airframe", c.airframe, "airframe TOML (a '+' or X quadrotor)")->capture_default_str();
  app.add_option("--controller", c.controller, "PD | SMC | BSC | all")->capture_default_str();
  app.add_option("--runs", c.runs, "scenario I: Monte Carlo runs")->capture_default_str();
  app.add_option("--seed", c.seed, "scenario I: std::mt19937_64 seed of the phi0 draws")->capture_default_str();
  app.add_option("--grid-step", c.grid_step_deg, "scenario I-2: grid step (deg)")->capture_default_str();
  app.add_option("--grid-range", c.grid_range_deg, "scenario I-2: phi0, theta0 in [-range, range] (deg)")
      ->capture_default_str();
  app.add_option("--upstream", c.upstream, "scenario I-2: the authors' grids to compare with (default: the shipped "
                 "data/reference/upstream_grid.json; the comparison is skipped with a message if the file is absent)")
      ->capture_default_str();
  app.add_option("--out", c.out, "directory for CSV / time series / summary JSON (none if empty)");
  app.add_flag("--json", c.as_json, "JSON summary on stdout (default: a text table)");
  app.add_option("--gains", c.gains, "paper (Table 2 / A.6) | code (authors' SMC surface + tanh)")
      ->capture_default_str();
  app.add_option("--threads", c.threads, "worker threads (results do not depend on it)")->capture_default_str();
  app.add_flag("--replan", c.replan, "I, I-2: Algorithm 1 event re-planning during the ASMP (authors: off)");
  app.add_option("--dt", c.dt, "step (s); 0 = scenario default (I, II: 1 ms; I-2: 10 ms; III: 5 ms)")
      ->capture_default_str();
  app.add_option("--duration", c.duration, "run length (s); 0 = default (I: 10, I-2: 15, II: 120, III: 200)")
      ->capture_default_str();
  app.add_option("--window-end", c.window_end, "scenario I: RMSE window end (s from the fault)")
      ->capture_default_str();
  app.add_option("--excess-threshold", c.excess_threshold, "N; a step is saturated if its excess is > this")
      ->capture_default_str();
  app.add_option("--inflation", c.inflation, "scenario III: obstacle inflation (m)")->capture_default_str();
  app.add_option("--phi-pe", c.phi_pe_deg, "I, II, III: phi_PE (deg)")->capture_default_str();
  app.add_option("--asmp-horizon", c.asmp_horizon,
                 "ASMP horizon (s); 0 = minimal certified (29); < 0 = scenario default (I, I-2: 1 s; II, III: 0)")
      ->capture_default_str();
  app.add_option("--heading-tol", c.heading_tol_deg,
                 "II, III: PSMP heading tolerance (deg) at a leg start (PlannerOptions::heading_tolerance); "
                 "< 0 = scenario default (II and III: 0, the PlannerOptions default: exact eq. (34))")
      ->capture_default_str();
  app.add_option("--waypoints", c.waypoints,
                 "III: authors (the authors' precomputed RRT* list) | rrtstar (plan with OMPL RRT* here)")
      ->capture_default_str();
  app.add_option("--rrt-seed", c.rrt_seed, "III --waypoints rrtstar: seed of every RRT* random draw (>= 1)")
      ->capture_default_str();
  app.add_option("--rrt-inflation", c.rrt_inflation,
                 "III --waypoints rrtstar: planning inflation around every obstacle (m; vehicle 0.2 + PE orbit "
                 "radius 0.2016 + largest tracking deviation seen 1.33 = 1.73, rounded up; see "
                 "kScenario3PlanningInflation)")
      ->capture_default_str();
  app.add_option("--rrt-iterations", c.rrt_iterations, "III --waypoints rrtstar: RRT* iterations (the termination rule)")
      ->capture_default_str();
  app.add_option("--record-every", c.record_every, "II, III: write every k-th step of the time series to --out")
      ->capture_default_str();
  app.add_flag("--compare-governor", c.compare_governor,
               "III: planner vs reference governor (paper ref. [26], Table 4), --runs runs each (default 25)");
  app.add_option("--noise-seed", c.noise_seed, "III --compare-governor: seed of the position noise (run k: seed + k)")
      ->capture_default_str();
  app.add_option("--noise-sd", c.noise_sd, "III --compare-governor: position noise sd (m; paper 0.01)")
      ->capture_default_str();
  app.add_option("--governor-set", c.governor_set,
                 "III --compare-governor: exact (0 <= F_i <= Fmax) | code (u_f in [mg, 2mg], u_p in [0, l mg])")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  c.runs_given = app.count("--runs") > 0;
  try {
    return run(c);
  } catch (const std::exception& e) {
    std::cerr << "simulate-scenario: error: " << e.what() << "\n";
    return 2;
  }
}
