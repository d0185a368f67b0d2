// Formatting of the tilt-design study; moved here from apps/design-tilt-angle.cpp unchanged in
// content (the "seconds" timing field left the JSON: wall-clock time is printed on stderr).
#include "ftmr/io/tilt_design_io.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "ftmr/core/constants.hpp"
#include "ftmr/io/escape.hpp"
#include "ftmr/io/output.hpp"

namespace ftmr::io {

using nlohmann::json;
using namespace ftmr::analysis;
namespace fs = std::filesystem;

namespace {

constexpr auto deg = rad_to_deg;
constexpr auto rad = deg_to_rad;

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

/// Why a worst-case v_min / f is missing ("finite" when present, "not_computed" for f off).
std::string v_min_status(const TiltSample& s) { return to_string(s.worst_min_thrust_status); }
std::string f_status(const TiltSample& s) {
  return s.worst_f_status ? to_string(*s.worst_f_status) : "not_computed";
}

std::string csv(const TiltDesignReport& d, const Airframe& airframe) {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "# design-tilt-angle curves: airframe " << single_line(airframe.name) << ", q_max " << d.sweep_options.q_max << " N m, failed "
    << (d.sweep_options.failed_rotor ? std::to_string(*d.sweep_options.failed_rotor + 1) : std::string("all")) << ", f variant "
    << to_string(d.sweep_options.worst_case.variant)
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

json to_json(const TiltDesignReport& d, const Airframe& airframe, const TiltDesignRequest& req) {
  const TiltSweepReport& r = d.sweep;
  json j;
  j["airframe"] = {{"name", airframe.name},
                   {"file", req.airframe_file},
                   {"num_rotors", airframe.num_rotors()},
                   {"mass_kg", airframe.body.mass},
                   {"weight_N", airframe.weight()}};
  j["qmax"] = d.sweep_options.q_max;
  j["f_variant"] = to_string(d.sweep_options.worst_case.variant);
  j["sweep"] = {{"theta_min_deg", req.theta_min_deg},
                {"theta_max_deg", req.theta_max_deg},
                {"step_deg", req.step_deg},
                {"num_angles", r.samples.size()},
                {"failed", d.sweep_options.failed_rotor ? json(*d.sweep_options.failed_rotor + 1) : json("all")}};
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
        (*d.theta_singular >= rad(req.theta_min_deg) && *d.theta_singular <= rad(req.theta_max_deg)) ||
        (kPi - *d.theta_singular >= rad(req.theta_min_deg) && kPi - *d.theta_singular <= rad(req.theta_max_deg));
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
    j["qmax_ball_attainable_somewhere"] = kb ? json(*d.attainable[*kb].radius >= d.sweep_options.q_max) : json(false);
    if (!kb) j["max_attainable_radius_reason"] = "no swept angle has a full-dimensional torque set at m g";
  }
  j["fault_tolerant_vertical"] = d.fault_tolerant_vertical;
  j["per_rotor_theta_deg"] = deg(d.eval_theta);
  j["per_rotor_theta_is"] = d.eval_theta_label;
  json per = json::array();
  const std::vector<int> rotors = d.analysed_rotors;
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

void print_table(const TiltDesignReport& d, const Airframe& airframe, std::ostream& os) {
  const TiltSweepReport& r = d.sweep;
  os << "design-tilt-angle: " << single_line(airframe.name) << " (" << airframe.num_rotors() << " rotors, m g = "
     << num(airframe.weight()) << " N), q_max = " << d.sweep_options.q_max << " N m, failed rotor "
     << (d.sweep_options.failed_rotor ? std::to_string(*d.sweep_options.failed_rotor + 1) : std::string("any")) << "\n";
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
         << (*d.attainable[*kb].radius >= d.sweep_options.q_max ? ">=" : "<") << " q_max)\n";
    else
      os << "  largest torque ball at hover: none (no full-dimensional torque set at m g in the sweep)\n";
  }
  os << "  per-rotor figures at theta = " << num(deg(d.eval_theta), 6) << " deg (" << d.eval_theta_label << "):\n";
  const std::vector<int> rotors = d.analysed_rotors;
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
}


}  // namespace

std::string tilt_design_json(const TiltDesignReport& r, const Airframe& airframe, const TiltDesignRequest& req) {
  return to_json(r, airframe, req).dump(2) + "\n";
}

std::string tilt_design_csv(const TiltDesignReport& r, const Airframe& airframe) { return csv(r, airframe); }

std::string tilt_design_table(const TiltDesignReport& r, const Airframe& airframe) {
  std::ostringstream os;
  print_table(r, airframe, os);
  return os.str();
}

std::vector<NamedPlot> write_tilt_design_plots(const fs::path& dir, const TiltDesignReport& d, const Airframe& airframe) {
  struct Fig {
    const char* file;
    const char* title;
    const char* ylabel;
    std::string plots;
    bool logy;
  };
  const std::string data = gnuplot_datablock("curves", csv(d, airframe));
  const std::string q = "$curves";
  const std::string mg = num(airframe.weight(), 8);
  const std::vector<Fig> figs{
      {"f_theta.svg", "Worst-case allocation effort f(theta) after one failure (cf. Fig. 4)",
       "f [command units]", q + " skip 1 using 1:(strcol(7) eq 'finite' ? column(6) : NaN) with lines lw 2 title 'f (worst failure)'", true},
      {"min_thrust.svg", "Minimum thrust for worst-case torques (Lemma 3/4, cf. Fig. 5)", "v_{min} [N]",
       q + " skip 1 using 1:(strcol(4) eq 'finite' ? column(3) : NaN) with lines lw 2 title 'v_{min}, worst failure', " + q +
           " skip 1 using 1:5 with lines dt 2 title 'v_{min}, nominal', " + mg + " with lines lc rgb 'black' title 'm g'",
       true},
      {"thrust_loss.svg", "Loss of vertical thrust 1 - sin(theta) (cf. Fig. 6)", "thrust loss [%]",
       q + " skip 1 using 1:(100*$8) with lines lw 2 title 'thrust loss'", false},
      {"attainable_radius.svg", "Torque ball attainable at hover m g after one failure", "radius [N m]",
       q + " skip 1 using 1:(strcol(12) eq 'degenerate' || strcol(12) eq 'thrust_not_attainable' ? NaN : column(11)) with "
           "lines lw 2 title 'attainable radius (worst failure)'",
       false},
  };
  std::vector<NamedPlot> out;
  for (const Fig& f : figs) {
    std::ostringstream g;
    // The title carries the airframe name (untrusted text): single-quoted and noenhanced.
    g << data << "set datafile separator ','\nset datafile missing ''\n"
      << "set title " << gnuplot_quote(std::string(f.title) + " - " + airframe.name + ", q_max = " + num(d.sweep_options.q_max) + " N m")
      << " noenhanced\n"
      << "set xlabel 'theta [deg] (90 = vertical rotor)'\nset ylabel '" << f.ylabel << "'\n"
      << "set grid\nset key top right\n"
      << (f.logy ? "set logscale y\n" : "") << "plot " << f.plots << "\n";
    out.push_back({f.file, write_svg_plot(dir / f.file, g.str())});
  }
  return out;
}

}  // namespace ftmr::io

// ------------------------------------------------------------------------- a list of airframes

namespace ftmr::io {

namespace {
constexpr const char* kTiltFormat = "ftmr-tilt-shard";
constexpr int kTiltVersion = 2;  // 2: header and case digests (io/shard_io.hpp)
}  // namespace

std::string tilt_list_json(const std::vector<TiltListPiece>& pieces) {
  nlohmann::json j;
  j["tool"] = "design-tilt-angle";
  nlohmann::json list = nlohmann::json::array();
  for (const TiltListPiece& p : pieces) list.push_back(nlohmann::json::parse(p.json));
  j["airframes"] = list;
  return j.dump(2) + "\n";
}

std::string tilt_list_text(const std::vector<TiltListPiece>& pieces) {
  std::ostringstream os;
  for (const TiltListPiece& p : pieces) {
    os << "== airframe " << p.index << ": " << single_line(p.airframe_file) << " ==\n" << p.text;
    if (!p.text.empty() && p.text.back() != '\n') os << '\n';
  }
  return os.str();
}

std::string tilt_request_json(const TiltDesignRequest& req, const std::vector<std::string>& airframes, double qmax,
                              const std::string& failed, bool torque_plus_thrust) {
  nlohmann::json j;
  j["theta_min_deg"] = req.theta_min_deg;
  j["theta_max_deg"] = req.theta_max_deg;
  j["step_deg"] = req.step_deg;
  j["qmax_N_m"] = qmax;
  j["failed"] = failed;
  j["torque_plus_thrust"] = torque_plus_thrust;
  nlohmann::json a = nlohmann::json::array();
  for (const std::string& f : airframes) a.push_back({{"path", f}, {"digest", file_digest(f)}});
  j["airframes"] = a;
  return j.dump();
}

std::string tilt_shard_jsonl(const std::string& request_json, long total_cases, int shard_index, int shard_count,
                             const std::vector<TiltListPiece>& pieces) {
  nlohmann::json h;
  h["format"] = kTiltFormat;
  h["version"] = kTiltVersion;
  h["request"] = nlohmann::json::parse(request_json);
  h["total_cases"] = total_cases;
  h["shard"] = {{"index", shard_index}, {"count", shard_count}};
  h["cases"] = pieces.size();
  std::vector<std::string> lines;
  lines.reserve(pieces.size());
  for (const TiltListPiece& p : pieces)
    lines.push_back(
        nlohmann::json{{"case", p.index}, {"airframe", p.airframe_file}, {"json", p.json}, {"text", p.text}}.dump());
  return shard_jsonl(std::move(h), lines);
}

MergedTilt merge_tilt_shards(const std::vector<ShardFile>& shards) {
  if (shards.empty()) throw BadInput("DIR: expected at least one tilt shard file, got none");
  const ShardFile& first = shards.front();
  const std::string head = first.file.string() + ":1: ";
  if (first.format != kTiltFormat) throw BadInput(head + "format: expected \"" + std::string(kTiltFormat) + "\"");
  const nlohmann::json h = nlohmann::json::parse(first.header);
  if (!h.contains("version") || h["version"] != kTiltVersion)
    throw BadInput(head + "version: expected " + std::to_string(kTiltVersion));
  if (!h.contains("total_cases") || !h["total_cases"].is_number_integer() || h["total_cases"].get<long>() < 0)
    throw BadInput(head + "total_cases: expected an integer >= 0");
  if (!h.contains("request") || !h["request"].is_object()) throw BadInput(head + "request: expected an object");
  MergedTilt m;
  m.total_cases = h["total_cases"].get<long>();
  m.request_json = h["request"].dump();
  check_one_sweep(shards, m.total_cases);  // equal headers, every case exactly once
  for (const ShardFile& s : shards)
    for (size_t i = 0; i < s.case_lines.size(); ++i) {
      const nlohmann::json c = nlohmann::json::parse(s.case_lines[i]);
      const std::string where = s.file.string() + ":" + std::to_string(s.line_numbers[i]) + ": ";
      for (const char* k : {"airframe", "json", "text"})
        if (!c.contains(k) || !c[k].is_string()) throw BadInput(where + k + ": expected a string");
      TiltListPiece p;
      p.index = s.indices[i];
      p.airframe_file = c["airframe"].get<std::string>();
      p.json = c["json"].get<std::string>();
      p.text = c["text"].get<std::string>();
      if (!nlohmann::json::accept(p.json)) throw BadInput(where + "json: expected the JSON text of one airframe's result");
      m.pieces.push_back(std::move(p));
    }
  std::sort(m.pieces.begin(), m.pieces.end(),
            [](const TiltListPiece& a, const TiltListPiece& b) { return a.index < b.index; });
  return m;
}

}  // namespace ftmr::io
