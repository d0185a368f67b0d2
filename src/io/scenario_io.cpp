// Output of the scenarios (scenario/scenario.hpp) and the flags that override a scenario file;
// moved here from apps/simulate-scenario.cpp with the same JSON keys, text and CSV columns.
#include "ftmr/io/scenario_io.hpp"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ftmr/core/format.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/escape.hpp"
#include "ftmr/io/gnuplot.hpp"
#include "ftmr/io/output.hpp"

namespace ftmr::io {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = kScenarioDeg;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json opt_num(const std::optional<double>& v, const char* reason_if_empty, json* reason_sink, const char* key) {
  if (v && std::isfinite(*v)) return json(*v);
  if (reason_sink) (*reason_sink)[key] = reason_if_empty;
  return json(nullptr);
}

/// printf into a string.
template <typename... Args>
void pf(std::ostringstream& out, const char* fmt, Args... args) {
  const int n = std::snprintf(nullptr, 0, fmt, args...);
  if (n <= 0) return;
  std::string buf(static_cast<size_t>(n) + 1, '\0');
  std::snprintf(buf.data(), buf.size(), fmt, args...);
  out.write(buf.data(), n);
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

json opt_json(const std::optional<double>& v) { return v ? num(*v) : json(nullptr); }

/// The metrics window actually covered: [start, min(end, duration)] (s from the failure).
json window_json(const ClosedLoopOptions& loop) {
  return json::array({loop.metrics_start, num(std::fmin(loop.metrics_end, loop.duration))});
}

/// A Table 3 value with the metric and window it is paired with and ftmr's figure of that metric.
json table3_json(double paper_deg, Table3Metric m, double ftmr_deg, const ClosedLoopOptions& loop) {
  return {{"rmse_deg", paper_deg}, {"metric", to_string(m)}, {"ftmr_deg", num(ftmr_deg)}, {"window_s", window_json(loop)}};
}

/// The two attitude metrics of the reports, named.
json metric_names_json() {
  return {{"rmse_tracking", "RMSE of [phi - phi_d, theta - theta_d] against the reference flown (keys rmse_deg, "
                            "rmse_attitude_deg)"},
          {"rmse_to_target", "RMSE of [phi - phi_T, theta - theta_T] against the final target: phi_PE with the "
                             "planner, level for stand-alone hover, the position law's command for stand-alone "
                             "flight (key rmse_target_deg)"}};
}

/// The healthy pre-failure flight (control/healthy_flight.hpp) and the state at the failure.
void pre_failure_out(const ScenarioSpec& s, const std::optional<HealthyFlightReport>& h, json& j,
                     std::ostringstream& text) {
  if (!s.waypoint.pre_failure || !h) return;
  const HealthyFlightOptions& o = *s.waypoint.pre_failure;
  j["settings"]["pre_failure"] = {{"failure_time_s", o.duration}, {"goal_m", {o.goal.x, o.goal.y}},
                                  {"tilt_limit_deg", o.tilt_limit / kDeg}, {"position_gain_rad_per_m", o.position_gain},
                                  {"velocity_gain_rad_s_per_m", o.velocity_gain}, {"dt_s", o.dt}};
  const State& x = h->final_state;
  j["pre_failure"] = {{"status", to_string(h->status)},
                      {"message", h->message},
                      {"t_failure_s", num(h->t_end_s)},
                      {"max_tilt_command_deg", num(h->max_tilt_command_rad / kDeg)},
                      {"sat_time_s", num(h->sat_time_s)},
                      {"state_at_failure",
                       {{"position_m", {num(x(kX)), num(x(kY)), num(x(kZ))}},
                        {"velocity_m_s", {num(x(kVx)), num(x(kVy)), num(x(kVz))}},
                        {"attitude_deg", {num(x(kPhi) / kDeg), num(x(kTheta) / kDeg), num(x(kPsi) / kDeg)}},
                        {"body_rates_deg_s", {num(x(kP) / kDeg), num(x(kQ) / kDeg), num(x(kR) / kDeg)}}}}};
  pf(text,
     "  pre-failure flight: %.3g s healthy toward (%g, %g), commands within +-%g deg; at the failure: "
     "(x, y, z) = (%.2f, %.2f, %.2f) m, v = (%.2f, %.2f, %.2f) m/s, roll %.2f deg, pitch %.2f deg\n",
     o.duration, o.goal.x, o.goal.y, o.tilt_limit / kDeg, x(kX), x(kY), x(kZ), x(kVx), x(kVy), x(kVz), x(kPhi) / kDeg,
     x(kTheta) / kDeg);
}

/// ASMP horizon as "asmp_horizon_s" (null when chosen per plan) + "asmp_horizon".
void horizon_json(json& s, const PlannerOptions& p) {
  s["asmp_horizon_s"] = opt_json(p.asmp_horizon);
  s["asmp_horizon"] = p.asmp_horizon ? "fixed" : "minimal_certified";
}

const char* status_word(ScenarioStatus s) { return to_string(s); }

std::vector<Waypoint> route_of(const ScenarioSpec& s) {
  return {s.planner.waypoints.begin(), s.planner.waypoints.begin() + s.planner.num_waypoints};
}

json route_json(const ScenarioReport& r) {
  const RoutePlan& p = *r.route;
  json route;
  route["source"] = p.planned ? "rrtstar" : "file";
  if (p.rrt) {
    const PathReport& pr = *p.rrt;
    route["rrt_status"] = to_string(pr.status);
    route["rrt_message"] = pr.message;
    route["rrt_seed"] = p.rrt_problem.seed;
    route["rrt_planning_inflation_m"] = p.rrt_problem.inflation;
    route["rrt_iterations"] = pr.iterations;
    route["rrt_raw_waypoints"] = pr.raw_waypoints;
    route["rrt_raw_length_m"] = num(pr.raw_length_m);
  }
  route["length_m"] = num(p.length_m);
  if (p.min_clearance_m) route["min_clearance_m"] = num(*p.min_clearance_m);
  return route;
}

json head_json(const ScenarioReport& r) {
  json j;
  j["scenario"] = r.spec.name;
  j["scenario_file"] = r.spec.file;
  j["source"] = r.spec.source;
  j["airframe"] = r.spec.airframe;
  j["gains"] = to_string(r.spec.gains);
  j["setup"] = r.spec.setup ? to_string(*r.spec.setup) : "file";
  j["status"] = status_word(r.status);
  j["message"] = r.message;
  return j;
}

// ------------------------------------------------------------------------- I

void monte_carlo_out(const ScenarioReport& rep, json& j, std::ostringstream& text) {
  const ScenarioSpec& s = rep.spec;
  const MonteCarloSpec& o = s.monte_carlo;
  const HoverMonteCarloReport& r = *rep.monte_carlo;
  j["settings"] = {{"runs", o.runs}, {"seed", o.seed}, {"phi0_mean_deg", o.phi0_mean / kDeg},
                   {"phi0_sd_deg", o.phi0_sd / kDeg}, {"dt_s", s.loop.dt}, {"duration_s", s.loop.duration},
                   {"rmse_window_s", {s.loop.metrics_start, num(s.loop.metrics_end)}}, {"metrics", metric_names_json()},
                   {"phi_pe_deg", s.planner.phi_pe / kDeg}, {"replanning", s.attitude_replanning}};
  horizon_json(j["settings"], s.planner);
  text << "Scenario " << s.name << " (" << o.runs << " runs, seed " << o.seed << ", RMSE window [" << s.loop.metrics_start
       << ", " << s.loop.metrics_end << "] s), attitude RMSE deg mean +- sd   [paper Table 3]\n";
  for (const HoverMonteCarloController& hc : r.controllers) {
    json cj;
    cj["standalone"] = {{"rmse_deg", stats_json(hc.standalone.rmse_deg)},
                        {"rmse_target_deg", stats_json(hc.standalone.rmse_target_deg)},
                        {"sat_excess_max_N", stats_json(hc.standalone.sat_excess_N)},
                        {"sat_time_s", stats_json(hc.standalone.sat_time_s)},
                        {"crashed", hc.standalone.crashed}};
    cj["planner"] = {{"rmse_deg", stats_json(hc.planner.rmse_deg)},
                     {"rmse_target_deg", stats_json(hc.planner.rmse_target_deg)},
                     {"sat_excess_max_N", stats_json(hc.planner.sat_excess_N)},
                     {"sat_time_s", stats_json(hc.planner.sat_time_s)},
                     {"crashed", hc.planner.crashed},
                     {"uncertified_first_asmp", hc.planner.uncertified_asmp}};
    auto paired = [&](const HoverMonteCarloSide& side, bool planner) {
      const Table3Metric m = table3_metric(1, planner);
      return m == Table3Metric::kToTarget ? side.rmse_target_deg.mean : side.rmse_deg.mean;
    };
    if (hc.paper_standalone_rmse_deg)
      cj["standalone"]["paper_table3"] =
          table3_json(*hc.paper_standalone_rmse_deg, table3_metric(1, false), paired(hc.standalone, false), s.loop);
    if (hc.paper_planner_rmse_deg)
      cj["planner"]["paper_table3"] =
          table3_json(*hc.paper_planner_rmse_deg, table3_metric(1, true), paired(hc.planner, true), s.loop);
    j["controllers"][to_string(hc.law)] = cj;
    pf(text,
       "  %-4s stand-alone %6.3f +- %6.3f [%6.3f]   planner to phi_PE %6.3f +- %6.3f [%6.3f]   "
       "planner tracking %6.3f +- %6.3f\n",
       to_string(hc.law), hc.standalone.rmse_deg.mean, hc.standalone.rmse_deg.sd,
       hc.paper_standalone_rmse_deg.value_or(0.0), hc.planner.rmse_target_deg.mean, hc.planner.rmse_target_deg.sd,
       hc.paper_planner_rmse_deg.value_or(0.0), hc.planner.rmse_deg.mean, hc.planner.rmse_deg.sd);
  }
}

std::string monte_carlo_csv(const HoverMonteCarloReport& r) {
  std::ostringstream csv;
  csv << "controller,run,phi0_deg,side,rmse_deg,rmse_target_deg,att_err_max_deg,sat_excess_max_N,sat_time_s,crash_time_s\n";
  for (const HoverMonteCarloController& hc : r.controllers)
    for (size_t i = 0; i < r.phi0_rad.size(); ++i)
      for (int side = 0; side < 2; ++side) {
        const RunFigures& f = side == 0 ? hc.standalone.runs[i] : hc.planner.runs[i];
        csv << to_string(hc.law) << "," << (i < r.run_index.size() ? r.run_index[i] : static_cast<long>(i)) << ","
            << csv_num(r.phi0_rad[i] / kDeg) << ","
            << (side == 0 ? "standalone" : "planner") << "," << csv_num(f.rmse_attitude_rad / kDeg) << ","
            << csv_num(f.rmse_target_rad / kDeg) << "," << csv_num(f.max_attitude_error_rad / kDeg) << ","
            << csv_num(f.sat_excess_max_N) << "," << csv_num(f.sat_time_s) << ","
            << (f.crash_time_s ? csv_num(*f.crash_time_s) : "") << "\n";
      }
  return csv.str();
}

// ------------------------------------------------------------------------- I-2

void grid_out(const ScenarioReport& rep, json& j, std::ostringstream& text) {
  const ScenarioSpec& s = rep.spec;
  const GridReport& r = *rep.grid;
  json pe = json::array(), rej = json::array();
  for (double p : r.phi_pe) pe.push_back(p / kDeg);
  for (double p : r.phi_pe_rejected) rej.push_back(p / kDeg);
  const double step_deg = s.grid.step / kDeg;
  j["settings"] = {{"cells_per_axis", r.n}, {"step_deg", step_deg}, {"range_deg", s.grid.hi / kDeg},
                   {"range_lo_deg", s.grid.lo / kDeg}, {"dt_s", s.loop.dt}, {"duration_s", s.loop.duration},
                   {"phi_pe_deg", pe}, {"phi_pe_rejected_deg", rej}, {"replanning", s.attitude_replanning},
                   {"excess_threshold_N", s.loop.excess_threshold}};
  const PeHoldStop& ee = s.grid.early_end;
  if (ee.enabled)
    j["settings"]["early_end"] = {
        {"enabled", true},
        {"attitude_tolerance_deg", ee.attitude_tolerance / kDeg},
        {"rate_fraction_of_pe_spin", ee.rate_fraction},
        {"vz_tolerance_m_s", ee.vz_tolerance},
        {"hold_pe_periods", ee.periods},
        {"rule", "a run ends once every sample of hold_pe_periods PE periods of its target (phi_PE after the ASMP; "
                 "0 for the stand-alone hover) has |phi - phi_T| + |theta| <= attitude_tolerance, |p| + |q - q_T| "
                 "+ |r - r_T| <= rate_fraction |psi_dot_T| and |v_z| <= vz_tolerance"},
        {"figures", "every figure (max attitude and altitude errors, saturation excess and time) is up to the "
                    "early end of its run; sat_time_percent divides by the full duration"}};
  else
    j["settings"]["early_end"] = {{"enabled", false}, {"figures", "over the full duration (or up to the crash)"}};
  horizon_json(j["settings"], s.planner);
  if (rep.upstream) {
    const UpstreamComparison& up = *rep.upstream;
    j["upstream"] = {{"path", s.grid.upstream_grid}, {"status", to_string(up.status)}, {"message", up.message},
                     {"cells", up.cells}};
  }
  text << "Scenario " << s.name << " (" << r.n << " x " << r.n << ", step " << step_deg << " deg): means, stand-alone -> "
       << "planner best   [authors' 81x81 means, docs/authors-code.md A19]\n";
  if (ee.enabled)
    text << "early end: a run ends once it has held the PE of its target for " << ee.periods
         << " PE periods (figures up to the early end; --full-duration flies " << s.loop.duration << " s)\n";
  else
    text << "early end: off (every run flies " << s.loop.duration << " s unless it crashes)\n";
  for (const GridController& g : r.controllers) {
    json cj;
    cj["standalone"] = means_json(g.standalone);
    cj["planner_best"] = means_json(g.planner_best);
    for (size_t p = 0; p < r.phi_pe.size(); ++p)
      cj["planner_by_phi_pe"][csv_num(r.phi_pe[p] / kDeg)] = means_json(g.planner[p]);
    const AuthorsGridMeans a = g.authors.value_or(AuthorsGridMeans{g.law, 0, 0, 0, 0});
    if (g.authors)
      cj["authors_81x81"] = {{"standalone_att_err_deg", a.standalone_att_err_deg},
                             {"planner_att_err_deg", a.planner_att_err_deg},
                             {"standalone_sat_time_percent", a.standalone_sat_time_percent},
                             {"planner_sat_time_percent", a.planner_sat_time_percent}};
    j["controllers"][to_string(g.law)] = cj;
    pf(text,
       "  %-4s att_err_max %6.2f -> %6.2f deg [%5.1f -> %5.1f]   sat time %6.2f -> %5.2f %% [%5.2f -> "
       "%4.2f]   sat excess %5.3f -> %5.3f N   crashes %d -> %d\n",
       to_string(g.law), g.standalone.att_err_max_deg, g.planner_best.att_err_max_deg, a.standalone_att_err_deg,
       a.planner_att_err_deg, g.standalone.sat_time_percent, g.planner_best.sat_time_percent,
       a.standalone_sat_time_percent, a.planner_sat_time_percent, g.standalone.sat_excess_max_N,
       g.planner_best.sat_excess_max_N, g.standalone.n_crash, g.planner_best.n_crash);
  }
  if (!rep.upstream) return;
  const UpstreamComparison& up = *rep.upstream;
  if (!up) {
    text << "  upstream comparison skipped: " << single_line(up.message) << "\n";
    return;
  }
  text << "  upstream comparison at the same " << up.cells << " cells (theirs | ours):\n";
  for (const UpstreamControllerComparison& cc : up.controllers) {
    json uj;
    uj["standalone"] = {{"theirs", means_json(cc.standalone.theirs)}, {"ours", means_json(cc.standalone.ours)}};
    uj["planner_best"] = {{"theirs", means_json(cc.planner_best.theirs)}, {"ours", means_json(cc.planner_best.ours)}};
    for (const auto& pp : cc.planner_by_phi_pe)
      uj["planner_by_phi_pe"][csv_num(pp.first / kDeg)] = {{"theirs", means_json(pp.second.theirs)},
                                                           {"ours", means_json(pp.second.ours)}};
    j["upstream"]["controllers"][to_string(cc.law)] = uj;
    pf(text,
       "    %-4s stand-alone att %6.2f | %6.2f deg, excess %5.3f | %5.3f N, sat %5.2f | %5.2f %%;  "
       "planner att %6.2f | %6.2f deg, excess %5.3f | %5.3f N, sat %5.2f | %5.2f %%\n",
       to_string(cc.law), cc.standalone.theirs.att_err_max_deg, cc.standalone.ours.att_err_max_deg,
       cc.standalone.theirs.sat_excess_max_N, cc.standalone.ours.sat_excess_max_N,
       cc.standalone.theirs.sat_time_percent, cc.standalone.ours.sat_time_percent,
       cc.planner_best.theirs.att_err_max_deg, cc.planner_best.ours.att_err_max_deg,
       cc.planner_best.theirs.sat_excess_max_N, cc.planner_best.ours.sat_excess_max_N,
       cc.planner_best.theirs.sat_time_percent, cc.planner_best.ours.sat_time_percent);
  }
}

std::string grid_csv(const GridReport& r, const GridController& g) {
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
    for (size_t p = 0; p < r.phi_pe.size(); ++p) row(cell, "planner_" + csv_num(r.phi_pe[p] / kDeg), cell.planner[p]);
    row(cell, "planner_best", cell.planner_best);
  }
  return csv.str();
}

// ------------------------------------------------------------------------- II / III

void waypoint_out(const ScenarioReport& rep, json& j, std::ostringstream& text) {
  const ScenarioSpec& s = rep.spec;
  const WaypointReport& r = *rep.waypoint;
  const std::vector<Waypoint> route = route_of(s);
  const bool obstacles = !s.waypoint.field.obstacles.empty();
  json wps = json::array();
  for (const Waypoint& w : route) wps.push_back({w.x, w.y});
  j["settings"] = {{"start_m", {s.x0(kX), s.x0(kY), s.x0(kZ)}}, {"waypoints_m", wps},
                   {"safe_zone_radius_m", s.planner.safe_zone_radius}, {"switching_radius_m", s.planner.switching_radius},
                   {"dt_s", s.loop.dt}, {"duration_s", s.loop.duration}, {"phi_pe_deg", s.planner.phi_pe / kDeg},
                   {"heading_tolerance_deg", s.planner.heading_tolerance / kDeg},
                   {"obstacles", s.waypoint.field.obstacles.size()},
                   {"obstacle_inflation_m", s.waypoint.field.inflation}, {"metrics_window_s", window_json(s.loop)},
                   {"metrics", metric_names_json()},
                   {"time_origin", s.waypoint.pre_failure ? "the failure (end of the pre-failure flight)" : "the start"}};
  horizon_json(j["settings"], s.planner);
  j["route"] = route_json(rep);
  const RoutePlan& rp = *rep.route;
  text << "Scenario " << s.name << " (goal (" << route.back().x << ", " << route.back().y << "), safe zone "
       << s.planner.safe_zone_radius << " m)   "
       << (s.paper == PaperFigures::kTable4             ? "[paper Table 4: planner 0 % collisions]\n"
           : s.paper == PaperFigures::kTable3ScenarioII ? "[paper Table 3 scenario II RMSE]\n"
                                                        : "[no published figures]\n");
  if (obstacles) {
    text << "  route: " << (rp.planned ? "rrtstar" : "file") << ", " << route.size() << " waypoints, "
         << txt_num(rp.length_m) << " m, route clearance " << txt_num(rp.min_clearance_m.value_or(NAN)) << " m";
    if (rp.rrt)
      text << ", RRT* " << rp.rrt->iterations << " iterations (seed " << rp.rrt_problem.seed << ", planning inflation " << rp.rrt_problem.inflation << " m)";
    text << "\n";
  }
  pre_failure_out(s, r.pre_failure, j, text);
  pf(text, "  metrics over [%g, %g] s after %s\n", s.loop.metrics_start, std::fmin(s.loop.metrics_end, s.loop.duration),
     s.waypoint.pre_failure ? "the failure" : "the start");
  auto side_json = [&](const WaypointSide& w) {
    json sj = figures_json(w.figures);
    json reasons;
    sj["arrival_time_s"] = opt_num(w.arrival_time_s, "never within the safe zone", &reasons, "arrival_time_s");
    sj["final_distance_m"] = num(w.final_distance_m);
    sj["min_distance_m"] = num(w.min_distance_m);
    sj["inside_at_end"] = w.inside_at_end;
    sj["t_end_s"] = num(w.t_end_s);
    sj["replans"] = w.replans;
    sj["final_phase"] = to_string(w.final_phase);
    if (obstacles) {
      sj["collided"] = w.collided;
      sj["collision_time_s"] = opt_num(w.collision_time_s, "no collision", &reasons, "collision_time_s");
      sj["collision_obstacle"] = w.collision_obstacle;
      sj["min_clearance_m"] = num(w.min_clearance_m);
    }
    if (!reasons.is_null()) sj["null_reasons"] = reasons;
    return sj;
  };
  for (const WaypointController& wc : r.controllers) {
    json cj;
    cj["planner"] = side_json(wc.planner);
    auto paired = [&](const WaypointSide& w, bool planner) {
      const Table3Metric m = table3_metric(2, planner);
      return table3_json(planner ? *wc.paper_planner_rmse_deg : *wc.paper_standalone_rmse_deg, m,
                         (m == Table3Metric::kTracking ? w.figures.rmse_attitude_rad : w.figures.rmse_target_rad) / kDeg,
                         s.loop);
    };
    if (wc.paper_planner_rmse_deg) cj["planner"]["paper_table3"] = paired(wc.planner, true);
    if (wc.standalone) {
      cj["standalone"] = side_json(*wc.standalone);
      if (wc.paper_standalone_rmse_deg) cj["standalone"]["paper_table3"] = paired(*wc.standalone, false);
    }
    j["controllers"][to_string(wc.law)] = cj;
    auto line = [&](const char* name, const WaypointSide& w, const std::optional<double>& paper) {
      const std::string arrival = w.arrival_time_s ? txt_num(*w.arrival_time_s) + " s" : "never";
      // A crashed run's figures end at the crash (the run stops there): said first, so a diverged
      // attitude error or demand is not read as an ordinary figure.
      const std::string crash =
          w.figures.crash_time_s ? "CRASHED at " + txt_num(*w.figures.crash_time_s) + " s, figures up to the crash: " : "";
      const std::string coll = !obstacles ? ""
                               : w.collided ? ", collided at " + txt_num(*w.collision_time_s) + " s"
                                            : ", no collision, min clearance " + txt_num(w.min_clearance_m) + " m";
      pf(text, "  %-4s %-11s %sarrival %s, final distance %7.2f m, RMSE %7.3f deg [%s], excess %6.3f N, sat %6.2f s%s\n",
         to_string(wc.law), name, crash.c_str(), arrival.c_str(), w.final_distance_m, w.figures.rmse_attitude_rad / kDeg,
         paper ? txt_num(*paper).c_str() : "-", w.figures.sat_excess_max_N, w.figures.sat_time_s, coll.c_str());
    };
    line("planner", wc.planner, wc.paper_planner_rmse_deg);
    if (wc.standalone) line("stand-alone", *wc.standalone, wc.paper_standalone_rmse_deg);
  }
}

// ------------------------------------------------------------------------- III: Table 4

std::string governor_label(const GovernorBaseline& b) {
  std::ostringstream o;
  if (b.variant == GovernorVariant::kPredictive) {
    const PredictiveGovernorOptions& p = b.predictive;
    o << "predictive (N = " << p.horizon_steps << " x " << p.period * 1e3 << " ms = " << p.horizon_steps * p.period
      << " s, " << p.blocks << " blocks)";
  } else {
    o << "one_step (horizon " << b.options.horizon * 1e3 << " ms, set " << to_string(b.options.input_set)
      << (b.options.authors_axis_swap ? ", the authors' phi/theta swap (A17)" : "") << ")";
  }
  return o.str();
}

json comparison_settings_json(const ScenarioSpec& s) {
  const GovernorComparisonSpec& g = *s.governor_comparison;
  const ReferenceGovernorOptions& go = g.governor.options;
  const PredictiveGovernorOptions& p = g.governor.predictive;
  json j = {{"runs", g.runs}, {"metrics_window_s", window_json(s.loop)}, {"noise_seed", g.noise.seed},
            {"position_noise_sd_m", g.noise.sd},
            {"position_noise_period_s", g.noise.period}, {"controller", to_string(g.law)},
            {"dt_s", s.loop.dt}, {"duration_s", s.loop.duration},
            {"governor_variant", to_string(g.governor.variant)}, {"governor_filter_wn", g.governor.filter_wn},
            {"stop_on_collision", g.stop.on_collision}, {"stop_after_arrival_s", num(g.stop.after_arrival)}};
  if (g.governor.variant == GovernorVariant::kPredictive) {
    j["governor_period_s"] = p.period;
    j["governor_horizon_steps"] = p.horizon_steps;
    j["governor_horizon_s"] = p.horizon_steps * p.period;
    j["governor_predictive"] = {{"blocks", p.blocks}, {"model_step_s", p.model_step},
                                {"roll_min_deg", p.roll_min / kDeg}, {"roll_max_deg", p.roll_max / kDeg},
                                {"weight_path", p.weight_path}, {"weight_attitude", p.weight_attitude},
                                {"weight_altitude", p.weight_altitude}, {"weight_saturation", p.weight_saturation},
                                {"max_evaluations", p.max_evaluations}, {"xtol_deg", p.xtol / kDeg},
                                {"method", "cobyla"}};
  } else {
    j["governor_period_s"] = go.period;
    j["governor_horizon_s"] = go.horizon;
    j["governor_input_set"] = to_string(go.input_set);
    j["governor_authors_axis_swap"] = go.authors_axis_swap;
    j["governor_method"] = to_string(go.method);
  }
  return j;
}

void comparison_out(const ScenarioReport& rep, json& j, std::ostringstream& text) {
  const ScenarioSpec& s = rep.spec;
  const GovernorComparisonSpec& g = *s.governor_comparison;
  const GovernorComparisonReport& r = *rep.governor_comparison;
  j["route"] = route_json(rep);
  j["settings"] = comparison_settings_json(s);
  auto side = [&](const char* name, const ComparisonSide& cs) {
    json sj;
    sj["runs"] = cs.runs;
    sj["collisions"] = cs.collisions;
    sj["collision_rate_percent"] = num(cs.collision_rate_percent);
    sj["arrivals"] = cs.arrivals;
    sj["crashes"] = cs.crashes;
    sj["rmse_attitude_deg_mean"] = num(cs.rmse_attitude_deg.mean);
    sj["rmse_attitude_deg_sd"] = num(cs.rmse_attitude_deg.sd);
    sj["compute_calls"] = cs.compute_calls;
    sj["governor_failed_solves"] = cs.governor_failed_solves;
    const Table4Row p = cs.paper.value_or(Table4Row{"", NAN, NAN, NAN, NAN});
    if (cs.paper)
      sj["paper_table4"] = {{"collision_rate_percent", p.collision_percent}, {"rmse_attitude_deg", p.rmse_deg},
                            {"mean_s", p.mean_s}, {"worst_s", p.worst_s}};
    json runs = json::array();
    for (const ComparisonRun& cr : cs.per_run) {
      const WaypointSide& w = cr.side;
      runs.push_back({{"run", cr.index}, {"collided", w.collided}, {"collision_obstacle", w.collision_obstacle},
                      {"arrived", w.arrival_time_s.has_value()}, {"final_distance_m", num(w.final_distance_m)},
                      {"min_clearance_m", num(w.min_clearance_m)}, {"t_end_s", num(w.t_end_s)},
                      {"rmse_attitude_deg", num(w.figures.rmse_attitude_rad / kDeg)},
                      {"compute_calls", cr.compute_calls}});
    }
    sj["per_run"] = runs;
    j["comparison"][name] = sj;
    pf(text, "  %-18s %5.1f %% (%d/%d) [%4.0f %%]  %8.4f deg [%6.4f]  arrivals %d/%d\n", name,
       cs.collision_rate_percent, cs.collisions, cs.runs, p.collision_percent, cs.rmse_attitude_deg.mean, p.rmse_deg,
       cs.arrivals, cs.runs);
  };
  text << "Scenario " << s.name << ", Table 4: " << to_string(g.law) << ", " << g.runs << " runs, position noise "
       << g.noise.sd << " m / " << g.noise.period * 1e3 << " ms (seed " << g.noise.seed << "), governor "
       << governor_label(g.governor) << "; [paper]\n"
       << "  side               collision rate          attitude RMSE\n";
  pre_failure_out(s, r.pre_failure, j, text);
  side("planner", r.planner);
  side("governor", r.governor);
  text << "  (computation per period, Table 4's time columns: measured, so on stderr and in --timings FILE only)\n";
  text << "  " << r.message << "\n";
}

/// The measured computation of a comparison side (timed runs only).
json side_timing_json(const ComparisonSide& cs) {
  long calls = 0;
  json runs = json::array();
  for (const ComparisonRun& r : cs.per_run) {
    if (!r.timed) continue;
    calls += r.compute_calls;
    runs.push_back({{"run", r.index}, {"compute_mean_s", num(r.compute_mean_s)}, {"compute_max_s", num(r.compute_max_s)}});
  }
  json j = {{"timed_runs", cs.timed_runs}, {"timed_calls", calls}, {"compute_mean_s", num(cs.compute_mean_s)},
            {"compute_worst_s", num(cs.compute_worst_s)}, {"per_run", runs}};
  if (cs.paper) j["paper_table4"] = {{"mean_s", cs.paper->mean_s}, {"worst_s", cs.paper->worst_s}};
  return j;
}

/// Table 4's computation columns of a comparison (JSON for --timings, text for stderr).
void comparison_timing_out(const ScenarioReport& rep, json& j, std::ostringstream& text) {
  const ScenarioSpec& s = rep.spec;
  const GovernorComparisonSpec& g = *s.governor_comparison;
  const GovernorComparisonReport& r = *rep.governor_comparison;
  // Like for like: the same steady_clock around each source's step() (scenario/run.hpp), no I/O.
  const bool timed = r.planner.compute_mean_s > 0 && r.governor.compute_mean_s > 0;
  const double ratio = timed ? r.governor.compute_mean_s / r.planner.compute_mean_s : 0.0;
  const double per_s_planner = r.planner.compute_mean_s / s.loop.dt;
  const double per_s_governor = r.governor.compute_mean_s / g.governor.period();
  json t = {
      {"method", "steady_clock around Planner::step() (every sample) / the governor's step() (every governor period), "
                 "computation only"},
      {"planner_period_s", s.loop.dt},
      {"governor_period_s", g.governor.period()},
      {"planner", side_timing_json(r.planner)},
      {"governor", side_timing_json(r.governor)},
      {"planner_mean_per_period_s", num(r.planner.compute_mean_s)},
      {"governor_mean_per_period_s", num(r.governor.compute_mean_s)},
      {"governor_to_planner_per_period", timed ? num(ratio) : json(nullptr)},
      {"planner_compute_per_flight_second_s", num(per_s_planner)},
      {"governor_compute_per_flight_second_s", num(per_s_governor)},
      {"governor_to_planner_per_flight_second", timed ? num(per_s_governor / per_s_planner) : json(nullptr)}};
  if (!timed) t["null_reasons"] = {{"governor_to_planner_per_period", "no timed run on a side"},
                                   {"governor_to_planner_per_flight_second", "no timed run on a side"}};
  j["comparison"] = t;
  text << "Scenario " << s.name << ", Table 4 computation (measured, machine-dependent; [paper]):\n"
       << "  side        mean time/period          worst time/period       timed runs\n";
  for (const auto& [name, cs] : {std::pair<const char*, const ComparisonSide*>{"planner", &r.planner},
                                 {"governor", &r.governor}}) {
    const Table4Row p = cs->paper.value_or(Table4Row{"", NAN, NAN, NAN, NAN});
    pf(text, "  %-10s %9.3g s [%9.3g]  %9.3g s [%6.3g]  %d/%d\n", name, cs->compute_mean_s, p.mean_s,
       cs->compute_worst_s, p.worst_s, cs->timed_runs, cs->runs);
  }
  text << "  (planner: Planner::step() per " << s.loop.dt * 1e3 << " ms sample; governor: its step() per "
       << g.governor.period() * 1e3 << " ms period)\n";
  if (timed)
    pf(text, "  computation per period: governor / planner = %.4g; per second of flight: %.4g\n", ratio,
       per_s_governor / per_s_planner);
}

// ------------------------------------------------------------------------- III: horizon sweep

void sweep_out(const ScenarioReport& rep, json& j, std::ostringstream& text) {
  const ScenarioSpec& s = rep.spec;
  const GovernorComparisonSpec& g = *s.governor_comparison;
  const GovernorSweepReport& r = *rep.governor_sweep;
  j["route"] = route_json(rep);
  j["settings"] = comparison_settings_json(s);
  text << "Scenario " << s.name << ", governor horizon sweep: " << to_string(g.law) << ", " << g.runs
       << " runs per horizon, position noise " << g.noise.sd << " m (seed " << g.noise.seed << "), governor "
       << governor_label(g.governor) << " with the horizon swept\n"
       << "  horizon [s]  steps  collisions      arrivals        crashes  RMSE [deg]  failed solves\n";
  pre_failure_out(s, r.pre_failure, j, text);
  json pts = json::array();
  for (const GovernorSweepPoint& p : r.points) {
    const ComparisonSide& c = p.governor;
    const double arr = c.runs > 0 ? 100.0 * c.arrivals / static_cast<double>(c.runs) : 0.0;
    pts.push_back({{"horizon_s", p.horizon_s}, {"horizon_steps", p.horizon_steps}, {"runs", c.runs},
                   {"collisions", c.collisions}, {"collision_rate_percent", num(c.collision_rate_percent)},
                   {"arrivals", c.arrivals}, {"arrival_rate_percent", num(arr)}, {"crashes", c.crashes},
                   {"rmse_attitude_deg_mean", num(c.rmse_attitude_deg.mean)},
                   {"compute_calls", c.compute_calls}, {"governor_failed_solves", c.governor_failed_solves}});
    pf(text, "  %10.3f  %5d  %3d/%-3d %5.1f %%  %3d/%-3d %5.1f %%  %3d/%-3d  %9.4f  %ld\n", p.horizon_s,
       p.horizon_steps, c.collisions, c.runs, c.collision_rate_percent, c.arrivals, c.runs, arr, c.crashes, c.runs,
       c.rmse_attitude_deg.mean, c.governor_failed_solves);
  }
  j["horizon_sweep"] = pts;
  text << "  (computation per period: measured, so on stderr and in --timings FILE only)\n";
  text << "  " << r.message << "\n";
}

/// The measured computation of a horizon sweep (JSON for --timings, text for stderr).
void sweep_timing_out(const ScenarioReport& rep, json& j, std::ostringstream& text) {
  const GovernorSweepReport& r = *rep.governor_sweep;
  json pts = json::array();
  text << "Scenario " << rep.spec.name << ", governor horizon sweep computation (measured, machine-dependent):\n"
       << "  horizon [s]  mean time/period  worst time/period\n";
  for (const GovernorSweepPoint& p : r.points) {
    json pj = side_timing_json(p.governor);
    pj["horizon_s"] = p.horizon_s;
    pts.push_back(pj);
    pf(text, "  %10.3f  %14.3g s  %15.3g s\n", p.horizon_s, p.governor.compute_mean_s, p.governor.compute_worst_s);
  }
  j["method"] = "steady_clock around the governor's step() (every governor period), computation only";
  j["horizon_sweep"] = pts;
}

/// CSV (horizon_s, collision %, arrival %) and SVG of the sweep.
std::string sweep_csv(const GovernorSweepReport& r) {
  std::ostringstream c;
  c.precision(10);
  c << "horizon_s,collision_rate_percent,arrival_rate_percent\n";
  for (const GovernorSweepPoint& p : r.points) {
    const ComparisonSide& s = p.governor;
    c << p.horizon_s << ',' << s.collision_rate_percent << ','
      << (s.runs > 0 ? 100.0 * s.arrivals / static_cast<double>(s.runs) : 0.0) << '\n';
  }
  return c.str();
}

/// settings.vehicle_values: which phi_PE, horizon and amplitude were flown and why.
json vehicle_json(const ScenarioReport& rep) {
  const VehicleValuesReport& v = rep.vehicle;
  json j;
  j["phi_pe_deg"] = num(v.phi_pe / kDeg);
  j["phi_pe_source"] = to_string(v.phi_pe_source);
  j["phi_pe_reason"] = v.phi_pe_reason;
  if (v.defaults.optimum.status != PhiPeStatus::kInfeasible && rep.spec.kind != ScenarioKind::kGrid) {
    j["phi_pe_optimal_deg"] = num(v.defaults.optimum.phi_opt / kDeg);
    j["pe_margin_optimal_N"] = num(v.defaults.optimum.margin);
  }
  j["asmp_horizon"] = v.horizon_certified ? "minimal_certified" : "fixed";
  j["asmp_horizon_source"] = rep.spec.vehicle.horizon_given ? "given" : "derived";
  j["asmp_horizon_s"] = opt_json(v.horizon_s);
  j["asmp_horizon_reason"] = v.horizon_reason;
  if (rep.spec.kind == ScenarioKind::kWaypoint) {
    j["psmp_amplitude_source"] = to_string(v.amplitude_source);
    j["psmp_amplitude_cap_deg"] = v.amplitude_cap ? num(*v.amplitude_cap / kDeg) : json(nullptr);
    j["psmp_amplitude_fraction"] = rep.spec.planner.amplitude_fraction;
    j["psmp_fixed_amplitude_deg"] = rep.spec.planner.psmp_fixed_amplitude > 0
                                        ? num(rep.spec.planner.psmp_fixed_amplitude / kDeg)
                                        : json(nullptr);
    j["psmp_frequency_factor"] = rep.spec.planner.psmp_frequency_factor;
    j["psmp_margin_N"] = num(v.margin_N);
    j["psmp_margin"] = v.margin_text;
    j["psmp_amplitude_reason"] = v.amplitude_reason;
  }
  j["bsc_filter_rad_s"] = num(v.bsc_filter_rad_s);
  j["bsc_filter_source"] = to_string(v.bsc_filter_source);
  j["bsc_filter_reason"] = v.bsc_filter_reason;
  {
    const BscGains bsc = controller_options(rep.spec, VirtualControl::kBSC).bsc;
    j["bsc_c1_per_s"] = num(bsc.c1_attitude);
    j["bsc_k_per_s"] = num(bsc.k_attitude);
  }
  j["thrust_allocation"] = to_string(v.allocation);
  j["thrust_allocation_source"] = to_string(v.allocation_source);
  j["thrust_allocation_reason"] = v.allocation_reason;
  j["gains_source"] = to_string(v.gains_source);
  j["gains_reason"] = v.gains_reason;
  j["replaced_airframe"] = rep.spec.vehicle.replaced_airframe.empty() ? json(nullptr)
                                                                      : json(rep.spec.vehicle.replaced_airframe);
  return j;
}

json progress_json(const ProgressEstimate& p) {
  return {{"route_length_m", num(p.route_length_m)},
          {"first_leg_amplitude_deg", num(p.first_leg_amplitude / kDeg)},
          {"mean_speed_m_s", num(p.mean_speed_m_s)},
          {"start_delay_s", num(p.start_delay_s)},
          {"expected_arrival_s", opt_json(p.expected_arrival_s)},
          {"duration_s", num(p.duration_s)},
          {"expected_to_arrive", p.expected_to_arrive},
          {"note", p.note}};
}

/// JSON object + text of a report.
std::pair<json, std::string> render(const ScenarioReport& r) {
  json j = head_json(r);
  std::ostringstream text;
  for (const std::string& line : r.vehicle.lines) text << line << "\n";
  if (r.status == ScenarioStatus::kEmpty) {
    text << "Scenario " << r.spec.name << ": status empty: " << r.message << "\n";
  } else {
    if (r.monte_carlo) monte_carlo_out(r, j, text);
    if (r.grid) grid_out(r, j, text);
    if (r.governor_comparison) comparison_out(r, j, text);
  }
  if (r.waypoint) waypoint_out(r, j, text);
  if (r.governor_sweep) sweep_out(r, j, text);
  j["settings"]["vehicle_values"] = vehicle_json(r);
  if (r.vehicle.progress) j["progress"] = progress_json(*r.vehicle.progress);
  return {j, text.str()};
}

// ------------------------------------------------------------------------- overrides

[[noreturn]] void bad_flag(const std::string& flag, const std::string& cond, const std::string& got) {
  throw BadInput(flag + ": expected " + cond + ", got " + got);
}

std::vector<VirtualControl> laws_of(const std::string& s) {
  if (s == "PD") return {VirtualControl::kPD};
  if (s == "SMC") return {VirtualControl::kSMC};
  if (s == "BSC") return {VirtualControl::kBSC};
  if (s == "all") return {VirtualControl::kPD, VirtualControl::kSMC, VirtualControl::kBSC};
  bad_flag("--controller", "PD, SMC, BSC or all", "'" + s + "'");
}

}  // namespace

BadInput scenario_input_error(const std::invalid_argument& e, const ScenarioOverrides& o) {
  std::string m = e.what();
  struct Name {
    const char* internal;  ///< the library's option name, as it starts a message
    const char* flag;
    const char* file_key;  ///< the scenario-file key (data/scenarios/*.toml)
    std::optional<double> typed;
    const char* unit;
  };
  const Name names[] = {
      {"PlannerOptions.phi_pe", "--phi-pe", "planner.phi_pe_deg", o.phi_pe_deg, "deg"},
      {"PlannerOptions.heading_tolerance", "--heading-tol", "planner.heading_tolerance_deg", o.heading_tol_deg, "deg"},
      {"ClosedLoopOptions.metrics_end", "--window-end", "loop.metrics_window_s", o.window_end, "s"},
      {"ClosedLoopOptions.metrics_start", "--window-start", "loop.metrics_window_s", o.window_start, "s"},
      {"ClosedLoopOptions.dt", "--dt", "loop.step_s", o.dt, "s"},
      {"ClosedLoopOptions.duration", "--duration", "loop.duration_s", o.duration, "s"},
  };
  for (const Name& n : names) {
    const size_t at = m.find(n.internal);
    if (at == std::string::npos) continue;
    std::string rest = m.substr(at + std::strlen(n.internal));
    std::string who = n.typed ? std::string(n.flag) + " " + format_number(*n.typed) + " " + n.unit
                              : std::string(n.file_key) + " (scenario file)";
    // The library states the value in its own unit ("got 1.55334 rad"): the flag already shows
    // the value as typed, so that part is dropped.
    if (const size_t g = rest.find(", got "); n.typed && g != std::string::npos) {
      const size_t e = rest.find(" rad", g);
      if (e != std::string::npos && e - g < 40) rest.erase(g, e + 4 - g);
    }
    m = m.substr(0, at) + who + rest;
    break;
  }
  return BadInput(m);
}

WorkKeyNames work_key_names(const ScenarioOverrides& o) {
  WorkKeyNames k;
  if (o.dt) k.dt = "--dt";
  if (o.duration) k.duration = "--duration";
  if (o.runs) k.runs = k.comparison_runs = "--runs";
  if (o.grid_step_deg) k.grid_step = "--grid-step";
  if (o.grid_range_deg) k.grid_range = "--grid-range";
  if (o.rrt_iterations) k.rrt_iterations = "--rrt-iterations";
  k.grid_in_degrees = o.grid_step_deg || o.grid_range_deg;
  return k;
}

void set_phi_pe_flag(const std::string& text, ScenarioOverrides& o) {
  if (text == "paper" || text == "optimal") {
    o.phi_pe_choice = text;
    o.phi_pe_deg.reset();
    return;
  }
  const std::optional<double> v = number_from_text(text);
  if (!v) bad_flag("--phi-pe", "degrees, paper (40 deg) or optimal (this vehicle's optimum)", "'" + text + "'");
  o.phi_pe_deg = *v;
  o.phi_pe_choice.reset();
}

void apply_overrides(const ScenarioOverrides& o, ScenarioSpec& s) {
  const bool wp = s.kind == ScenarioKind::kWaypoint;
  // A flag the scenario has no use for is refused, never silently ignored.
  const bool mc = s.kind == ScenarioKind::kHoverMonteCarlo, grid = s.kind == ScenarioKind::kGrid;
  const bool gov = s.governor_comparison.has_value(), rrt = s.waypoint.rrt_star.has_value();
  const struct {
    bool given;
    const char* flag;
    bool used;
    const char* where;
  } kind_flags[] = {
      {o.runs.has_value(), "--runs", mc || gov, "a Monte Carlo (I) or governor-comparison (III) scenario"},
      {o.seed.has_value(), "--seed", mc, "a Monte Carlo scenario (I)"},
      {o.grid_step_deg.has_value(), "--grid-step", grid, "an initial-condition grid (I-2)"},
      {o.grid_range_deg.has_value(), "--grid-range", grid, "an initial-condition grid (I-2)"},
      {o.inflation.has_value(), "--inflation", wp, "a waypoint scenario (II, III)"},
      {o.heading_tol_deg.has_value(), "--heading-tol", wp, "a waypoint scenario (II, III)"},
      {o.rrt_seed.has_value(), "--rrt-seed", rrt, "a scenario with an [rrt_star] table (III)"},
      {o.rrt_inflation.has_value(), "--rrt-inflation", rrt, "a scenario with an [rrt_star] table (III)"},
      {o.rrt_iterations.has_value(), "--rrt-iterations", rrt, "a scenario with an [rrt_star] table (III)"},
      {o.noise_seed.has_value(), "--noise-seed", gov, "a scenario with a [governor_comparison] table (III)"},
      {o.noise_sd.has_value(), "--noise-sd", gov, "a scenario with a [governor_comparison] table (III)"},
      {o.governor_set.has_value(), "--governor-set", gov, "a scenario with a [governor_comparison] table (III)"},
      {o.governor_model.has_value(), "--governor-model", gov, "a scenario with a [governor_comparison] table (III)"},
  };
  for (const auto& k : kind_flags)
    if (k.given && !k.used) bad_flag(k.flag, k.where, "scenario " + s.name + " (it has no use for the flag)");
  if (o.setup) {  // first: every other flag overrides one value of the preset
    if (*o.setup == "paper") apply_setup(SetupPreset::kPaper, s);
    else if (*o.setup == "authors") apply_setup(SetupPreset::kAuthors, s);
    else if (*o.setup == "ftmr") apply_setup(SetupPreset::kFtmr, s);
    else bad_flag("--setup", "paper, authors or ftmr", "'" + *o.setup + "'");
  }
  if (o.airframe) {
    std::error_code ec;
    const bool same = fs::equivalent(fs::path(*o.airframe), fs::path(s.airframe), ec) && !ec;
    if (!same) {
      // The file's vehicle values were chosen for its own airframe: re-derive them.
      s.vehicle.replaced_airframe = s.airframe;
      s.vehicle.phi_pe = ValueSource::kDerived;
      s.vehicle.horizon_given = false;
      s.vehicle.amplitude = ValueSource::kDerived;
      s.planner.psmp_fixed_amplitude = 0.0;  // a constant amplitude was chosen for the file's airframe
      s.vehicle.bsc_filter = ValueSource::kDerived;
      s.vehicle.allocation = ValueSource::kDerived;
      s.vehicle.gains = ValueSource::kDerived;
    }
    s.airframe = *o.airframe;
  }
  if (o.controller) {
    s.controllers = laws_of(*o.controller);
    // --compare-governor flies one law: the one given, or the file's (Fig. 22: PD) for "all".
    if (s.governor_comparison && s.controllers.size() == 1) s.governor_comparison->law = s.controllers.front();
  }
  if (o.gains) {
    if (*o.gains == "paper") s.gains = GainPreset::kPaper;
    else if (*o.gains == "code") s.gains = GainPreset::kCode;
    else bad_flag("--gains", "paper or code", "'" + *o.gains + "'");
    s.vehicle.gains = ValueSource::kGiven;
  }
  if (o.runs) {
    if (*o.runs < 1) bad_flag("--runs", ">= 1", std::to_string(*o.runs));
    if (s.kind == ScenarioKind::kHoverMonteCarlo) s.monte_carlo.runs = *o.runs;
    if (s.governor_comparison) s.governor_comparison->runs = *o.runs;
  }
  if (o.seed) s.monte_carlo.seed = *o.seed;
  if (o.grid_step_deg) {
    if (!(std::isfinite(*o.grid_step_deg) && *o.grid_step_deg > 0))
      bad_flag("--grid-step", "> 0 (deg)", format_number(*o.grid_step_deg));
    s.grid.step = *o.grid_step_deg * kDeg;
  }
  if (o.grid_range_deg) {
    if (!(std::isfinite(*o.grid_range_deg) && *o.grid_range_deg >= 0 && *o.grid_range_deg < 90))
      bad_flag("--grid-range", "0 <= range < 90 (deg)", format_number(*o.grid_range_deg));
    s.grid.lo = -*o.grid_range_deg * kDeg;
    s.grid.hi = *o.grid_range_deg * kDeg;
  }
  if (o.upstream) s.grid.upstream_grid = *o.upstream;
  if (o.replan) s.attitude_replanning = true;
  if (o.full_duration) s.grid.early_end.enabled = false;
  if (o.dt) {
    if (!(std::isfinite(*o.dt) && *o.dt > 0)) bad_flag("--dt", "> 0 s (omit it for the scenario's step)", format_number(*o.dt));
    s.loop.dt = *o.dt;
    if (s.waypoint.pre_failure) s.waypoint.pre_failure->dt = *o.dt;  // one step for the whole flight
  }
  if (o.duration) {
    if (!(std::isfinite(*o.duration) && *o.duration > 0))
      bad_flag("--duration", "> 0 s (omit it for the scenario's duration)", format_number(*o.duration));
    s.loop.duration = *o.duration;
  }
  if (o.window_start) {
    if (!(std::isfinite(*o.window_start) && *o.window_start >= 0))
      bad_flag("--window-start", ">= 0 s (from the failure)", format_number(*o.window_start));
    s.loop.metrics_start = *o.window_start;
  }
  if (o.window_end) {
    if (!(*o.window_end > s.loop.metrics_start))
      bad_flag("--window-end", "> the window start " + format_number(s.loop.metrics_start) + " s",
               format_number(*o.window_end));
    if (!(*o.window_end <= s.loop.duration))
      bad_flag("--window-end", "<= the run's duration " + format_number(s.loop.duration) + " s (a longer window would "
               "be reported but not flown)", format_number(*o.window_end));
    s.loop.metrics_end = *o.window_end;
  }
  if (o.window_start && !(s.loop.metrics_end > s.loop.metrics_start))
    bad_flag("--window-start", "< the window end " + format_number(s.loop.metrics_end) + " s",
             format_number(*o.window_start));
  if (o.excess_threshold) {
    if (!(std::isfinite(*o.excess_threshold) && *o.excess_threshold >= 0))
      bad_flag("--excess-threshold", ">= 0 N", format_number(*o.excess_threshold));
    s.loop.excess_threshold = *o.excess_threshold;
  }
  if (o.inflation && wp) {
    if (!(std::isfinite(*o.inflation) && *o.inflation >= 0)) bad_flag("--inflation", ">= 0 (m)", format_number(*o.inflation));
    s.waypoint.field.inflation = *o.inflation;
  }
  if (o.phi_pe_deg) {
    if (!(std::isfinite(*o.phi_pe_deg) && std::abs(*o.phi_pe_deg) < 90))
      bad_flag("--phi-pe", "a finite |phi_PE| < 90 deg", format_number(*o.phi_pe_deg));
    s.planner.phi_pe = *o.phi_pe_deg * kDeg;
    s.vehicle.phi_pe = ValueSource::kGiven;
  }
  if (o.phi_pe_choice) {
    if (*o.phi_pe_choice == "paper") s.vehicle.phi_pe = ValueSource::kPaper;
    else if (*o.phi_pe_choice == "optimal") s.vehicle.phi_pe = ValueSource::kDerived;
    else bad_flag("--phi-pe", "degrees, paper or optimal", "'" + *o.phi_pe_choice + "'");
  }
  if (o.psmp_amplitude) {
    const std::string& a = *o.psmp_amplitude;
    if (!wp) bad_flag("--psmp-amplitude", "a waypoint scenario (II, III or a file of kind waypoint)", "'" + a + "'");
    if (a == "margin") {
      s.vehicle.amplitude = ValueSource::kDerived;
    } else if (a == "bound35" || a == "paper") {
      s.vehicle.amplitude = ValueSource::kPaper;
    } else {
      const std::optional<double> v = number_from_text(a);
      if (!v || !(*v > 0 && *v < 90))
        bad_flag("--psmp-amplitude", "margin, bound35 or a cap in (0, 90) deg", "'" + a + "'");
      s.planner.max_amplitude = *v * kDeg;
      s.vehicle.amplitude = ValueSource::kGiven;
    }
    s.planner.psmp_fixed_amplitude = 0.0;  // the rule typed replaces a preset's constant amplitude
  }
  if (o.psmp_fixed_amplitude_deg) {
    const double v = *o.psmp_fixed_amplitude_deg;
    if (!wp) bad_flag("--psmp-fixed-amplitude", "a waypoint scenario (II, III or a file of kind waypoint)", format_number(v));
    if (o.psmp_amplitude) bad_flag("--psmp-fixed-amplitude", "not together with --psmp-amplitude", format_number(v));
    if (!(std::isfinite(v) && v >= 0 && v < 90))
      bad_flag("--psmp-fixed-amplitude", "0 <= a < 90 deg (0 = design the amplitude by (34)-(35))", format_number(v));
    s.planner.psmp_fixed_amplitude = v * kDeg;
    if (v > 0) {
      s.vehicle.amplitude = ValueSource::kGiven;
      s.planner.max_amplitude = std::numeric_limits<double>::infinity();
    }
  }
  if (o.psmp_frequency_factor) {
    const double v = *o.psmp_frequency_factor;
    if (!wp) bad_flag("--psmp-frequency-factor", "a waypoint scenario (II, III or a file of kind waypoint)", format_number(v));
    if (!(std::isfinite(v) && v >= 0.5 && v <= 2))
      bad_flag("--psmp-frequency-factor", "0.5 <= factor <= 2 (omega_p = factor x psi_dot_PSMP; 1 = eq. (34))",
               format_number(v));
    s.planner.psmp_frequency_factor = v;
  }
  if (o.bsc_filter) {
    const std::string& b = *o.bsc_filter;
    if (b == "spin_scaled") {
      s.vehicle.bsc_filter = ValueSource::kDerived;
    } else if (b == "code") {
      s.vehicle.bsc_filter = ValueSource::kGiven;
      s.bsc_filter_bandwidth.reset();
    } else {
      const std::optional<double> v = number_from_text(b);
      if (!v || !(*v > 0))
        bad_flag("--bsc-filter", "spin_scaled, code (100 rad/s) or a bandwidth > 0 rad/s", "'" + b + "'");
      s.vehicle.bsc_filter = ValueSource::kGiven;
      s.bsc_filter_bandwidth = *v;
    }
  }
  if (o.bsc_c1) {
    if (!(std::isfinite(*o.bsc_c1) && *o.bsc_c1 > 0)) bad_flag("--bsc-c1", "> 0 (1/s)", format_number(*o.bsc_c1));
    s.bsc_c1 = *o.bsc_c1;
  }
  if (o.bsc_k) {
    if (!(std::isfinite(*o.bsc_k) && *o.bsc_k > 0)) bad_flag("--bsc-k", "> 0 (1/s)", format_number(*o.bsc_k));
    s.bsc_k = *o.bsc_k;
  }
  if (o.thrust_allocation) {
    const std::string& a = *o.thrust_allocation;
    if (a == "derived") {
      s.vehicle.allocation = ValueSource::kDerived;
    } else if (a == "unclipped" || a == "limit_aware") {
      s.vehicle.allocation = ValueSource::kGiven;
      s.thrust_allocation = a == "unclipped" ? ThrustAllocation::kUnclipped : ThrustAllocation::kLimitAware;
    } else {
      bad_flag("--thrust-allocation", "unclipped, limit_aware or derived", "'" + a + "'");
    }
  }
  if (o.margin) {
    if (!wp) bad_flag("--margin", "a waypoint scenario (II, III or a file of kind waypoint)", "'" + *o.margin + "'");
    try {
      s.vehicle.margin = parse_thrust_margin(*o.margin);
    } catch (const std::invalid_argument& e) {
      throw BadInput(std::string("--margin: ") + e.what());
    }
  }
  if (o.asmp_horizon) {
    const std::string& h = *o.asmp_horizon;
    s.vehicle.horizon_given = true;
    if (h == "certified" || h == "minimal_certified") {
      s.planner.asmp_horizon = std::nullopt;
    } else {
      const std::optional<double> v = number_from_text(h);
      if (!v || *v < 0)
        bad_flag("--asmp-horizon", "a horizon > 0 s, or 0 / certified for the minimal certified horizon of eq. (29)",
                 "'" + h + "'");
      if (*v == 0) s.planner.asmp_horizon = std::nullopt;
      else s.planner.asmp_horizon = *v;
    }
  }
  if (o.heading_tol_deg && wp) {
    if (!(std::isfinite(*o.heading_tol_deg) && *o.heading_tol_deg >= 0 && *o.heading_tol_deg < 180))
      bad_flag("--heading-tol", "0 <= tolerance < 180 (deg)", format_number(*o.heading_tol_deg));
    s.planner.heading_tolerance = *o.heading_tol_deg * kDeg;
  }
  if (o.waypoints) {
    const std::string& w = *o.waypoints;
    if (w != "file" && w != "authors" && w != "rrtstar")
      bad_flag("--waypoints", "file (or authors), or rrtstar", "'" + w + "'");
    if (!wp) bad_flag("--waypoints", "a waypoint scenario (II, III)", "scenario " + s.name);
    if (w == "rrtstar" && !s.waypoint.rrt_star)
      bad_flag("--waypoints", "file for scenario " + s.name + " (rrtstar needs an [rrt_star] table, as in III)",
               "rrtstar");
    s.waypoint.plan_route = w == "rrtstar";
  }
  if (s.waypoint.rrt_star) {
    // The RRT* options validate themselves (RrtStarOptions::IsValid); the flag is named.
    RrtStarOptions& r = *s.waypoint.rrt_star;
    auto check = [&r](const char* flag) {
      std::string why;
      if (!r.IsValid(&why)) throw BadInput(std::string(flag) + ": RrtStarOptions." + why);
    };
    if (o.rrt_seed) {
      r.seed = *o.rrt_seed;
      check("--rrt-seed");
    }
    if (o.rrt_inflation) {
      r.inflation = *o.rrt_inflation;
      check("--rrt-inflation");
    }
    if (o.rrt_iterations) {
      r.max_iterations = *o.rrt_iterations;
      check("--rrt-iterations");
    }
  }
  if (o.compare_governor) {
    if (!s.governor_comparison)
      bad_flag("--compare-governor", "a scenario with a [governor_comparison] table (--scenario III)",
               "scenario " + s.name);
    s.compare_governor = true;
  }
  if (o.governor) {
    if (!s.governor_comparison)
      bad_flag("--governor", "a scenario with a [governor_comparison] table (--scenario III)", "scenario " + s.name);
    if (*o.governor == "one_step") s.governor_comparison->governor.variant = GovernorVariant::kOneStep;
    else if (*o.governor == "predictive") s.governor_comparison->governor.variant = GovernorVariant::kPredictive;
    else bad_flag("--governor", "one_step or predictive", "'" + *o.governor + "'");
  }
  if (o.governor_horizon_steps) {
    if (!s.governor_comparison)
      bad_flag("--governor-horizon-steps", "a scenario with a [governor_comparison] table (--scenario III)",
               "scenario " + s.name);
    PredictiveGovernorOptions& p = s.governor_comparison->governor.predictive;
    if (!(*o.governor_horizon_steps >= 1 && *o.governor_horizon_steps <= 400))
      bad_flag("--governor-horizon-steps", "in [1, 400]", std::to_string(*o.governor_horizon_steps));
    p.horizon_steps = *o.governor_horizon_steps;
    p.blocks = std::min(p.blocks, p.horizon_steps);
  }
  if (!o.governor_horizon_sweep.empty()) {
    if (!s.governor_comparison)
      bad_flag("--governor-horizon-sweep", "a scenario with a [governor_comparison] table (--scenario III)",
               "scenario " + s.name);
    if (o.governor_horizon_sweep.size() > 64)
      bad_flag("--governor-horizon-sweep", "at most 64 horizons", std::to_string(o.governor_horizon_sweep.size()));
    for (double h : o.governor_horizon_sweep) {
      if (!(std::isfinite(h) && h > 0)) bad_flag("--governor-horizon-sweep", "horizons > 0 (s)", format_number(h));
      const GovernorBaseline& b = s.governor_comparison->governor;
      const double n = h / b.predictive.period;
      if (b.variant == GovernorVariant::kPredictive &&
          !(std::abs(n - std::round(n)) <= 1e-6 * std::max(1.0, n) && std::round(n) >= 1 && std::round(n) <= 400))
        bad_flag("--governor-horizon-sweep",
                 "whole multiples (1 to 400) of the predictive governor's period " + format_number(b.predictive.period) + " s",
                 format_number(h));
    }
    s.governor_comparison->horizon_sweep_s = o.governor_horizon_sweep;
    s.compare_governor = true;
  }
  if (o.governor_set) {
    GovernorInputSet set = GovernorInputSet::kExactRotorLimits;
    if (*o.governor_set == "exact") set = GovernorInputSet::kExactRotorLimits;
    else if (*o.governor_set == "code") set = GovernorInputSet::kCodeBox;
    else bad_flag("--governor-set", "exact or code", "'" + *o.governor_set + "'");
    if (s.governor_comparison) s.governor_comparison->governor.options.input_set = set;
  }
  if (o.governor_model) {
    bool swap = false;
    if (*o.governor_model == "corrected") swap = false;
    else if (*o.governor_model == "authors_swap") swap = true;
    else bad_flag("--governor-model", "corrected or authors_swap", "'" + *o.governor_model + "'");
    if (s.governor_comparison) s.governor_comparison->governor.options.authors_axis_swap = swap;
  }
  if (s.governor_comparison) {
    if (o.noise_seed) s.governor_comparison->noise.seed = *o.noise_seed;
    if (o.noise_sd) {
      if (!(std::isfinite(*o.noise_sd) && *o.noise_sd >= 0)) bad_flag("--noise-sd", ">= 0 (m)", format_number(*o.noise_sd));
      s.governor_comparison->noise.sd = *o.noise_sd;
    }
  }
  if (o.dt && s.governor_comparison) {
    // The predictive governor predicts with the closed loop the simulator flies, at the
    // simulator's step (baselines/predictive_governor.hpp): --dt moves both, or is refused.
    PredictiveGovernorOptions& p = s.governor_comparison->governor.predictive;
    const double kept = p.model_step;
    p.model_step = *o.dt;
    std::string why;
    if (!p.IsValid(&why)) {
      std::ostringstream period;
      period.precision(10);
      period << p.period;
      if (s.governor_comparison->governor.variant == GovernorVariant::kPredictive)
        bad_flag("--dt",
                 "a divisor of the predictive governor's period " + period.str() +
                     " s with at most 1000 steps per period (its prediction steps at the simulator's step)",
                 format_number(*o.dt));
      p.model_step = kept;  // the one-step governor flies: the predictive model is not used
    }
  }
}

std::string scenario_json(const ScenarioReport& r) { return render(r).first.dump(1) + "\n"; }

std::string scenario_text(const ScenarioReport& r) { return render(r).second; }

namespace {

/// The measured figures of a report: JSON object (empty if none) and text.
std::pair<json, std::string> render_timings(const ScenarioReport& r) {
  json j = json::object();
  std::ostringstream text;
  if (r.route && r.route->rrt) {
    j["route_rrt_planning_time_ms"] = num(r.route->rrt->planning_time_ms);
    text << "Scenario " << r.spec.name << ": RRT* route planned in " << txt_num(r.route->rrt->planning_time_ms, 1)
         << " ms\n";
  }
  if (r.governor_comparison) comparison_timing_out(r, j, text);
  if (r.governor_sweep) sweep_timing_out(r, j, text);
  return {j, text.str()};
}

}  // namespace

std::string scenario_timings_json(const ScenarioReport& r) {
  const json j = render_timings(r).first;
  return j.empty() ? "" : j.dump();
}

std::string scenario_timings_text(const ScenarioReport& r) { return render_timings(r).second; }

ScenarioRecorders::ScenarioRecorders(const ScenarioSpec& spec, std::string command_unit)
    : capacity_(static_cast<size_t>(spec.loop.duration / spec.loop.dt) + 2), unit_(std::move(command_unit)) {}

Recorder* ScenarioRecorders::operator()(VirtualControl law, bool with_planner) {
  const std::string key = std::string(to_string(law)) + (with_planner ? "_planner" : "_standalone");
  auto rec = std::make_unique<Recorder>(4, capacity_, unit_);
  Recorder* p = rec.get();
  recs_[key] = std::move(rec);
  return p;
}

std::string thinned_time_series_csv(const Recorder& rec, int every) {
  if (every < 1) throw BadInput("--record-every: expected >= 1, got " + std::to_string(every));
  std::ostringstream out;
  out.precision(17);
  out << Recorder::csv_header(rec.num_rotors(), rec.command_unit()) << '\n';
  const std::vector<Sample>& s = rec.samples();
  for (size_t i = 0; i < s.size(); ++i) {
    if (!(i % static_cast<size_t>(every) == 0 || i + 1 == s.size())) continue;
    out << s[i].t;
    for (int k = 0; k < s[i].x.size(); ++k) out << ',' << s[i].x(k);
    for (int k = 0; k < rec.num_rotors(); ++k) out << ',' << s[i].commanded(k);
    for (int k = 0; k < rec.num_rotors(); ++k) out << ',' << s[i].applied(k);
    out << ',' << s[i].excess << '\n';
  }
  return out.str();
}

std::vector<fs::path> write_scenario_files(const fs::path& dir, const ScenarioReport& r,
                                           const ScenarioRecorders* recorders, int record_every,
                                           std::vector<std::string>* warnings) {
  std::vector<fs::path> written;
  auto put = [&](const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    write_file_atomic(p, text);
    written.push_back(p);
  };
  const std::string base = "scenario_" + r.spec.name;
  if (r.monte_carlo) put(base + "_runs.csv", monte_carlo_csv(*r.monte_carlo));
  if (r.grid)
    for (const GridController& g : r.grid->controllers) put(base + "_" + to_string(g.law) + ".csv", grid_csv(*r.grid, g));
  if (r.waypoint && recorders)
    for (const auto& kv : recorders->recorders())
      put(base + "_" + kv.first + ".csv", thinned_time_series_csv(*kv.second, record_every));
  if (r.governor_sweep) {
    put(base + "_governor_horizon_sweep.json", scenario_json(r));
    const fs::path svg = dir / (base + "_governor_horizon_sweep.svg");
    std::ostringstream g;
    g << gnuplot_datablock("sweep", sweep_csv(*r.governor_sweep))
      << "set datafile separator ','\nset key outside bottom center horizontal\n"
      << "set title " << gnuplot_quote("Reference governor (" + governor_label(r.spec.governor_comparison->governor) +
                                       "): scenario " + r.spec.name) << "\n"
      << "set xlabel 'prediction horizon [s]'\nset ylabel 'share of runs [%]'\nset yrange [-5:105]\nset grid\n"
      << "set logscale x\n"
      << "plot $sweep skip 1 u 1:2 w lp lw 2 pt 7 lc rgb '#c00000' t 'collision rate', "
      << "$sweep skip 1 u 1:3 w lp lw 2 pt 5 lc rgb '#1f77b4' t 'arrival rate'\n";
    const PlotReport p = write_svg_plot(svg, g.str(), 800, 500);
    if (p) written.push_back(svg);
    else if (warnings) warnings->push_back("warning: " + svg.string() + " not written (" + to_string(p.status) + ": " + p.message + ")");
    return written;
  }
  put(base + (r.governor_comparison ? "_governor_comparison.json" : "_summary.json"), scenario_json(r));
  return written;
}

}  // namespace ftmr::io
