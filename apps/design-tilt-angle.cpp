// design-tilt-angle: choose the uniform rotor tilt of a multirotor for single-rotor-failure
// tolerance (Giribet et al., Sec. III, Example 2, Figs. 4-6, with the corrections of docs/papers.md H1-H12).
//
// For every tilt theta on a grid (paper convention: theta = 90 deg is the vertical rotor,
// tilt-from-vertical = 90 deg - theta; core/conventions.hpp) the airframe's rotor axes are set to
// a_i = -cos(theta) d_i + sin(theta) z_B and, for the nominal case and each single failure:
//   v_min   Lemma 3/4 minimum vertical thrust [N] for which the pseudo-inverse allocation
//           u = B~^+ [q; v] stays >= 0 for every ||q|| <= q_max (eq. (11))
//   f       worst-case min-norm non-negative allocation effort [command units] (Fig. 4)
//   margin  positive-kernel LP margin t* (Theorem 2; 0 = not fault tolerant)
//   loss    vertical-thrust loss 1 - sin(theta) (Fig. 6, docs/papers.md H8)
//   radius  largest torque ball [N m] around 0 attainable at hover thrust m g with the full
//           command box (attainable_set.hpp)
// and recommends: the theta minimising the failure-case v_min on the branch adjacent to 90 deg
// (paper: 73 deg, docs/papers.md H11), the theta minimising f (docs/papers.md H10), and the design angle:
// the theta closest to 90 deg with v_min <= m g after any single failure (docs/papers.md H12).
//
// Output: a table (or one JSON object with --json) on stdout, progress on stderr, CSV and SVG
// plots in --out. Exit codes: 0 ok, 2 bad configuration (flag or airframe file), 1 runtime error.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "ftmr/analysis/attainable_set.hpp"
#include "ftmr/analysis/fault_tolerance.hpp"
#include "ftmr/analysis/min_thrust.hpp"
#include "ftmr/analysis/tilt_sweep.hpp"
#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/constants.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace ftmr;
using namespace ftmr::analysis;

namespace {

double deg(double rad) { return rad * 180.0 / kPi; }
double rad(double d) { return d * kPi / 180.0; }

/// Configuration error: exit code 2.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CliOptions {
  std::string airframe;
  double qmax = 0.01;
  std::string failed = "all";
  double theta_min_deg = 60.0;
  double theta_max_deg = 120.0;
  double step_deg = 0.5;
  bool torque_plus_thrust = false;
  std::string out;
  bool plot = false;
  bool json = false;
};

std::string num(double x, int prec = 6) {
  std::ostringstream s;
  s << std::setprecision(prec) << x;
  return s.str();
}

/// json value of an optional number: null when empty (never NaN/inf).
json jnum(const std::optional<double>& v) {
  if (v && std::isfinite(*v)) return *v;
  return nullptr;
}

void validate(const CliOptions& o) {
  auto bad = [](const std::string& flag, const std::string& cond, const std::string& got) {
    throw ConfigError(flag + ": expected " + cond + ", got " + got);
  };
  if (!std::isfinite(o.qmax) || !(o.qmax > 0)) bad("--qmax", "a finite torque bound > 0 N m", num(o.qmax));
  if (!std::isfinite(o.theta_min_deg) || !(o.theta_min_deg > 0 && o.theta_min_deg < 180))
    bad("--theta-min", "an angle in (0, 180) deg", num(o.theta_min_deg));
  if (!std::isfinite(o.theta_max_deg) || !(o.theta_max_deg > 0 && o.theta_max_deg < 180))
    bad("--theta-max", "an angle in (0, 180) deg", num(o.theta_max_deg));
  if (!(o.theta_min_deg < o.theta_max_deg))
    bad("--theta-min", "a value < --theta-max (" + num(o.theta_max_deg) + " deg)", num(o.theta_min_deg));
  if (!std::isfinite(o.step_deg) || !(o.step_deg > 0)) bad("--step", "a step > 0 deg", num(o.step_deg));
  if (o.step_deg > o.theta_max_deg - o.theta_min_deg)
    bad("--step", "a step <= theta-max - theta-min = " + num(o.theta_max_deg - o.theta_min_deg) + " deg",
        num(o.step_deg));
  if ((o.theta_max_deg - o.theta_min_deg) / o.step_deg > 1e5)
    bad("--step", "at most 1e5 grid points", num(o.step_deg) + " deg");
  if (o.plot && o.out.empty()) throw ConfigError("--plot: requires --out DIR (the SVG files are written there)");
}

/// "all" -> nullopt, "j" (1-based) -> j-1. Throws ConfigError naming --failed.
std::optional<int> parse_failed(const std::string& s, int n) {
  if (s == "all") return std::nullopt;
  size_t pos = 0;
  int j = 0;
  try {
    j = std::stoi(s, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos != s.size() || pos == 0)
    throw ConfigError("--failed: expected \"all\" or a rotor number 1.." + std::to_string(n) + ", got \"" + s + "\"");
  if (j < 1 || j > n)
    throw ConfigError("--failed: unknown rotor " + s + ": the airframe has rotors 1.." + std::to_string(n));
  return j - 1;
}

/// Writes `text` to dir/name through a temporary file in the same directory, then renames.
void write_atomic(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path final_path = dir / name;
  const fs::path tmp = dir / ("." + name + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(tmp.string() + ": cannot open for writing");
    f << text;
    f.flush();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(tmp.string() + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(final_path.string() + ": rename from temporary file failed: " + ec.message());
  }
}

/// Everything the formatters need.
struct Design {
  CliOptions cli;
  Airframe airframe;
  std::optional<int> failed;
  TiltSweepReport sweep;
  std::vector<AttainableTiltSample> attainable;
  bool fault_tolerant_vertical = false;
  std::vector<PositiveKernelReport> vertical_kernel;  ///< per analysed rotor at 90 deg
  double eval_theta = kPi / 2;                         ///< angle of the per-rotor figures
  std::string eval_theta_label;
  std::vector<PositiveKernelReport> eval_kernel;
  std::vector<MinThrustReport> eval_min_thrust;
  std::vector<AttainableSetReport> eval_attainable;
  std::optional<double> theta_singular;
  std::string theta_singular_source;
  /// Sample with the largest attainable torque-ball radius (any allocation in the command box).
  std::optional<size_t> best_attainable;
  double seconds = 0.0;
};

std::vector<int> analysed_rotors(const Design& d) {
  std::vector<int> r;
  for (int j = 0; j < d.airframe.num_rotors(); ++j)
    if (!d.failed || *d.failed == j) r.push_back(j);
  return r;
}

Design run(const CliOptions& cli, const Airframe& airframe, std::optional<int> failed) {
  Design d;
  d.cli = cli;
  d.airframe = airframe;
  d.failed = failed;
  TiltSweepOptions o;
  o.theta_min = rad(cli.theta_min_deg);
  o.theta_max = rad(cli.theta_max_deg);
  o.theta_step = rad(cli.step_deg);
  o.failed_rotor = failed;
  o.q_max = cli.qmax;
  if (cli.torque_plus_thrust) {
    o.worst_case.variant = WorstCaseVariant::kTorqueAndThrust;
    o.worst_case.thrust = airframe.weight();
  }
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  const auto t0 = std::chrono::steady_clock::now();
  const int n_angles = static_cast<int>(std::floor((o.theta_max - o.theta_min) / o.theta_step + 1e-9)) + 1;
  std::cerr << "design-tilt-angle: sweeping " << n_angles << " angles x "
            << (failed ? 1 : airframe.num_rotors()) << " failure case(s) (min thrust, f, kernel LP)...\n";
  d.sweep = tilt_sweep(airframe, o);
  const auto t1 = std::chrono::steady_clock::now();
  std::cerr << "design-tilt-angle: sweep done in " << num(std::chrono::duration<double>(t1 - t0).count(), 3)
            << " s; attainable torque sets...\n";
  std::vector<double> thetas;
  for (const TiltSample& s : d.sweep.samples) thetas.push_back(s.theta);
  d.attainable = attainable_tilt_sweep(airframe, thetas, failed);
  const auto t2 = std::chrono::steady_clock::now();
  std::cerr << "design-tilt-angle: attainable sets done in " << num(std::chrono::duration<double>(t2 - t1).count(), 3)
            << " s\n";

  // Vertical rotors (theta = 90 deg): the standard configuration (Sec. III-A).
  const Airframe vertical = with_uniform_tilt(airframe, kPi / 2);
  d.fault_tolerant_vertical = true;
  for (int j : analysed_rotors(d)) {
    d.vertical_kernel.push_back(positive_kernel_test(vertical, j, o.kernel));
    d.fault_tolerant_vertical = d.fault_tolerant_vertical && d.vertical_kernel.back().fault_tolerant();
  }

  // Per-rotor figures at the design angle, else the min-thrust angle, else vertical.
  if (d.sweep.design.found) {
    d.eval_theta = d.sweep.design.theta;
    d.eval_theta_label = "design";
  } else if (d.sweep.min_failure_thrust.found) {
    d.eval_theta = d.sweep.min_failure_thrust.theta;
    d.eval_theta_label = "min_failure_thrust";
  } else {
    d.eval_theta_label = "vertical";
  }
  const Airframe at = with_uniform_tilt(airframe, d.eval_theta);
  MinThrustOptions mt = o.min_thrust;
  mt.q_max = cli.qmax;
  for (int j : analysed_rotors(d)) {
    d.eval_kernel.push_back(positive_kernel_test(at, j, o.kernel));
    d.eval_min_thrust.push_back(min_vertical_thrust(at, j, mt));
    d.eval_attainable.push_back(attainable_torque_set(at, rotor_bit(j)));
  }

  for (size_t k = 0; k < d.attainable.size(); ++k)
    if (d.attainable[k].radius && (!d.best_attainable || *d.attainable[k].radius > *d.attainable[*d.best_attainable].radius))
      d.best_attainable = k;

  const bool tolerant_somewhere = std::any_of(d.sweep.samples.begin(), d.sweep.samples.end(),
                                              [](const TiltSample& s) { return s.all_fault_tolerant; });
  if (d.sweep.closed_form_singular_angle) {
    d.theta_singular = d.sweep.closed_form_singular_angle;
    d.theta_singular_source = "closed form tan(theta_s) = k_t / (sqrt(3) l k_f) (symmetric hexagon, Lemma 1)";
  } else {
    for (double t : d.sweep.singular_angles)
      if (std::abs(t - kPi / 2) > 1e-6) {
        d.theta_singular = t;
        d.theta_singular_source = "numerical: positive kernel lost (sweep refinement)";
        break;
      }
    if (!d.theta_singular && !tolerant_somewhere)
      d.theta_singular_source = "not fault tolerant to a single failure at any swept angle (positive-kernel test)";
    else if (!d.theta_singular)
      d.theta_singular_source = "no singular angle other than 90 deg found in the swept range and no closed form "
                                "for this airframe";
  }
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

/// Why a worst-case v_min / f is missing ("finite" when present, "not_computed" for f off).
std::string v_min_status(const TiltSample& s) { return to_string(s.worst_min_thrust_status); }
std::string f_status(const TiltSample& s) {
  return s.worst_f_status ? to_string(*s.worst_f_status) : "not_computed";
}

std::string csv(const Design& d) {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "# design-tilt-angle curves: airframe " << d.airframe.name << ", q_max " << d.cli.qmax << " N m, failed "
    << (d.failed ? std::to_string(*d.failed + 1) : std::string("all")) << ", f variant "
    << to_string(d.cli.torque_plus_thrust ? WorstCaseVariant::kTorqueAndThrust : WorstCaseVariant::kTorqueOnly)
    << "; empty field = undefined (see the *_status column)\n";
  s << "theta_deg,tilt_from_vertical_deg,v_min_N,v_min_status,v_min_nominal_N,f_cmd,f_status,thrust_loss,"
       "kernel_margin,all_fault_tolerant,attainable_radius_Nm,attainable_status,hover_max_command_cmd\n";
  auto field = [&](const std::optional<double>& v) {
    if (v && std::isfinite(*v)) s << *v;
  };
  for (size_t k = 0; k < d.sweep.samples.size(); ++k) {
    const TiltSample& t = d.sweep.samples[k];
    const AttainableTiltSample& a = d.attainable[k];
    s << deg(t.theta) << ',' << 90.0 - deg(t.theta) << ',';
    field(t.worst_min_thrust);
    s << ',' << v_min_status(t) << ',';
    field(t.nominal_min_thrust);
    s << ',';
    field(t.worst_f);
    s << ',' << f_status(t) << ',' << t.thrust_loss << ',';
    field(t.min_kernel_margin);
    s << ',' << (t.all_fault_tolerant ? 1 : 0) << ',';
    field(a.radius);
    s << ',' << to_string(a.status) << ',';
    field(t.worst_hover_max_command);
    s << '\n';
  }
  return s.str();
}

json to_json(const Design& d) {
  const TiltSweepReport& r = d.sweep;
  json j;
  j["airframe"] = {{"name", d.airframe.name},
                   {"file", d.cli.airframe},
                   {"num_rotors", d.airframe.num_rotors()},
                   {"mass_kg", d.airframe.body.mass},
                   {"weight_N", d.airframe.weight()}};
  j["qmax"] = d.cli.qmax;
  j["f_variant"] = to_string(d.cli.torque_plus_thrust ? WorstCaseVariant::kTorqueAndThrust : WorstCaseVariant::kTorqueOnly);
  j["sweep"] = {{"theta_min_deg", d.cli.theta_min_deg},
                {"theta_max_deg", d.cli.theta_max_deg},
                {"step_deg", d.cli.step_deg},
                {"num_angles", r.samples.size()},
                {"failed", d.failed ? json(*d.failed + 1) : json("all")},
                {"seconds", d.seconds}};
  j["status"] = to_string(r.status);
  j["message"] = r.message;

  const Recommendation& mt = r.min_failure_thrust;
  j["theta_min_thrust_deg"] = mt.found ? json(deg(mt.theta)) : json(nullptr);
  j["tilt_from_vertical_at_min_thrust_deg"] = mt.found ? json(90.0 - deg(mt.theta)) : json(nullptr);
  j["v_min_at_theta_min_thrust"] = mt.found ? jnum(mt.value) : json(nullptr);
  j["thrust_loss_at_theta_min_thrust"] = mt.found ? json(thrust_loss(mt.theta)) : json(nullptr);
  j["min_thrust_branch"] = mt.branch ? json(mt.branch->label) : json(nullptr);
  j["min_thrust_note"] = mt.note;

  const Recommendation& mf = r.min_worst_case_torque;
  j["theta_min_f_deg"] = mf.found ? json(deg(mf.theta)) : json(nullptr);
  j["f_min"] = mf.found ? jnum(mf.value) : json(nullptr);
  j["min_f_note"] = mf.note;

  j["theta_singular_deg"] = d.theta_singular ? json(deg(*d.theta_singular)) : json(nullptr);
  j["theta_singular_mirror_deg"] = d.theta_singular ? json(180.0 - deg(*d.theta_singular)) : json(nullptr);
  j["theta_singular_source"] = d.theta_singular_source;
  if (d.theta_singular)
    j["theta_singular_in_sweep"] =
        (*d.theta_singular >= rad(d.cli.theta_min_deg) && *d.theta_singular <= rad(d.cli.theta_max_deg)) ||
        (kPi - *d.theta_singular >= rad(d.cli.theta_min_deg) && kPi - *d.theta_singular <= rad(d.cli.theta_max_deg));
  json sing = json::array();
  for (double t : r.singular_angles) sing.push_back(deg(t));
  j["singular_angles_in_sweep_deg"] = sing;
  json branches = json::array();
  for (const Branch& b : r.branches)
    branches.push_back({{"lower_deg", deg(b.lower)}, {"upper_deg", deg(b.upper)},
                        {"adjacent_to_vertical", b.adjacent_to_vertical}, {"label", b.label}});
  j["branches"] = branches;

  const Recommendation& ds = r.design;
  j["theta_design_deg"] = ds.found ? json(deg(ds.theta)) : json(nullptr);
  j["tilt_from_vertical_at_design_deg"] = ds.found ? json(90.0 - deg(ds.theta)) : json(nullptr);
  j["v_min_at_design"] = ds.found ? jnum(ds.value) : json(nullptr);
  j["thrust_loss_at_design"] = ds.found ? json(thrust_loss(ds.theta)) : json(nullptr);
  j["design_within_command_max"] = r.design_within_command_max ? json(*r.design_within_command_max) : json(nullptr);
  j["design_max_command"] = jnum(r.design_max_command);
  j["design_note"] = ds.note;
  if (!ds.found) j["theta_design_reason"] = r.message;

  // Best torque ball over the sweep with ANY allocation in the command box (not only the
  // pseudo-inverse): radius >= q_max means every ||q|| <= q_max is attainable at hover m g there.
  {
    const std::optional<size_t>& kb = d.best_attainable;
    j["theta_max_attainable_radius_deg"] = kb ? json(deg(d.attainable[*kb].theta)) : json(nullptr);
    j["max_attainable_radius"] = kb ? json(*d.attainable[*kb].radius) : json(nullptr);
    j["qmax_ball_attainable_somewhere"] = kb ? json(*d.attainable[*kb].radius >= d.cli.qmax) : json(false);
    if (!kb) j["max_attainable_radius_reason"] = "no swept angle has a full-dimensional torque set at m g";
  }
  j["fault_tolerant_vertical"] = d.fault_tolerant_vertical;
  j["per_rotor_theta_deg"] = deg(d.eval_theta);
  j["per_rotor_theta_is"] = d.eval_theta_label;
  json per = json::array();
  const std::vector<int> rotors = analysed_rotors(d);
  for (size_t k = 0; k < rotors.size(); ++k) {
    const PositiveKernelReport& pk = d.eval_kernel[k];
    const MinThrustReport& mr = d.eval_min_thrust[k];
    const AttainableSetReport& ar = d.eval_attainable[k];
    const PositiveKernelReport& pv = d.vertical_kernel[k];
    json e = {{"rotor", rotors[k] + 1},
              {"fault_tolerant", pk.fault_tolerant()},
              {"kernel_status", to_string(pk.status)},
              {"kernel_margin", jnum(pk.margin)},
              {"condition_number", jnum(pk.condition_number)},
              {"min_thrust", jnum(mr.min_thrust)},
              {"min_thrust_status", to_string(mr.status)},
              {"attainable_radius", ar.status == AttainableStatus::kDegenerate ||
                                            ar.status == AttainableStatus::kThrustNotAttainable
                                        ? json(nullptr)
                                        : json(ar.radius)},
              {"attainable_status", to_string(ar.status)},
              {"attainable_weakest_direction",
               {ar.closest_facet_normal.x(), ar.closest_facet_normal.y(), ar.closest_facet_normal.z()}},
              {"fault_tolerant_vertical", pv.fault_tolerant()},
              {"kernel_margin_vertical", jnum(pv.margin)},
              {"kernel_status_vertical", to_string(pv.status)}};
    per.push_back(e);
  }
  j["per_rotor"] = per;

  json c;
  json th = json::array(), tv = json::array(), v = json::array(), vs = json::array(), vn = json::array(),
       f = json::array(), fsx = json::array(), tl = json::array(), km = json::array(), ar = json::array(),
       as = json::array(), hm = json::array();
  for (size_t k = 0; k < r.samples.size(); ++k) {
    const TiltSample& s = r.samples[k];
    const AttainableTiltSample& a = d.attainable[k];
    th.push_back(deg(s.theta));
    tv.push_back(90.0 - deg(s.theta));
    v.push_back(jnum(s.worst_min_thrust));
    vs.push_back(v_min_status(s));
    vn.push_back(jnum(s.nominal_min_thrust));
    f.push_back(jnum(s.worst_f));
    fsx.push_back(f_status(s));
    tl.push_back(s.thrust_loss);
    km.push_back(jnum(s.min_kernel_margin));
    ar.push_back(jnum(a.radius));
    as.push_back(to_string(a.status));
    hm.push_back(jnum(s.worst_hover_max_command));
  }
  c["theta_deg"] = th;
  c["tilt_from_vertical_deg"] = tv;
  c["v_min"] = v;
  c["v_min_status"] = vs;
  c["v_min_nominal"] = vn;
  c["f"] = f;
  c["f_status"] = fsx;
  c["thrust_loss"] = tl;
  c["kernel_margin"] = km;
  c["attainable_radius"] = ar;
  c["attainable_status"] = as;
  c["hover_max_command"] = hm;
  j["curves"] = c;
  j["curves_note"] =
      "v_min, f, kernel_margin, attainable_radius: worst case over the analysed failures (max v_min, max f, min "
      "margin, min radius); null where undefined (unbounded or rank deficient: see *_status)";
  j["units"] = {{"theta", "deg (90 = vertical rotor)"},
                {"thrust", "N"},
                {"v_min", "N (total vertical thrust)"},
                {"f", "command units (" + std::string("e.g. % PWM") + ")"},
                {"torque", "N m"},
                {"qmax", "N m"},
                {"attainable_radius", "N m"},
                {"thrust_loss", "fraction (1 - sin theta)"},
                {"kernel_margin", "dimensionless (LP t*, <= 1/m)"}};
  return j;
}

void print_table(const Design& d, std::ostream& os) {
  const TiltSweepReport& r = d.sweep;
  os << "design-tilt-angle: " << d.airframe.name << " (" << d.airframe.num_rotors() << " rotors, m g = "
     << num(d.airframe.weight()) << " N), q_max = " << d.cli.qmax << " N m, failed rotor "
     << (d.failed ? std::to_string(*d.failed + 1) : std::string("any")) << "\n";
  os << "theta = 90 deg is the vertical rotor; tilt from vertical = 90 - theta. Worst case over failures.\n\n";
  os << std::setw(8) << "theta" << std::setw(8) << "tilt" << std::setw(13) << "v_min[N]" << std::setw(13)
     << "v_nom[N]" << std::setw(13) << "f[cmd]" << std::setw(9) << "loss%" << std::setw(11) << "margin"
     << std::setw(13) << "radius[Nm]" << "\n";
  const size_t every = std::max<size_t>(1, r.samples.size() / 40);
  auto cell = [&](const std::optional<double>& v, const char* none) {
    std::ostringstream s;
    if (v) s << std::setprecision(5) << *v;
    else s << none;
    return s.str();
  };
  for (size_t k = 0; k < r.samples.size(); ++k) {
    if (k % every != 0 && k + 1 != r.samples.size()) continue;
    const TiltSample& s = r.samples[k];
    os << std::fixed << std::setprecision(2) << std::setw(8) << deg(s.theta) << std::setw(8) << 90 - deg(s.theta)
       << std::defaultfloat << std::setw(13) << cell(s.worst_min_thrust, "unbounded") << std::setw(13)
       << cell(s.nominal_min_thrust, "unbounded") << std::setw(13) << cell(s.worst_f, "unbounded") << std::setw(9)
       << std::setprecision(3) << 100 * s.thrust_loss << std::setw(11) << cell(s.min_kernel_margin, "none")
       << std::setw(13) << cell(d.attainable[k].radius, "none") << "\n";
  }
  if (every > 1) os << "(one angle in " << every << " shown; all of them in --out curves.csv / --json)\n";
  os << "\nRecommendations\n";
  const Recommendation& mt = r.min_failure_thrust;
  if (mt.found)
    os << "  min failure-case thrust: theta = " << num(deg(mt.theta), 5) << " deg (tilt " << num(90 - deg(mt.theta), 4)
       << " deg), v_min = " << num(*mt.value, 5) << " N, thrust loss " << num(100 * thrust_loss(mt.theta), 3)
       << " %\n    branch " << mt.branch->label << "\n";
  else
    os << "  min failure-case thrust: none (" << mt.note << ")\n";
  const Recommendation& mf = r.min_worst_case_torque;
  if (mf.found)
    os << "  min worst-case effort f: theta = " << num(deg(mf.theta), 5) << " deg, f = " << num(*mf.value, 5)
       << " command units\n";
  else
    os << "  min worst-case effort f: none (" << mf.note << ")\n";
  if (d.theta_singular)
    os << "  singular angle: " << num(deg(*d.theta_singular), 5) << " deg and its mirror "
       << num(180 - deg(*d.theta_singular), 5) << " deg (" << d.theta_singular_source << ")\n";
  else
    os << "  singular angle: none (" << d.theta_singular_source << ")\n";
  os << "  vertical rotors (90 deg): " << (d.fault_tolerant_vertical ? "fault tolerant" : "NOT fault tolerant")
     << " to a single failure (positive-kernel test)\n";
  const Recommendation& ds = r.design;
  if (ds.found) {
    os << "  DESIGN ANGLE: theta = " << num(deg(ds.theta), 6) << " deg (tilt " << num(90 - deg(ds.theta), 5)
       << " deg), failure-case v_min = " << num(*ds.value, 5) << " N <= m g, thrust loss "
       << num(100 * thrust_loss(ds.theta), 3) << " %\n";
    if (r.design_within_command_max)
      os << "    hover commands " << (*r.design_within_command_max ? "stay within" : "EXCEED")
         << " command_max (worst " << num(r.design_max_command.value_or(0), 5) << ")\n";
  } else {
    os << "  DESIGN ANGLE: none. " << r.message << "\n";
  }
  {
    const std::optional<size_t>& kb = d.best_attainable;
    if (kb)
      os << "  largest torque ball at hover (any allocation in the command box): radius "
         << num(*d.attainable[*kb].radius, 5) << " N m at theta = " << num(deg(d.attainable[*kb].theta), 5) << " deg ("
         << (*d.attainable[*kb].radius >= d.cli.qmax ? ">=" : "<") << " q_max)\n";
    else
      os << "  largest torque ball at hover: none (no full-dimensional torque set at m g in the sweep)\n";
  }
  os << "  per-rotor figures at theta = " << num(deg(d.eval_theta), 6) << " deg (" << d.eval_theta_label << "):\n";
  const std::vector<int> rotors = analysed_rotors(d);
  for (size_t k = 0; k < rotors.size(); ++k)
    os << "    rotor " << rotors[k] + 1 << " failed: " << to_string(d.eval_kernel[k].status) << ", margin "
       << cell(d.eval_kernel[k].margin, "none") << ", v_min " << cell(d.eval_min_thrust[k].min_thrust, "unbounded")
       << " N, torque-ball radius "
       << (d.eval_attainable[k].status == AttainableStatus::kDegenerate ||
                   d.eval_attainable[k].status == AttainableStatus::kThrustNotAttainable
               ? std::string("none")
               : num(d.eval_attainable[k].radius, 5) + " N m")
       << " ("
       << to_string(d.eval_attainable[k].status) << ")\n";
  os << "  " << num(d.seconds, 3) << " s\n";
}

bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

/// Renders the three figures with gnuplot from curves.csv; SVGs via temporary names + rename.
void plot(const Design& d, const fs::path& dir) {
  if (!have_gnuplot()) {
    std::cerr << "design-tilt-angle: --plot: gnuplot not found on PATH; wrote curves.csv only\n";
    return;
  }
  struct Fig {
    const char* file;
    const char* title;
    const char* ylabel;
    std::string plots;
    bool logy;
  };
  const std::string csvp = (dir / "curves.csv").string();
  const std::string q = "'" + csvp + "'";
  const std::string mg = num(d.airframe.weight(), 8);
  // Enhanced-text titles: an underscore in the airframe name would start a subscript ("\\_" in a
  // double-quoted gnuplot string is a literal underscore).
  std::string name;
  for (char ch : d.airframe.name) name += ch == '_' ? std::string("\\\\_") : std::string(1, ch);
  const std::vector<Fig> figs{
      {"f_theta.svg", "Worst-case allocation effort f(theta) after one failure (cf. Fig. 4)",
       "f [command units]", q + " using 1:(strcol(7) eq 'finite' ? column(6) : NaN) with lines lw 2 title 'f (worst failure)'", true},
      {"min_thrust.svg", "Minimum thrust for worst-case torques (Lemma 3/4, cf. Fig. 5)", "v_{min} [N]",
       q + " using 1:(strcol(4) eq 'finite' ? column(3) : NaN) with lines lw 2 title 'v_{min}, worst failure', " + q +
           " using 1:5 with lines dt 2 title 'v_{min}, nominal', " + mg + " with lines lc rgb 'black' title 'm g'",
       true},
      {"thrust_loss.svg", "Loss of vertical thrust 1 - sin(theta) (cf. Fig. 6)", "thrust loss [%]",
       q + " using 1:(100*$8) with lines lw 2 title 'thrust loss'", false},
      {"attainable_radius.svg", "Torque ball attainable at hover m g after one failure", "radius [N m]",
       q + " using 1:(strcol(12) eq 'degenerate' || strcol(12) eq 'thrust_not_attainable' ? NaN : column(11)) with "
           "lines lw 2 title 'attainable radius (worst failure)'",
       false},
  };
  for (const Fig& f : figs) {
    const std::string tmp = "." + std::string(f.file) + ".tmp." + std::to_string(::getpid());
    const fs::path tmp_path = dir / tmp;
    std::ostringstream g;
    g << "set terminal svg size 800,500 dynamic enhanced font 'sans,12'\n"
      << "set output '" << tmp_path.string() << "'\n"
      << "set datafile separator ','\nset datafile missing ''\n"
      << "set title \"" << f.title << " - " << name << ", q_{max} = " << d.cli.qmax << " N m\"\n"
      << "set xlabel 'theta [deg] (90 = vertical rotor)'\nset ylabel '" << f.ylabel << "'\n"
      << "set grid\nset key top right\n"
      << (f.logy ? "set logscale y\n" : "") << "plot " << f.plots << "\n"
      << "unset output\n";
    const fs::path script = dir / ("." + std::string(f.file) + ".gp." + std::to_string(::getpid()));
    {
      std::ofstream s(script);
      s << g.str();
    }
    const std::string cmd = "gnuplot '" + script.string() + "' 2>/dev/null";
    const int rc = std::system(cmd.c_str());
    std::error_code ec;
    fs::remove(script, ec);
    if (rc != 0 || !fs::exists(tmp_path)) {
      fs::remove(tmp_path, ec);
      std::cerr << "design-tilt-angle: --plot: gnuplot failed for " << f.file << " (exit " << rc << ")\n";
      continue;
    }
    fs::rename(tmp_path, dir / f.file, ec);
    if (ec) throw std::runtime_error((dir / f.file).string() + ": rename failed: " + ec.message());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Choose the uniform rotor tilt for single-rotor-failure tolerance (Giribet et al.): sweeps theta, reports\n"
      "min thrust (Lemma 3/4), worst-case effort f, positive-kernel margin, thrust loss and the attainable torque\n"
      "ball, and recommends angles. theta = 90 deg is the vertical rotor."};
  CliOptions o;
  app.add_option("--airframe", o.airframe, "Airframe TOML file (e.g. data/airframes/hexacopter_paper.toml)")->required();
  app.add_option("--qmax", o.qmax, "Torque bound q_max to allocate after a failure [N m]")->capture_default_str();
  app.add_option("--failed", o.failed, "Failed rotor: 'all' or a 1-based rotor number as in the paper")
      ->capture_default_str();
  app.add_option("--theta-min", o.theta_min_deg, "Smallest tilt theta [deg]")->capture_default_str();
  app.add_option("--theta-max", o.theta_max_deg, "Largest tilt theta [deg]")->capture_default_str();
  app.add_option("--step", o.step_deg, "Grid step of theta [deg]")->capture_default_str();
  app.add_flag("--torque-plus-thrust", o.torque_plus_thrust,
               "f(theta) with the vertical thrust fixed to m g as well (extension; default: torque only, Fig. 4)");
  app.add_option("--out", o.out, "Directory for curves.csv (and SVG plots with --plot); created if missing");
  app.add_flag("--plot", o.plot, "Write SVG plots with gnuplot into --out");
  app.add_flag("--json", o.json, "Print one JSON object on stdout instead of the table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "design-tilt-angle: " << e.what() << "\n(run with --help for usage)\n";
    return 2;
  }

  try {
    validate(o);
    Airframe airframe;
    try {
      airframe = load_airframe(o.airframe);
    } catch (const AirframeError& e) {
      throw ConfigError(std::string("--airframe: ") + e.what());
    }
    const std::optional<int> failed = parse_failed(o.failed, airframe.num_rotors());
    fs::path outdir;
    if (!o.out.empty()) {
      outdir = o.out;
      std::error_code ec;
      fs::create_directories(outdir, ec);
      if (ec || !fs::is_directory(outdir))
        throw ConfigError("--out: cannot create directory " + o.out + (ec ? ": " + ec.message() : std::string()));
    }

    const Design d = run(o, airframe, failed);

    if (!o.out.empty()) {
      write_atomic(outdir, "curves.csv", csv(d));
      std::cerr << "design-tilt-angle: wrote " << (outdir / "curves.csv").string() << "\n";
      if (o.plot) plot(d, outdir);
    }
    if (o.json) std::cout << to_json(d).dump(2) << "\n";
    else print_table(d, std::cout);
    return 0;
  } catch (const ConfigError& e) {
    std::cerr << "design-tilt-angle: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "design-tilt-angle: invalid input: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "design-tilt-angle: error: " << e.what() << "\n";
    return 1;
  }
}
