// TOML scenario loader (format: include/ftmr/scenario/scenario_file.hpp). toml++ stays private to
// this translation unit. Strategy as in core/airframe_io.cpp: parse the whole document, check
// every key, type and condition while filling a local ScenarioSpec, run ScenarioSpec::IsValid()
// as a final gate and only then return it. Any error throws
// ScenarioFileError("<file>:<line>: <key>: <condition>").
#include "ftmr/scenario/scenario_file.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <toml++/toml.h>

#include "ftmr/core/format.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr {
namespace {

std::string fmt(double v) { return format_number(v); }
/// A value read from the file, as typed (shortest form up to 10 digits).
std::string short_num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "nothing";
  }
}

/// Error context: file name; every value is read with its dotted key for the messages.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::node* where, const std::string& key, const std::string& condition) const {
    std::ostringstream s;
    s << file_;
    if (where && where->source().begin.line > 0) s << ':' << where->source().begin.line;
    s << ": " << key << ": " << condition;
    throw ScenarioFileError(s.str());
  }

  /// Rejects keys of `t` that are not in `allowed`.
  void check_keys(const toml::table& t, const std::string& prefix, std::initializer_list<const char*> allowed) const {
    for (const auto& [k, v] : t) {
      const std::string_view name = k.str();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; })) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(&v, prefix + std::string(name), "unknown key (allowed: " + list + ")");
      }
    }
  }

  const toml::node* require(const toml::table& t, const std::string& prefix, const char* key) const {
    const toml::node* n = t.get(key);
    if (!n) fail(&t, prefix + key, "required key is missing");
    return n;
  }

  /// A finite number (TOML integer or float).
  double number(const toml::node& n, const std::string& key) const {
    double v = 0;
    if (const auto* i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = n.as_floating_point()) {
      v = f->get();
    } else {
      fail(&n, key, std::string("expected a number, got ") + type_name(n));
    }
    if (!std::isfinite(v)) fail(&n, key, "expected a finite number, got " + fmt(v));
    return v;
  }

  /// A number with a condition: `ok(v)` must hold, else "must be <cond>, got v".
  template <class Pred>
  double number(const toml::node& n, const std::string& key, Pred ok, const std::string& cond) const {
    const double v = number(n, key);
    if (!ok(v)) fail(&n, key, "must be " + cond + ", got " + fmt(v));
    return v;
  }

  long long integer(const toml::node& n, const std::string& key, long long lo, long long hi) const {
    const auto* i = n.as_integer();
    if (!i) fail(&n, key, std::string("expected an integer, got ") + type_name(n));
    const long long v = i->get();
    if (v < lo || v > hi)
      fail(&n, key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
    return v;
  }

  bool boolean(const toml::node& n, const std::string& key) const {
    const auto* b = n.as_boolean();
    if (!b) fail(&n, key, std::string("expected a boolean, got ") + type_name(n));
    return b->get();
  }

  std::string string(const toml::node& n, const std::string& key) const {
    const auto* s = n.as_string();
    if (!s) fail(&n, key, std::string("expected a string, got ") + type_name(n));
    return s->get();
  }

  /// One of `names` (returns its index).
  size_t choice(const toml::node& n, const std::string& key, std::initializer_list<const char*> names) const {
    const std::string s = string(n, key);
    size_t i = 0;
    std::string list;
    for (const char* a : names) {
      if (s == a) return i;
      list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
      ++i;
    }
    fail(&n, key, "expected one of " + list + ", got \"" + s + "\"");
  }

  const toml::table& table(const toml::node& n, const std::string& key) const {
    const auto* t = n.as_table();
    if (!t) fail(&n, key, std::string("expected a table, got ") + type_name(n));
    return *t;
  }

  const toml::array& array(const toml::node& n, const std::string& key, std::optional<size_t> size = {}) const {
    const auto* a = n.as_array();
    if (!a) fail(&n, key, std::string("expected an array, got ") + type_name(n));
    if (size && a->size() != *size)
      fail(&n, key, "expected an array of " + std::to_string(*size) + " numbers, got " + std::to_string(a->size()) +
                        " elements");
    return *a;
  }

  /// An array of exactly `size` finite numbers.
  std::vector<double> numbers(const toml::node& n, const std::string& key, size_t size) const {
    const toml::array& a = array(n, key, size);
    std::vector<double> v;
    for (size_t i = 0; i < a.size(); ++i) v.push_back(number(*a.get(i), key + "[" + std::to_string(i) + "]"));
    return v;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

constexpr double kDeg = kScenarioDeg;

/// An optional sub-table (nullptr if absent).
const toml::table* sub(const Reader& r, const toml::table& root, const char* key) {
  const toml::node* n = root.get(key);
  return n ? &r.table(*n, key) : nullptr;
}

VirtualControl law_of(const Reader& r, const toml::node& n, const std::string& key) {
  switch (r.choice(n, key, {"PD", "SMC", "BSC"})) {
    case 0: return VirtualControl::kPD;
    case 1: return VirtualControl::kSMC;
    default: return VirtualControl::kBSC;
  }
}

auto positive = [](double v) { return v > 0; };
auto non_negative = [](double v) { return v >= 0; };
auto below_90 = [](double v) { return std::abs(v) < 90; };

void read_simulation(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "simulation.";
  r.check_keys(t, p, {"step_s", "duration_s", "excess_threshold_N", "metrics_window_s"});
  s.loop.dt = r.number(*r.require(t, p, "step_s"), p + "step_s", positive, "> 0 s");
  const toml::node* dn = r.require(t, p, "duration_s");
  s.loop.duration = r.number(*dn, p + "duration_s", positive, "> 0 s");
  if (!(s.loop.duration >= s.loop.dt))
    r.fail(dn, p + "duration_s", "must be >= step_s (" + short_num(s.loop.dt) + " s), got " + fmt(s.loop.duration));
  if (const toml::node* n = t.get("excess_threshold_N"))
    s.loop.excess_threshold = r.number(*n, p + "excess_threshold_N", non_negative, ">= 0 N");
  if (const toml::node* n = t.get("metrics_window_s")) {
    const std::vector<double> w = r.numbers(*n, p + "metrics_window_s", 2);
    if (!(w[0] >= 0 && w[1] > w[0]))
      r.fail(n, p + "metrics_window_s", "must be [start, end] with 0 <= start < end s, got [" + fmt(w[0]) + ", " +
                                            fmt(w[1]) + "]");
    s.loop.metrics_start = w[0];
    s.loop.metrics_end = w[1];
  }
}

void read_start(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "start.";
  if (s.kind != ScenarioKind::kWaypoint) {
    r.check_keys(t, p, {"altitude_m"});
    s.x0 = State::Zero();
    s.x0(kZ) = r.number(*r.require(t, p, "altitude_m"), p + "altitude_m", positive, "> 0 m");
    return;
  }
  r.check_keys(t, p, {"position_m", "velocity_m_s", "attitude_deg", "body_rates_deg_s"});
  s.x0 = State::Zero();
  const toml::node* pn = r.require(t, p, "position_m");
  const std::vector<double> pos = r.numbers(*pn, p + "position_m", 3);
  if (!(pos[2] > 0)) r.fail(pn, p + "position_m[2]", "must be > 0 m (altitude, z up), got " + fmt(pos[2]));
  for (int i = 0; i < 3; ++i) s.x0(kX + i) = pos[static_cast<size_t>(i)];
  if (const toml::node* n = t.get("velocity_m_s")) {
    const std::vector<double> v = r.numbers(*n, p + "velocity_m_s", 3);
    for (int i = 0; i < 3; ++i) s.x0(kVx + i) = v[static_cast<size_t>(i)];
  }
  if (const toml::node* n = t.get("attitude_deg")) {
    const std::vector<double> a = r.numbers(*n, p + "attitude_deg", 3);
    if (!(below_90(a[0]) && below_90(a[1])))
      r.fail(n, p + "attitude_deg", "roll and pitch must be within (-90, 90) deg, got [" + fmt(a[0]) + ", " +
                                        fmt(a[1]) + ", ...]");
    for (int i = 0; i < 3; ++i) s.x0(kPhi + i) = a[static_cast<size_t>(i)] * kDeg;
  }
  if (const toml::node* n = t.get("body_rates_deg_s")) {
    const std::vector<double> w = r.numbers(*n, p + "body_rates_deg_s", 3);
    for (int i = 0; i < 3; ++i) s.x0(kP + i) = w[static_cast<size_t>(i)] * kDeg;
  }
}

void read_planner(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "planner.";
  r.check_keys(t, p,
               {"phi_pe_deg", "asmp_horizon_s", "asmp_horizon_fallback_s", "attitude_replanning",
                "heading_tolerance_deg", "lookahead_distance_m", "switch_on_closest_approach", "hold_time_s",
                "eps_attitude_rad", "eps_pe_rad", "eps_position_m", "replan_every_orbit", "min_replan_interval_s",
                "amplitude_fraction", "psmp_amplitude", "psmp_max_amplitude_deg", "psmp_margin",
                "psmp_fixed_amplitude_deg", "psmp_frequency_factor"});
  PlannerOptions& o = s.planner;
  // Vehicle values (docs/vehicle-defaults.md): a number is given, "paper" the paper's choice, an
  // absent key (or "optimal" / "margin") is derived for the airframe flown.
  if (const toml::node* n = t.get("phi_pe_deg")) {
    if (n->is_string()) {
      s.vehicle.phi_pe = r.choice(*n, p + "phi_pe_deg", {"optimal", "paper"}) == 0 ? ValueSource::kDerived
                                                                                  : ValueSource::kPaper;
    } else {
      o.phi_pe = r.number(*n, p + "phi_pe_deg", below_90, "within (-90, 90) deg (or \"optimal\", \"paper\")") * kDeg;
      s.vehicle.phi_pe = ValueSource::kGiven;
    }
  }
  if (const toml::node* n = t.get("psmp_amplitude"))
    s.vehicle.amplitude = r.choice(*n, p + "psmp_amplitude", {"margin", "bound35"}) == 0 ? ValueSource::kDerived
                                                                                        : ValueSource::kPaper;
  if (const toml::node* n = t.get("psmp_max_amplitude_deg")) {
    if (t.get("psmp_amplitude")) r.fail(n, p + "psmp_max_amplitude_deg", "not allowed together with psmp_amplitude");
    o.max_amplitude = r.number(*n, p + "psmp_max_amplitude_deg", [](double v) { return v > 0 && v < 90; },
                               "in (0, 90) deg") * kDeg;
    s.vehicle.amplitude = ValueSource::kGiven;
  }
  if (const toml::node* n = t.get("psmp_fixed_amplitude_deg")) {
    if (t.get("psmp_amplitude") || t.get("psmp_max_amplitude_deg"))
      r.fail(n, p + "psmp_fixed_amplitude_deg", "not allowed together with psmp_amplitude or psmp_max_amplitude_deg");
    o.psmp_fixed_amplitude = r.number(*n, p + "psmp_fixed_amplitude_deg", [](double v) { return v >= 0 && v < 90; },
                                      "in [0, 90) deg (0 = designed by (34)-(35))") * kDeg;
    if (o.psmp_fixed_amplitude > 0) s.vehicle.amplitude = ValueSource::kGiven;
  }
  if (const toml::node* n = t.get("psmp_frequency_factor"))
    o.psmp_frequency_factor = r.number(*n, p + "psmp_frequency_factor", [](double v) { return v >= 0.5 && v <= 2; },
                                       "in [0.5, 2] (omega_p / psi_dot_PSMP; 1 = eq. (34))");
  if (const toml::node* n = t.get("psmp_margin")) {
    try {
      s.vehicle.margin = parse_thrust_margin(r.string(*n, p + "psmp_margin"));
    } catch (const std::invalid_argument& e) {
      r.fail(n, p + "psmp_margin", e.what());
    }
  }
  if (const toml::node* n = t.get("asmp_horizon_s")) {
    s.vehicle.horizon_given = true;
    if (n->is_string()) {
      r.choice(*n, p + "asmp_horizon_s", {"minimal_certified"});
      o.asmp_horizon = std::nullopt;
    } else if (n->is_number()) {
      o.asmp_horizon = r.number(*n, p + "asmp_horizon_s", positive, "> 0 s (or \"minimal_certified\")");
    } else {
      r.fail(n, p + "asmp_horizon_s", std::string("expected a number > 0 s or \"minimal_certified\", got ") + type_name(*n));
    }
  }
  if (const toml::node* n = t.get("asmp_horizon_fallback_s"))
    o.asmp_horizon_fallback = r.number(*n, p + "asmp_horizon_fallback_s", positive, "> 0 s");
  if (const toml::node* n = t.get("attitude_replanning")) s.attitude_replanning = r.boolean(*n, p + "attitude_replanning");
  if (const toml::node* n = t.get("heading_tolerance_deg"))
    o.heading_tolerance = r.number(*n, p + "heading_tolerance_deg", [](double v) { return v >= 0 && v < 180; },
                                   "in [0, 180) deg") * kDeg;
  if (const toml::node* n = t.get("lookahead_distance_m"))
    o.lookahead_distance = r.number(*n, p + "lookahead_distance_m", non_negative, ">= 0 m");
  if (const toml::node* n = t.get("switch_on_closest_approach"))
    o.switch_on_closest_approach = r.boolean(*n, p + "switch_on_closest_approach");
  if (const toml::node* n = t.get("hold_time_s")) o.hold_time = r.number(*n, p + "hold_time_s", non_negative, ">= 0 s");
  if (const toml::node* n = t.get("eps_attitude_rad")) o.eps_attitude = r.number(*n, p + "eps_attitude_rad", positive, "> 0 rad");
  if (const toml::node* n = t.get("eps_pe_rad")) o.eps_pe = r.number(*n, p + "eps_pe_rad", positive, "> 0 rad");
  if (const toml::node* n = t.get("eps_position_m")) o.eps_position = r.number(*n, p + "eps_position_m", positive, "> 0 m");
  if (const toml::node* n = t.get("replan_every_orbit")) o.replan_every_orbit = r.boolean(*n, p + "replan_every_orbit");
  if (const toml::node* n = t.get("min_replan_interval_s"))
    o.min_replan_interval = r.number(*n, p + "min_replan_interval_s", non_negative, ">= 0 s");
  if (const toml::node* n = t.get("amplitude_fraction"))
    o.amplitude_fraction = r.number(*n, p + "amplitude_fraction", [](double v) { return v > 0 && v <= 1; }, "in (0, 1]");
}

void read_monte_carlo(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "monte_carlo.";
  r.check_keys(t, p, {"runs", "seed", "phi0_mean_deg", "phi0_sd_deg", "theta0_deg"});
  MonteCarloSpec& m = s.monte_carlo;
  m.runs = static_cast<int>(r.integer(*r.require(t, p, "runs"), p + "runs", 1, 1000000));
  m.seed = static_cast<std::uint64_t>(r.integer(*r.require(t, p, "seed"), p + "seed", 0, INT64_MAX));
  m.phi0_mean = r.number(*r.require(t, p, "phi0_mean_deg"), p + "phi0_mean_deg", below_90, "within (-90, 90) deg") * kDeg;
  m.phi0_sd = r.number(*r.require(t, p, "phi0_sd_deg"), p + "phi0_sd_deg", non_negative, ">= 0 deg") * kDeg;
  if (const toml::node* n = t.get("theta0_deg")) m.theta0 = r.number(*n, p + "theta0_deg", below_90, "within (-90, 90) deg") * kDeg;
}

void read_grid(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "grid.";
  r.check_keys(t, p, {"range_deg", "step_deg", "phi_pe_candidates_deg"});
  GridSpec& g = s.grid;
  const toml::node* rn = r.require(t, p, "range_deg");
  const std::vector<double> range = r.numbers(*rn, p + "range_deg", 2);
  if (!(below_90(range[0]) && below_90(range[1]) && range[0] <= range[1]))
    r.fail(rn, p + "range_deg", "must be [lo, hi] with -90 < lo <= hi < 90 deg, got [" + fmt(range[0]) + ", " +
                                    fmt(range[1]) + "]");
  g.lo = range[0] * kDeg;
  g.hi = range[1] * kDeg;
  g.step = r.number(*r.require(t, p, "step_deg"), p + "step_deg", positive, "> 0 deg") * kDeg;
  const toml::node* cn = r.require(t, p, "phi_pe_candidates_deg");
  const toml::array& c = r.array(*cn, p + "phi_pe_candidates_deg");
  if (c.empty()) r.fail(cn, p + "phi_pe_candidates_deg", "must list at least one phi_PE candidate");
  g.phi_pe.clear();
  for (size_t i = 0; i < c.size(); ++i)
    g.phi_pe.push_back(r.number(*c.get(i), p + "phi_pe_candidates_deg[" + std::to_string(i) + "]", below_90,
                                "within (-90, 90) deg") * kDeg);
}

void read_route(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "route.";
  r.check_keys(t, p, {"waypoints_m", "safe_zone_radius_m", "switching_radius_m", "plan_with_rrt_star"});
  PlannerOptions& o = s.planner;
  const toml::node* wn = r.require(t, p, "waypoints_m");
  const toml::array& w = r.array(*wn, p + "waypoints_m");
  if (w.empty()) r.fail(wn, p + "waypoints_m", "must list at least one waypoint [x, y] (the last is the goal)");
  if (w.size() > static_cast<size_t>(kMaxWaypoints))
    r.fail(wn, p + "waypoints_m", "at most " + std::to_string(kMaxWaypoints) + " waypoints, got " + std::to_string(w.size()));
  o.num_waypoints = static_cast<int>(w.size());
  for (size_t i = 0; i < w.size(); ++i) {
    const std::vector<double> xy = r.numbers(*w.get(i), p + "waypoints_m[" + std::to_string(i) + "]", 2);
    o.waypoints[i] = {xy[0], xy[1]};
  }
  o.safe_zone_radius = r.number(*r.require(t, p, "safe_zone_radius_m"), p + "safe_zone_radius_m", positive, "> 0 m");
  o.switching_radius = r.number(*r.require(t, p, "switching_radius_m"), p + "switching_radius_m", positive, "> 0 m");
  if (const toml::node* n = t.get("plan_with_rrt_star")) s.waypoint.plan_route = r.boolean(*n, p + "plan_with_rrt_star");
}

void read_field(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "field.";
  r.check_keys(t, p, {"obstacles_m", "inflation_m"});
  ObstacleField& f = s.waypoint.field;
  if (const toml::node* on = t.get("obstacles_m")) {
    const toml::array& a = r.array(*on, p + "obstacles_m");
    if (a.size() > kMaxObstacles)
      r.fail(on, p + "obstacles_m", "must hold at most " + std::to_string(kMaxObstacles) + " obstacles (docs/limits.md), got " +
                                        std::to_string(a.size()));
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string k = p + "obstacles_m[" + std::to_string(i) + "]";
      const std::vector<double> b = r.numbers(*a.get(i), k, 4);
      if (!(b[2] > 0 && b[3] > 0))
        r.fail(a.get(i), k, "width and height (3rd and 4th of [x_min, y_min, width, height]) must be > 0 m, got " +
                                fmt(b[2]) + " x " + fmt(b[3]));
      f.obstacles.push_back({b[0], b[1], b[2], b[3]});
    }
  }
  if (const toml::node* n = t.get("inflation_m")) f.inflation = r.number(*n, p + "inflation_m", non_negative, ">= 0 m");
}

void read_flight(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "flight.";
  r.check_keys(t, p, {"position_gain_rad_per_m", "run_standalone", "stop_after_arrival_s"});
  WaypointSpec& w = s.waypoint;
  if (const toml::node* n = t.get("position_gain_rad_per_m"))
    w.position_gain = r.number(*n, p + "position_gain_rad_per_m", positive, "> 0 rad/m");
  if (const toml::node* n = t.get("run_standalone")) w.run_standalone = r.boolean(*n, p + "run_standalone");
  if (const toml::node* n = t.get("stop_after_arrival_s"))
    w.stop_after_arrival = r.number(*n, p + "stop_after_arrival_s", non_negative, ">= 0 s");
}

void read_pre_failure(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "pre_failure.";
  r.check_keys(t, p,
               {"duration_s", "goal_m", "tilt_limit_deg", "position_gain_rad_per_m", "velocity_gain_rad_s_per_m"});
  HealthyFlightOptions o;
  o.dt = s.loop.dt;  // the scenario's step
  const toml::node* dn = r.require(t, p, "duration_s");
  o.duration = r.number(*dn, p + "duration_s", positive, "> 0 s (the failure time)");
  if (!(o.duration >= o.dt))
    r.fail(dn, p + "duration_s", "must be >= simulation.step_s (" + short_num(o.dt) + " s), got " + fmt(o.duration));
  const std::vector<double> g = r.numbers(*r.require(t, p, "goal_m"), p + "goal_m", 2);
  o.goal = {g[0], g[1]};
  if (const toml::node* n = t.get("tilt_limit_deg"))
    o.tilt_limit = r.number(*n, p + "tilt_limit_deg", [](double v) { return v > 0 && v < 90; }, "in (0, 90) deg") * kDeg;
  if (const toml::node* n = t.get("position_gain_rad_per_m"))
    o.position_gain = r.number(*n, p + "position_gain_rad_per_m", positive, "> 0 rad/m");
  if (const toml::node* n = t.get("velocity_gain_rad_s_per_m"))
    o.velocity_gain = r.number(*n, p + "velocity_gain_rad_s_per_m", non_negative, ">= 0 rad s/m");
  s.waypoint.pre_failure = o;
}

void read_rrt_star(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "rrt_star.";
  r.check_keys(t, p,
               {"box_m", "planning_inflation_m", "goal_tolerance_m", "range_m", "iterations", "seed", "simplify",
                "goal_bias", "time_limit_s", "collision_resolution_m"});
  RrtStarOptions o;
  const toml::node* bn = r.require(t, p, "box_m");
  const std::vector<double> b = r.numbers(*bn, p + "box_m", 4);
  if (!(b[0] < b[1] && b[2] < b[3]))
    r.fail(bn, p + "box_m", "must be [x_min, x_max, y_min, y_max] with x_min < x_max and y_min < y_max");
  o.x_min = b[0], o.x_max = b[1], o.y_min = b[2], o.y_max = b[3];
  o.inflation = r.number(*r.require(t, p, "planning_inflation_m"), p + "planning_inflation_m", non_negative, ">= 0 m");
  o.goal_tolerance = r.number(*r.require(t, p, "goal_tolerance_m"), p + "goal_tolerance_m", positive, "> 0 m");
  o.range = r.number(*r.require(t, p, "range_m"), p + "range_m", positive, "> 0 m");
  o.max_iterations = static_cast<int>(r.integer(*r.require(t, p, "iterations"), p + "iterations", 1, 100000000));
  o.seed = static_cast<std::uint32_t>(r.integer(*r.require(t, p, "seed"), p + "seed", 1, UINT32_MAX));
  if (const toml::node* n = t.get("simplify")) o.simplify = r.boolean(*n, p + "simplify");
  if (const toml::node* n = t.get("goal_bias"))
    o.goal_bias = r.number(*n, p + "goal_bias", [](double v) { return v >= 0 && v <= 1; }, "in [0, 1]");
  if (const toml::node* n = t.get("time_limit_s")) o.time_limit = r.number(*n, p + "time_limit_s", positive, "> 0 s");
  if (const toml::node* n = t.get("collision_resolution_m"))
    o.collision_resolution = r.number(*n, p + "collision_resolution_m", positive, "> 0 m");
  s.waypoint.rrt_star = o;
}

void read_governor_comparison(const Reader& r, const toml::table& t, ScenarioSpec& s) {
  const std::string p = "governor_comparison.";
  r.check_keys(t, p,
               {"runs", "controller", "noise_sd_m", "noise_period_s", "noise_seed", "filter_wn_rad_s",
                "stop_on_collision", "stop_after_arrival_s", "governor", "predictive", "horizon_sweep_s"});
  GovernorComparisonSpec g;
  g.runs = static_cast<int>(r.integer(*r.require(t, p, "runs"), p + "runs", 1, 1000000));
  if (const toml::node* n = t.get("controller")) g.law = law_of(r, *n, p + "controller");
  if (const toml::node* n = t.get("noise_sd_m")) g.noise.sd = r.number(*n, p + "noise_sd_m", non_negative, ">= 0 m");
  if (const toml::node* n = t.get("noise_period_s")) g.noise.period = r.number(*n, p + "noise_period_s", positive, "> 0 s");
  if (const toml::node* n = t.get("noise_seed"))
    g.noise.seed = static_cast<std::uint64_t>(r.integer(*n, p + "noise_seed", 0, INT64_MAX));
  if (const toml::node* n = t.get("filter_wn_rad_s"))
    g.governor.filter_wn = r.number(*n, p + "filter_wn_rad_s", positive, "> 0 rad/s");
  if (const toml::node* n = t.get("stop_on_collision")) g.stop.on_collision = r.boolean(*n, p + "stop_on_collision");
  if (const toml::node* n = t.get("stop_after_arrival_s"))
    g.stop.after_arrival = r.number(*n, p + "stop_after_arrival_s", non_negative, ">= 0 s");
  if (const toml::node* gn = t.get("governor")) {
    const std::string q = p + "governor.";
    const toml::table& gt = r.table(*gn, p + "governor");
    r.check_keys(gt, q, {"variant", "period_s", "horizon_s", "roll_min_deg", "roll_max_deg", "input_set", "method"});
    if (const toml::node* n = gt.get("variant"))
      g.governor.variant = r.choice(*n, q + "variant", {"one_step", "predictive"}) == 0 ? GovernorVariant::kOneStep
                                                                                        : GovernorVariant::kPredictive;
    ReferenceGovernorOptions& o = g.governor.options;
    if (const toml::node* n = gt.get("period_s")) o.period = r.number(*n, q + "period_s", positive, "> 0 s");
    if (const toml::node* n = gt.get("horizon_s")) o.horizon = r.number(*n, q + "horizon_s", positive, "> 0 s");
    if (const toml::node* n = gt.get("roll_min_deg"))
      o.roll_min = r.number(*n, q + "roll_min_deg", [](double v) { return v >= 0 && v < 90; }, "in [0, 90) deg") * kDeg;
    if (const toml::node* n = gt.get("roll_max_deg")) {
      o.roll_max = r.number(*n, q + "roll_max_deg", [](double v) { return v > 0 && v < 90; }, "in (0, 90) deg") * kDeg;
      if (!(o.roll_max > o.roll_min)) r.fail(n, q + "roll_max_deg", "must be > roll_min_deg");
    }
    if (const toml::node* n = gt.get("input_set"))
      o.input_set = r.choice(*n, q + "input_set", {"exact", "code"}) == 0 ? GovernorInputSet::kExactRotorLimits
                                                                          : GovernorInputSet::kCodeBox;
    if (const toml::node* n = gt.get("method"))
      o.method = r.choice(*n, q + "method", {"slsqp", "cobyla"}) == 0 ? GovernorMethod::kSlsqp : GovernorMethod::kCobyla;
  }
  // Absent model_step_s: the predictive model steps at the simulator's step (it is the closed loop
  // the simulator flies, baselines/predictive_governor.hpp).
  const double default_model_step = g.governor.predictive.model_step;
  g.governor.predictive.model_step = s.loop.dt;
  if (const toml::node* pn = t.get("predictive")) {
    const std::string q = p + "predictive.";
    const toml::table& pt = r.table(*pn, p + "predictive");
    r.check_keys(pt, q,
                 {"period_s", "horizon_steps", "blocks", "model_step_s", "roll_min_deg", "roll_max_deg", "weight_path",
                  "weight_attitude", "weight_altitude", "weight_saturation", "max_evaluations", "xtol_deg"});
    PredictiveGovernorOptions& o = g.governor.predictive;
    if (const toml::node* n = pt.get("period_s")) o.period = r.number(*n, q + "period_s", positive, "> 0 s");
    if (const toml::node* n = pt.get("horizon_steps")) o.horizon_steps = static_cast<int>(r.integer(*n, q + "horizon_steps", 1, 400));
    if (const toml::node* n = pt.get("blocks")) o.blocks = static_cast<int>(r.integer(*n, q + "blocks", 1, 16));
    if (const toml::node* n = pt.get("model_step_s")) o.model_step = r.number(*n, q + "model_step_s", positive, "> 0 s");
    if (const toml::node* n = pt.get("roll_min_deg"))
      o.roll_min = r.number(*n, q + "roll_min_deg", [](double v) { return v > -90 && v < 90; }, "in (-90, 90) deg") * kDeg;
    if (const toml::node* n = pt.get("roll_max_deg")) {
      o.roll_max = r.number(*n, q + "roll_max_deg", [](double v) { return v > -90 && v < 90; }, "in (-90, 90) deg") * kDeg;
      if (!(o.roll_max > o.roll_min)) r.fail(n, q + "roll_max_deg", "must be > roll_min_deg");
    }
    if (const toml::node* n = pt.get("weight_path")) o.weight_path = r.number(*n, q + "weight_path", non_negative, ">= 0");
    if (const toml::node* n = pt.get("weight_attitude")) o.weight_attitude = r.number(*n, q + "weight_attitude", non_negative, ">= 0");
    if (const toml::node* n = pt.get("weight_altitude"))
      o.weight_altitude = r.number(*n, q + "weight_altitude", non_negative, ">= 0");
    if (const toml::node* n = pt.get("weight_saturation"))
      o.weight_saturation = r.number(*n, q + "weight_saturation", non_negative, ">= 0");
    if (const toml::node* n = pt.get("max_evaluations"))
      o.max_evaluations = static_cast<int>(r.integer(*n, q + "max_evaluations", 1, 100000));
    if (const toml::node* n = pt.get("xtol_deg")) o.xtol = r.number(*n, q + "xtol_deg", positive, "> 0 deg") * kDeg;
    std::string why;
    if (!o.IsValid(&why))
      r.fail(pn, q.substr(0, q.size() - 1), why + (pt.get("model_step_s") ? "" : " (model_step_s absent: simulation.step_s)"));
  } else if (std::string why; !g.governor.predictive.IsValid(&why)) {
    if (g.governor.variant == GovernorVariant::kPredictive)
      r.fail(&t, p + "predictive.model_step_s",
             "absent, so simulation.step_s " + short_num(s.loop.dt) + " s, which is not a divisor of the period " +
                 short_num(g.governor.predictive.period) + " s with at most 1000 steps: give model_step_s");
    g.governor.predictive.model_step = default_model_step;  // the one-step governor flies; not used
  }
  if (const toml::node* n = t.get("horizon_sweep_s")) {
    const toml::array& a = r.array(*n, p + "horizon_sweep_s");
    if (a.empty() || a.size() > 64) r.fail(n, p + "horizon_sweep_s", "expected 1 to 64 horizons (s)");
    for (size_t i = 0; i < a.size(); ++i)
      g.horizon_sweep_s.push_back(r.number(*a.get(i), p + "horizon_sweep_s[" + std::to_string(i) + "]", positive, "> 0 s"));
  }
  s.governor_comparison = g;
}

ScenarioSpec read_scenario(const Reader& r, const toml::table& root) {
  ScenarioSpec s;
  s.file = r.file();
  r.check_keys(root, "",
               {"name", "source", "notes", "kind", "published", "airframe", "failed_rotor", "controllers", "gains",
                "bsc_filter_bandwidth_rad_s", "thrust_allocation", "simulation", "start", "planner", "monte_carlo", "grid", "route", "field", "flight", "rrt_star",
                "governor_comparison", "pre_failure"});
  {
    const toml::node* n = r.require(root, "", "name");
    s.name = r.string(*n, "name");
    const bool ok = !s.name.empty() && std::all_of(s.name.begin(), s.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    });
    if (!ok) r.fail(n, "name", "must be non-empty letters, digits, '_', '-' or '.', got \"" + s.name + "\"");
  }
  s.source = r.string(*r.require(root, "", "source"), "source");
  if (s.source.empty()) r.fail(root.get("source"), "source", "must not be empty");
  if (const toml::node* n = root.get("notes")) r.string(*n, "notes");
  const toml::node* kn = r.require(root, "", "kind");
  switch (r.choice(*kn, "kind", {"hover_monte_carlo", "initial_condition_grid", "waypoint"})) {
    case 0: s.kind = ScenarioKind::kHoverMonteCarlo; break;
    case 1: s.kind = ScenarioKind::kGrid; break;
    default: s.kind = ScenarioKind::kWaypoint; break;
  }
  if (const toml::node* n = root.get("published")) {
    static constexpr PaperFigures figs[] = {PaperFigures::kNone, PaperFigures::kTable3ScenarioI,
                                            PaperFigures::kAuthorsGrid, PaperFigures::kTable3ScenarioII,
                                            PaperFigures::kTable4};
    s.paper = figs[r.choice(*n, "published",
                            {"none", "table3_scenario_I", "authors_grid_81x81", "table3_scenario_II", "table4"})];
  }
  {
    const toml::node* n = r.require(root, "", "airframe");
    const std::string a = r.string(*n, "airframe");
    if (a.empty()) r.fail(n, "airframe", "must name an airframe TOML file");
    const std::filesystem::path ap(a);
    s.airframe = ap.is_absolute() ? ap.string()
                                  : (std::filesystem::path(r.file()).parent_path() / ap).lexically_normal().string();
  }
  s.loop.failed_rotor = static_cast<int>(r.integer(*r.require(root, "", "failed_rotor"), "failed_rotor", 1, 12)) - 1;
  s.loop.t_fail = 0.0;  // the run starts at the fault state
  {
    const toml::node* n = r.require(root, "", "controllers");
    const toml::array& a = r.array(*n, "controllers");
    if (a.empty()) r.fail(n, "controllers", "must list at least one of \"PD\", \"SMC\", \"BSC\"");
    s.controllers.clear();
    for (size_t i = 0; i < a.size(); ++i) {
      const VirtualControl law = law_of(r, *a.get(i), "controllers[" + std::to_string(i) + "]");
      if (std::find(s.controllers.begin(), s.controllers.end(), law) != s.controllers.end())
        r.fail(a.get(i), "controllers[" + std::to_string(i) + "]", "listed twice");
      s.controllers.push_back(law);
    }
  }
  s.vehicle.gains = ValueSource::kDerived;  // absent: the authors' SMC (vehicle_values.cpp)
  if (const toml::node* n = root.get("gains")) {
    s.gains = r.choice(*n, "gains", {"paper", "code"}) == 0 ? GainPreset::kPaper : GainPreset::kCode;
    s.vehicle.gains = ValueSource::kGiven;
  }
  s.vehicle.bsc_filter = ValueSource::kDerived;  // absent: scaled to the flown PE spin
  if (const toml::node* n = root.get("bsc_filter_bandwidth_rad_s")) {
    if (n->is_string()) {
      r.choice(*n, "bsc_filter_bandwidth_rad_s", {"spin_scaled"});
    } else {
      s.bsc_filter_bandwidth = r.number(*n, "bsc_filter_bandwidth_rad_s", [](double v) { return v > 0; },
                                        "> 0 rad/s (or \"spin_scaled\")");
      s.vehicle.bsc_filter = ValueSource::kGiven;
    }
  }

  s.vehicle.allocation = ValueSource::kDerived;  // absent: limit-aware (vehicle_values.cpp)
  if (const toml::node* n = root.get("thrust_allocation")) {
    const int c = r.choice(*n, "thrust_allocation", {"unclipped", "limit_aware", "derived"});
    if (c < 2) {
      s.thrust_allocation = c == 0 ? ThrustAllocation::kUnclipped : ThrustAllocation::kLimitAware;
      s.vehicle.allocation = ValueSource::kGiven;
    }
  }

  read_simulation(r, r.table(*r.require(root, "", "simulation"), "simulation"), s);
  read_start(r, r.table(*r.require(root, "", "start"), "start"), s);
  // A file's vehicle values are derived unless it gives them ([planner] below).
  s.vehicle.phi_pe = ValueSource::kDerived;
  s.vehicle.horizon_given = false;
  s.vehicle.amplitude = ValueSource::kDerived;
  if (const toml::table* t = sub(r, root, "planner")) read_planner(r, *t, s);

  // Tables of one kind only.
  const bool wp = s.kind == ScenarioKind::kWaypoint;
  auto only = [&](const char* key, bool allowed) {
    if (root.get(key) && !allowed)
      r.fail(root.get(key), key, std::string("table not allowed for kind \"") + to_string(s.kind) + "\"");
  };
  only("monte_carlo", s.kind == ScenarioKind::kHoverMonteCarlo);
  only("grid", s.kind == ScenarioKind::kGrid);
  for (const char* k : {"route", "field", "flight", "rrt_star", "governor_comparison", "pre_failure"}) only(k, wp);
  switch (s.kind) {
    case ScenarioKind::kHoverMonteCarlo:
      read_monte_carlo(r, r.table(*r.require(root, "", "monte_carlo"), "monte_carlo"), s);
      break;
    case ScenarioKind::kGrid: read_grid(r, r.table(*r.require(root, "", "grid"), "grid"), s); break;
    case ScenarioKind::kWaypoint:
      read_route(r, r.table(*r.require(root, "", "route"), "route"), s);
      if (const toml::table* t = sub(r, root, "field")) read_field(r, *t, s);
      if (const toml::table* t = sub(r, root, "flight")) read_flight(r, *t, s);
      if (const toml::table* t = sub(r, root, "rrt_star")) read_rrt_star(r, *t, s);
      if (const toml::table* t = sub(r, root, "governor_comparison")) read_governor_comparison(r, *t, s);
      if (const toml::table* t = sub(r, root, "pre_failure")) read_pre_failure(r, *t, s);
      if (s.waypoint.plan_route && !s.waypoint.rrt_star)
        r.fail(root.get("route"), "route.plan_with_rrt_star", "needs an [rrt_star] table");
      break;
  }
  // Final gate: the model-level checks must agree.
  std::string why;
  if (!s.IsValid(&why)) throw ScenarioFileError(r.file() + ": ScenarioSpec." + why);
  return s;
}

}  // namespace

ScenarioSpec parse_scenario(std::string_view toml_text, std::string_view source_name) {
  const Reader reader{std::string(source_name)};
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source_name << ':' << e.source().begin.line << ':' << e.source().begin.column
      << ": TOML syntax error: " << e.description();
    throw ScenarioFileError(s.str());
  }
  return read_scenario(reader, root);
}

ScenarioSpec load_scenario_file(const std::string& path) {
  // Only regular files of bounded size: a directory, a device (/dev/zero) or a FIFO is refused
  // before anything is read (as load_airframe).
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st))
    throw ScenarioFileError(path + ": cannot open scenario file for reading: no such file");
  if (!std::filesystem::is_regular_file(st))
    throw ScenarioFileError(path + ": not a regular file (a scenario is a TOML file)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ScenarioFileError(path + ": cannot read its size: " + ec.message());
  if (size > kMaxScenarioFileBytes)
    throw ScenarioFileError(path + ": " + std::to_string(size) + " bytes; a scenario file is at most " +
                            std::to_string(kMaxScenarioFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioFileError(path + ": cannot open scenario file for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw ScenarioFileError(path + ": read error");
  return parse_scenario(buf.str(), path);
}

}  // namespace ftmr
