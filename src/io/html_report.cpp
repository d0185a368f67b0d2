#include "ftmr/io/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "ftmr/io/errors.hpp"
#include "ftmr/io/escape.hpp"

namespace ftmr::io {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxInputBytes = 64ull << 20;

std::string esc(std::string_view s) { return xml_escape(s); }

json parse(const ReportFile& f) {
  try {
    return json::parse(f.text);
  } catch (const json::exception& e) {
    throw BadInput(f.path + ": not a JSON document the report can read (" + single_line(e.what()) + ")");
  }
}

/// A number with 4 significant digits (no exponent for ordinary magnitudes); "—" if absent/null.
std::string num(const json& j, int digits = 4) {
  if (!j.is_number()) return "&mdash;";
  const double v = j.get<double>();
  if (!std::isfinite(v)) return "&mdash;";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

const json& at(const json& j, std::initializer_list<const char*> path) {
  static const json kNull;
  const json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return kNull;
    p = &(*p)[k];
  }
  return *p;
}

std::string text(const json& j) {
  if (j.is_string()) return esc(j.get<std::string>());
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number()) return num(j);
  return "&mdash;";
}

std::string base64(std::string_view in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/// JSON text safe inside <script type="application/json">: every "<" becomes the JSON escape
/// \u003c. JSON has "<" only inside strings, where the escape denotes the same character, so the
/// text stays the same JSON; and without "<" nothing can close the element (</script>) or switch
/// the HTML tokenizer's script states (<!--, <script).
std::string script_safe(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

// ------------------------------------------------------------------ sections

void airframe_section(std::ostringstream& h, const json& rep) {
  h << "<h2 id=\"survival\">Which single rotor failures each vehicle survives</h2>\n"
       "<p class=\"note\">Verdict per failed rotor (ftmr-report, hover-after-failure analysis): "
       "<b>controllable</b> = full attitude control remains, <b>still</b> = hover at constant attitude, "
       "<b>spinning</b> = only a steady spin (the periodic equilibrium of Nam et al.), <b>none</b> = it falls. "
       "Margin: the smallest distance of a rotor thrust to its limits at the best equilibrium.</p>\n"
       "<table class=\"verdicts\"><tr><th>vehicle</th><th>rotors</th><th>nominal hover</th><th>single failures survived</th>"
       "<th>per failed rotor (verdict, margin N)</th></tr>\n";
  std::string rule;  // the survival rule of the first airframe that states one (docs/verdict-robustness.md §7)
  for (const json& a : at(rep, {"airframes"}).is_array() ? at(rep, {"airframes"}) : json::array()) {
    int survived = 0, boundary = 0, fragile = 0, n = 0;
    std::ostringstream per;
    for (const json& f : at(a, {"single_failures"}).is_array() ? at(a, {"single_failures"}) : json::array()) {
      ++n;
      const std::string v = at(f, {"verdict"}).is_string() ? at(f, {"verdict"}).get<std::string>() : "unknown";
      // The survival class of ftmr-report; an older report.json without it counts every verdict
      // but none as survived, as before.
      const json& cls_j = at(f, {"survival"});
      const std::string cls = cls_j.is_string() ? cls_j.get<std::string>()
                                                : (v == "controllable" || v == "still" || v == "spinning" ? "survived" : "lost");
      survived += cls == "survived";
      boundary += cls == "boundary";
      fragile += cls == "fragile";
      const json& margin = v == "spinning" ? at(f, {"spinning_hover_margin_N"}) : at(f, {"still_hover_margin_N"});
      per << "<span class=\"v-" << esc(v) << "\">R" << text(at(f, {"failed_rotor"})) << ": " << esc(v);
      if (v == "controllable" || v == "still" || v == "spinning") per << " " << num(margin);
      if (cls == "boundary" || cls == "fragile") per << " <b>" << esc(cls) << "</b>";
      // A spinning figure set by a search cap is the cap's, not the vehicle's: say so.
      const json& by = at(f, {"spinning_decided_by"});
      if (v == "spinning" && by.is_string() && by.get<std::string>() != "vehicle")
        per << " <b>at " << esc(by.get<std::string>() == "rate_cap" ? "the rate cap" : by.get<std::string>()) << "</b>";
      if (at(f, {"rotor_drag"}).is_boolean() && at(f, {"rotor_drag"}).get<bool>() && v == "spinning")
        per << " (rotor drag)";
      const json& fr = at(f, {"robustness", "fragile"});
      if (cls == "boundary" && fr.is_boolean() && fr.get<bool>()) per << " <b>fragile</b>";
      // A still / controllable verdict at the boundary or fragile may have a spinning fallback.
      const json& spin = at(f, {"spinning_hover_margin_N"});
      if ((cls == "boundary" || cls == "fragile") && v != "spinning" && spin.is_number())
        per << " (spinning " << num(spin) << ")";
      const json& wc = at(f, {"robustness", "worst_case_margin_N"});
      if (at(f, {"robustness", "analysed"}).is_boolean() && at(f, {"robustness", "analysed"}).get<bool>())
        per << " (worst case &ge; " << num(wc) << ")";
      per << "</span> ";
    }
    const json& sv = at(a, {"single_failure_survival"});
    if (rule.empty() && sv.is_object()) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "Survived: a verdict with margin above %s %% of the vehicle's largest rotor thrust limit that stays "
                    "guaranteed when every rotor position is off by up to &plusmn;%s mm per coordinate and every axis by "
                    "&plusmn;%s&deg;. ",
                    num(at(sv, {"threshold_fraction_of_max_rotor_thrust"}).is_number()
                            ? json(100.0 * at(sv, {"threshold_fraction_of_max_rotor_thrust"}).get<double>())
                            : json(nullptr)).c_str(),
                    num(at(sv, {"position_error_m"}).is_number() ? json(1e3 * at(sv, {"position_error_m"}).get<double>())
                                                                 : json(nullptr)).c_str(),
                    num(at(sv, {"axis_error_rad"}).is_number()
                            ? json(at(sv, {"axis_error_rad"}).get<double>() * 57.29577951308232)
                            : json(nullptr)).c_str());
      rule = std::string(buf) +
             "<b>boundary</b>: margin at or below that threshold; <b>fragile</b>: above it, but the verdict is not "
             "guaranteed inside that geometry-error box (certified worst-case still margin; controllable and still "
             "verdicts only, spinning verdicts are classed by their margin alone; docs/verdict-robustness.md).";
    }
    std::ostringstream head;
    if (sv.is_object())
      head << survived << " survived, " << boundary << " boundary, " << fragile << " fragile of " << n;
    else  // an older report.json: no survival classes
      head << survived << " of " << n;
    std::string thr;
    if (at(sv, {"threshold_N"}).is_number()) thr = "<br><span class=\"note\">threshold " + num(at(sv, {"threshold_N"})) + " N</span>";
    h << "<tr><td>" << text(at(a, {"name"})) << "</td><td>" << text(at(a, {"num_rotors"})) << "</td><td>"
      << text(at(a, {"nominal_hover", "status"})) << "</td><td class=\"big survival\">" << head.str() << thr
      << "</td><td>" << per.str() << "</td></tr>\n";
  }
  h << "</table>\n";
  if (!rule.empty()) h << "<p class=\"note\" id=\"survival-rule\">" << rule << "</p>\n";
}

/// Inline SVG line plot of one case's spinning margin vs body yaw damping
/// (spinning_hover.yaw_damping_sweep), with the zero line and min_yaw_damping marked. "" if the
/// sweep has fewer than two numeric points.
std::string yaw_damping_svg(const json& sp) {
  std::vector<std::pair<double, double>> pts;
  for (const json& q : at(sp, {"yaw_damping_sweep"}).is_array() ? at(sp, {"yaw_damping_sweep"}) : json::array())
    if (at(q, {"yaw_damping_N_m_s"}).is_number() && at(q, {"margin_N"}).is_number()) {
      const double k = at(q, {"yaw_damping_N_m_s"}).get<double>(), m = at(q, {"margin_N"}).get<double>();
      if (std::isfinite(k) && std::isfinite(m)) pts.emplace_back(k, m);
    }
  if (pts.size() < 2) return "";
  double x0 = pts.front().first, x1 = x0, y0 = 0, y1 = 0;
  for (const auto& [k, m] : pts) {
    x0 = std::min(x0, k);
    x1 = std::max(x1, k);
    y0 = std::min(y0, m);
    y1 = std::max(y1, m);
  }
  if (!(x1 > x0)) return "";
  if (!(y1 > y0)) y1 = y0 + 1;
  const double W = 340, H = 190, L = 55, R = 10, T = 10, B = 35;
  auto X = [&](double k) { return L + (W - L - R) * (k - x0) / (x1 - x0); };
  auto Y = [&](double m) { return T + (H - T - B) * (y1 - m) / (y1 - y0); };
  char buf[160];
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"yaw-damping\" width=\"" << W << "\" height=\"" << H
    << "\" role=\"img\"><rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"none\" stroke=\"#999\"/>";
  std::snprintf(buf, sizeof buf, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#b2182b\" stroke-dasharray=\"4 3\"/>",
                L, Y(0), W - R, Y(0));
  s << buf;
  const json& kmin = at(sp, {"min_yaw_damping_N_m_s"});
  if (kmin.is_number() && kmin.get<double>() > x0 && kmin.get<double>() <= x1) {
    std::snprintf(buf, sizeof buf, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#1b7837\"/>",
                  X(kmin.get<double>()), T, X(kmin.get<double>()), H - B);
    s << buf;
  }
  s << "<polyline fill=\"none\" stroke=\"#2166ac\" stroke-width=\"2\" points=\"";
  for (const auto& [k, m] : pts) {
    std::snprintf(buf, sizeof buf, "%.1f,%.1f ", X(k), Y(m));
    s << buf;
  }
  s << "\"/>";
  for (const auto& [k, m] : pts) {
    std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.5\" fill=\"%s\"/>", X(k), Y(m),
                  m >= 0 ? "#2166ac" : "#b2182b");
    s << buf;
  }
  auto label = [&](double x, double y, const char* anchor, const std::string& t) {
    std::snprintf(buf, sizeof buf, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" text-anchor=\"%s\">", x, y, anchor);
    s << buf << esc(t) << "</text>";
  };
  std::snprintf(buf, sizeof buf, "%.3g", y1);
  label(L - 4, T + 8, "end", buf);
  std::snprintf(buf, sizeof buf, "%.3g", y0);
  label(L - 4, H - B, "end", buf);
  if (Y(0) - Y(y1) > 10 && Y(y0) - Y(0) > 10) label(L - 4, Y(0) + 3, "end", "0");
  std::snprintf(buf, sizeof buf, "%.3g", x0);
  label(L, H - B + 12, "start", buf);
  std::snprintf(buf, sizeof buf, "%.3g", x1);
  label(W - R, H - B + 12, "end", buf);
  label(L + (W - L - R) / 2, H - 6, "middle", "body yaw damping k_r (N m s/rad)");
  std::snprintf(buf, sizeof buf, "<text x=\"12\" y=\"%.1f\" font-size=\"10\" text-anchor=\"middle\" transform=\"rotate(-90 12 %.1f)\">",
                T + (H - T - B) / 2, T + (H - T - B) / 2);
  s << buf << "margin (N)</text></svg>";
  return s.str();
}

void hover_section(std::ostringstream& h, const json& hv, const std::string& path) {
  h << "<h3>hover-after-failure: " << text(at(hv, {"airframe", "name"})) << " <span class=\"src\">("
    << esc(file_name(path)) << ")</span></h3>\n";
  const json& sets = at(hv, {"cases"});
  if (!sets.is_array()) {
    h << "<p class=\"note\">No cases list in this file.</p>\n";
    return;
  }
  std::map<std::string, int> count;
  for (const json& s : sets) count[at(s, {"verdict"}).is_string() ? at(s, {"verdict"}).get<std::string>() : "?"]++;
  h << "<p>" << sets.size() << " failure sets:";
  for (const auto& [v, c] : count) h << " <span class=\"v-" << esc(v) << "\">" << esc(v) << " " << c << "</span>";
  h << "</p>\n<table><tr><th>failed rotors</th><th>verdict</th><th>spinning margin set by</th><th>why</th></tr>\n";
  for (const json& s : sets) {
    std::string failed;
    for (const json& r : at(s, {"failed"}).is_array() ? at(s, {"failed"}) : json::array())
      failed += (failed.empty() ? "" : ", ") + text(r);
    const std::string v = at(s, {"verdict"}).is_string() ? at(s, {"verdict"}).get<std::string>() : "?";
    h << "<tr><td>" << failed << "</td><td class=\"v-" << esc(v) << "\">" << esc(v) << "</td><td>"
      << text(at(s, {"spinning_hover", "decided_by"})) << "</td><td class=\"note\">" << text(at(s, {"verdict_reason"}))
      << "</td></tr>\n";
  }
  h << "</table>\n";
  // Margin vs yaw damping, for the cases where the airframe has none (spinning_hover.yaw_damping_sweep).
  std::ostringstream plots;
  for (const json& s : sets) {
    const json& sp = at(s, {"spinning_hover"});
    const std::string svg = yaw_damping_svg(sp);
    if (svg.empty()) continue;
    std::string failed;
    for (const json& r : at(s, {"failed"}).is_array() ? at(s, {"failed"}) : json::array())
      failed += (failed.empty() ? "" : ", ") + text(r);
    const json& kmin = at(sp, {"min_yaw_damping_N_m_s"});
    plots << "<figure><figcaption>rotors " << failed << " lost: least k_r with a spinning hover "
          << (kmin.is_number() ? num(kmin) + " N m s/rad" : std::string("none in the range")) << "</figcaption>" << svg
          << "</figure>";
  }
  if (!plots.str().empty())
    h << "<h4>Spinning margin vs body yaw damping (the airframe has none)</h4>\n<p class=\"note\">The spinning search "
         "repeated with body yaw damping k_r (drag_yaw) set to each value, under the same caps; blue: margin (N), "
         "red dashed: 0 (below it no hover), green: the least k_r with a hover.</p>\n<div class=\"maps\">"
      << plots.str() << "</div>\n";
}

void tilt_section(std::ostringstream& h, const json& t) {
  h << "<h2 id=\"tilt\">Tilt-angle design (Giribet et al.)</h2>\n<table class=\"kv\">"
    << "<tr><th>vehicle</th><td>" << text(at(t, {"airframe", "name"})) << "</td></tr>"
    << "<tr><th>design tilt angle &theta; (deg)</th><td class=\"big\" id=\"theta-design\">" << num(at(t, {"theta_design_deg"}))
    << "</td></tr>"
    << "<tr><th>minimum failure-case thrust at &theta; (deg)</th><td>" << num(at(t, {"theta_min_thrust_deg"}))
    << "</td></tr>"
    << "<tr><th>thrust loss there</th><td>" << num(at(t, {"thrust_loss_at_theta_min_thrust"})) << "</td></tr>"
    << "<tr><th>worst-case torque f(&theta;) minimal at (deg)</th><td>" << num(at(t, {"theta_min_f_deg"}))
    << "</td></tr>"
    << "<tr><th>fault tolerant with vertical rotors</th><td>" << text(at(t, {"fault_tolerant_vertical"}))
    << "</td></tr></table>\n";
}

void phi_pe_section(std::ostringstream& h, const json& p) {
  const json& range = at(p, {"phi_pe_range_deg"});
  h << "<h2 id=\"phipe\">Optimal periodic equilibrium (Nam et al., one rotor lost)</h2>\n<table class=\"kv\">"
    << "<tr><th>vehicle</th><td>"
    << text(at(p, {"airframe"}).is_string() ? at(p, {"airframe"}) : at(p, {"airframe", "name"})) << "</td></tr>"
    << "<tr><th>failed rotor</th><td>" << text(at(p, {"failed_rotor"})) << "</td></tr>"
    << "<tr><th>optimal &phi;<sub>PE</sub> (deg)</th><td class=\"big\" id=\"phi-pe-opt\">" << num(at(p, {"phi_pe_opt_deg"}))
    << "</td></tr>"
    << "<tr><th>saturation margin there (N)</th><td class=\"big\">" << num(at(p, {"saturation_margin_N"}))
    << "</td></tr>"
    << "<tr><th>allowable &phi;<sub>PE</sub> range (deg)</th><td>"
    << (range.is_array() && range.size() == 2 ? num(range[0]) + " to " + num(range[1]) : std::string("&mdash;"))
    << "</td></tr>"
    << "<tr><th>PSMP amplitude (deg)</th><td>" << num(at(p, {"psmp_amplitude_opt_deg"})) << "</td></tr>"
    << "<tr><th>Ipopt and NLopt agree</th><td>" << text(at(p, {"solvers_agree"})) << "</td></tr></table>\n";
}

void scenario_section(std::ostringstream& h, const json& s, const std::string& path) {
  h << "<h3>Scenario " << text(at(s, {"scenario"})) << " <span class=\"src\">(" << esc(file_name(path))
    << ", status " << text(at(s, {"status"})) << ")</span></h3>\n";
  const json& cs = at(s, {"controllers"});
  if (!cs.is_object()) {
    h << "<p class=\"note\">No per-controller results in this file.</p>\n";
    return;
  }
  h << "<table class=\"scen\"><tr><th>controller</th><th>set-up</th><th>RMSE attitude (deg)</th>"
       "<th>paper Table 3 (deg)</th><th>max attitude error (deg)</th><th>arrival (s)</th>"
       "<th>final distance (m)</th><th>crash at (s)</th><th>saturated (s)</th></tr>\n";
  for (const auto& [law, c] : cs.items()) {
    for (const char* side : {"planner", "standalone"}) {
      const json& r = at(c, {side});
      if (!r.is_object()) continue;
      const json& rmse = at(r, {"rmse_attitude_deg"}).is_null() ? at(r, {"rmse_deg", "mean"}) : at(r, {"rmse_attitude_deg"});
      // The published Table 3 value paired with its own metric (paper_table3.rmse_deg; older
      // files: paper_table3_rmse_deg).
      const json& paper = at(r, {"paper_table3", "rmse_deg"}).is_number() ? at(r, {"paper_table3", "rmse_deg"})
                                                                           : at(r, {"paper_table3_rmse_deg"});
      h << "<tr><td>" << esc(law) << "</td><td>" << (std::string(side) == "planner" ? "FTC + planner" : "FTC alone")
        << "</td><td>" << num(rmse) << "</td><td>" << (paper.is_number() ? num(paper) : "&mdash;") << "</td><td>"
        << num(at(r, {"att_err_max_deg"})) << "</td><td>" << num(at(r, {"arrival_time_s"})) << "</td><td>"
        << num(at(r, {"final_distance_m"})) << "</td><td>" << num(at(r, {"crash_time_s"})) << "</td><td>"
        << num(at(r, {"sat_time_s"})) << "</td></tr>\n";
    }
  }
  h << "</table>\n";
}

/// Heat map of one controller's envelope cells: an SVG drawn here from the JSON records.
std::string envelope_svg(const std::vector<const json*>& cells) {
  std::set<double> phis, thetas;
  for (const json* c : cells) {
    phis.insert(at(*c, {"phi0_deg"}).get<double>());
    thetas.insert(at(*c, {"theta0_deg"}).get<double>());
  }
  const std::vector<double> px(phis.begin(), phis.end()), ty(thetas.begin(), thetas.end());
  const double cell = std::max(4.0, std::min(24.0, 360.0 / std::max<size_t>(px.size(), ty.size())));
  const double w = cell * px.size() + 70, hgt = cell * ty.size() + 50;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << hgt << "\">";
  for (const json* c : cells) {
    const double p = at(*c, {"phi0_deg"}).get<double>(), t = at(*c, {"theta0_deg"}).get<double>();
    const size_t i = static_cast<size_t>(std::lower_bound(px.begin(), px.end(), p) - px.begin());
    const size_t j = static_cast<size_t>(std::lower_bound(ty.begin(), ty.end(), t) - ty.begin());
    const bool cert = at(*c, {"certified"}).is_boolean() && at(*c, {"certified"}).get<bool>();
    const bool sim = at(*c, {"simulated_recovered"}).is_boolean() && at(*c, {"simulated_recovered"}).get<bool>();
    const char* fill = cert && sim ? "#1b7837" : sim ? "#f1c232" : cert ? "#c51b7d" : "#b2182b";
    s << "<rect x=\"" << 60 + cell * i << "\" y=\"" << 10 + cell * (ty.size() - 1 - j) << "\" width=\"" << cell
      << "\" height=\"" << cell << "\" fill=\"" << fill << "\"/>";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", px.front());
  s << "<text x=\"60\" y=\"" << hgt - 20 << "\" font-size=\"11\">" << buf << "</text>";
  std::snprintf(buf, sizeof buf, "%.3g", px.back());
  s << "<text x=\"" << w - 30 << "\" y=\"" << hgt - 20 << "\" font-size=\"11\">" << buf << "</text>";
  s << "<text x=\"" << w / 2 << "\" y=\"" << hgt - 5 << "\" font-size=\"11\">&#966;0 (deg)</text>";
  std::snprintf(buf, sizeof buf, "%.3g", ty.back());
  s << "<text x=\"5\" y=\"20\" font-size=\"11\">" << buf << "</text>";
  std::snprintf(buf, sizeof buf, "%.3g", ty.front());
  s << "<text x=\"5\" y=\"" << hgt - 40 << "\" font-size=\"11\">" << buf << "</text>";
  s << "<text x=\"5\" y=\"" << hgt / 2 << "\" font-size=\"11\">&#952;0</text></svg>";
  return s.str();
}

void envelope_section(std::ostringstream& h, const json& e, const std::string& path) {
  h << "<h3>Recovery envelope <span class=\"src\">(" << esc(file_name(path)) << ")</span></h3>\n";
  const json& cells = at(e, {"cells"});
  if (!cells.is_array() || cells.empty()) {
    h << "<p class=\"note\">No cells in this file.</p>\n";
    return;
  }
  // The set-up the sweep flew (settings.vehicle_values of verify-envelope, docs/envelope.md).
  const json& st = at(e, {"settings"});
  if (at(st, {"phi_pe_deg"}).is_array()) {
    h << "<p class=\"note\">Set-up: &#966;<sub>PE</sub>";
    char buf[64];
    for (const json& p : at(st, {"phi_pe_deg"}))
      if (p.is_number()) {
        std::snprintf(buf, sizeof buf, " %.2f&deg;", p.get<double>());
        h << buf;
      }
    const json& src = at(st, {"vehicle_values", "phi_pe_source"});
    if (src.is_string()) h << " (" << esc(src.get<std::string>()) << ")";
    for (const auto& [key, label] : {std::pair<const char*, const char*>{"thrust_allocation", "allocation"},
                                     {"gains", "SMC gains"}}) {
      const json& v = at(st, {key});
      if (v.is_string()) h << ", " << label << " " << esc(v.get<std::string>());
    }
    if (const json& b = at(st, {"bsc_filter_rad_s"}); b.is_number()) {
      std::snprintf(buf, sizeof buf, ", BSC filter %.1f rad/s", b.get<double>());
      h << buf;
    }
    h << ".</p>\n";
  }
  std::map<std::string, std::vector<const json*>> by_law;
  for (const json& c : cells)
    if (at(c, {"phi0_deg"}).is_number() && at(c, {"theta0_deg"}).is_number())
      by_law[at(c, {"controller"}).is_string() ? at(c, {"controller"}).get<std::string>() : "?"].push_back(&c);
  h << "<p class=\"legend\"><span style=\"background:#1b7837\">certified and recovered</span> "
       "<span style=\"background:#f1c232\">recovered in simulation only</span> "
       "<span style=\"background:#b2182b\">not recovered</span> "
       "<span style=\"background:#c51b7d\">certified but not recovered (a bug or a modelling gap)</span></p>\n"
       "<div class=\"maps\">";
  for (const auto& [law, list] : by_law) {
    int cert = 0, sim = 0, both = 0, cert_fail = 0;
    for (const json* c : list) {
      const bool ce = at(*c, {"certified"}).is_boolean() && at(*c, {"certified"}).get<bool>();
      const bool si = at(*c, {"simulated_recovered"}).is_boolean() && at(*c, {"simulated_recovered"}).get<bool>();
      cert += ce;
      sim += si;
      both += ce && si;
      cert_fail += ce && !si;
    }
    char share[64];
    if (sim > 0) std::snprintf(share, sizeof share, "%.1f %%", 100.0 * both / sim);
    else std::snprintf(share, sizeof share, "&mdash;");
    h << "<figure><figcaption><b>" << esc(law) << "</b>: " << list.size() << " cells, " << sim
      << " recovered in simulation, " << cert << " certified; the certificate covers <b>" << share
      << "</b> of the simulated-safe envelope; certified but not recovered: <b>" << cert_fail
      << "</b></figcaption><img alt=\"envelope " << esc(law) << "\" src=\"data:image/svg+xml;base64,"
      << base64(envelope_svg(list)) << "\"/></figure>";
  }
  h << "</div>\n";
}

const char* kStyle = R"(body{font-family:system-ui,sans-serif;margin:2em auto;max-width:75em;color:#222;line-height:1.4}
h1{margin-bottom:0}h2{border-bottom:2px solid #ccc;margin-top:2em}table{border-collapse:collapse;margin:.5em 0}
td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}th{background:#f3f3f3}
.big{font-size:1.3em;font-weight:bold}.note,.src{color:#666;font-size:.9em}
.v-controllable{color:#1b7837;font-weight:bold}.v-still{color:#1b7837}.v-spinning{color:#b8860b}.v-none{color:#b2182b;font-weight:bold}
.legend span{color:#fff;padding:.1em .4em;margin-right:.4em}.maps{display:flex;flex-wrap:wrap;gap:1.5em}
figure{margin:0}img{max-width:100%}.missing{color:#b2182b})";

}  // namespace

std::string render_html_report(const HtmlReportInputs& in) {
  // Parse everything first: a bad file stops the report before any of it is produced.
  const std::optional<json> rep = in.airframes ? std::optional<json>(parse(*in.airframes)) : std::nullopt;
  const std::optional<json> hover = in.hover ? std::optional<json>(parse(*in.hover)) : std::nullopt;
  const std::optional<json> tilt = in.tilt ? std::optional<json>(parse(*in.tilt)) : std::nullopt;
  const std::optional<json> phipe = in.phi_pe ? std::optional<json>(parse(*in.phi_pe)) : std::nullopt;
  std::vector<json> scen, env;
  for (const ReportFile& f : in.scenarios) scen.push_back(parse(f));
  for (const ReportFile& f : in.envelopes) env.push_back(parse(f));

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << esc(in.title)
    << "</title>\n<style>" << kStyle << "</style></head><body>\n<h1>" << esc(in.title) << "</h1>\n"
    << "<p class=\"note\">Units SI; angles in degrees. Every figure below is read from the JSON files embedded at "
       "the end of this page.</p>\n";
  auto missing = [&](const char* what) { h << "<p class=\"missing\">" << what << ": not in this folder.</p>\n"; };

  if (rep) airframe_section(h, *rep);
  else missing("Airframe survival table (report.json, ftmr-report)");
  if (tilt) tilt_section(h, *tilt);
  else missing("Tilt-angle design (tilt.json, design-tilt-angle --json)");
  if (phipe) phi_pe_section(h, *phipe);
  else missing("Optimal periodic equilibrium (phipe.json, optimise-phiPE --json)");
  h << "<h2 id=\"scenarios\">Scenarios (Nam et al. Section 5) beside the paper</h2>\n";
  if (scen.empty()) missing("Scenario results (scenario_*.json, simulate-scenario --json)");
  for (size_t i = 0; i < scen.size(); ++i) scenario_section(h, scen[i], in.scenarios[i].path);
  h << "<h2 id=\"envelopes\">Recovery envelopes: certified vs simulated</h2>\n";
  if (env.empty()) missing("Recovery envelopes (envelope*.json, verify-envelope --json)");
  for (size_t i = 0; i < env.size(); ++i) envelope_section(h, env[i], in.envelopes[i].path);

  h << "<h2 id=\"details\">Details</h2>\n";
  if (hover) hover_section(h, *hover, in.hover->path);
  for (const ReportFile& p : in.plots) {
    // An envelope drawn above from its JSON is not drawn a second time from its gnuplot SVG.
    if (!in.envelopes.empty() && fs::path(p.path).parent_path().filename() == "envelope") continue;
    h << "<figure><figcaption>" << esc(file_name(p.path)) << "</figcaption><img alt=\"" << esc(file_name(p.path))
      << "\" src=\"data:image/svg+xml;base64," << base64(p.text) << "\"/></figure>\n";
  }

  h << "<h2 id=\"data\">Embedded data</h2>\n<ul>\n";
  auto embed = [&](const ReportFile& f, const std::string& id) {
    h << "<li>" << esc(f.path) << " (" << f.text.size() << " bytes, <code>#" << esc(id) << "</code>)</li>\n";
  };
  std::vector<std::pair<const ReportFile*, std::string>> blocks;
  if (in.airframes) blocks.push_back({&*in.airframes, "data-report"});
  if (in.hover) blocks.push_back({&*in.hover, "data-hover"});
  if (in.tilt) blocks.push_back({&*in.tilt, "data-tilt"});
  if (in.phi_pe) blocks.push_back({&*in.phi_pe, "data-phipe"});
  for (size_t i = 0; i < in.scenarios.size(); ++i) blocks.push_back({&in.scenarios[i], "data-scenario-" + std::to_string(i)});
  for (size_t i = 0; i < in.envelopes.size(); ++i) blocks.push_back({&in.envelopes[i], "data-envelope-" + std::to_string(i)});
  for (const auto& [f, id] : blocks) embed(*f, id);
  h << "</ul>\n";
  h << "<p id=\"data-check\" class=\"note\">embedded JSON blocks: not checked (JavaScript off)</p>\n";
  for (const auto& [f, id] : blocks)
    h << "<script type=\"application/json\" id=\"" << id << "\">" << script_safe(f->text) << "</script>\n";
  // The only script: parses every embedded block in the browser and says how many parsed.
  h << "<script>(function(){var n=0,bad=0;document.querySelectorAll('script[type=\"application/json\"]')"
       ".forEach(function(s){try{JSON.parse(s.textContent);n++}catch(e){bad++}});"
       "document.getElementById('data-check').textContent='embedded JSON blocks parsed: '+n+', failed: '+bad;})();"
       "</script>\n</body></html>\n";
  return h.str();
}

HtmlReportInputs read_results_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw BadInput(dir + ": not a directory of results");
  auto read = [](const fs::path& p) -> std::optional<ReportFile> {
    std::error_code e;
    if (!fs::is_regular_file(p, e)) return std::nullopt;
    const auto size = fs::file_size(p, e);
    if (e) throw IoError(p.string() + ": cannot read its size: " + e.message());
    if (size > kMaxInputBytes) throw BadInput(p.string() + ": larger than 64 MiB; not a result file of ftmr");
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    if (!f && !f.eof()) throw IoError(p.string() + ": read error");
    return ReportFile{p.string(), s.str()};
  };
  auto sorted_matching = [&](const fs::path& d, const std::string& prefix, const std::string& ext) {
    std::vector<fs::path> v;
    std::error_code e;
    if (!fs::is_directory(d, e)) return v;
    for (const auto& x : fs::directory_iterator(d, e)) {
      const std::string n = x.path().filename().string();
      if (x.is_regular_file() && n.rfind(prefix, 0) == 0 && x.path().extension() == ext) v.push_back(x.path());
    }
    std::sort(v.begin(), v.end());
    return v;
  };
  const fs::path d(dir);
  HtmlReportInputs in;
  in.airframes = read(d / "report.json");
  in.hover = read(d / "hover.json");
  in.tilt = read(d / "tilt.json");
  in.phi_pe = read(d / "phipe.json");
  for (const fs::path& p : sorted_matching(d, "scenario_", ".json")) in.scenarios.push_back(*read(p));
  for (const fs::path& p : sorted_matching(d, "envelope", ".json")) in.envelopes.push_back(*read(p));
  for (const char* sub : {"tilt", "phipe", "envelope"})
    for (const fs::path& p : sorted_matching(d / sub, "", ".svg")) in.plots.push_back(*read(p));
  if (!in.airframes && !in.hover && !in.tilt && !in.phi_pe && in.scenarios.empty() && in.envelopes.empty())
    throw BadInput(dir + ": expected at least one result file (report.json, hover.json, tilt.json, phipe.json, "
                   "scenario_*.json or envelope*.json), got none: nothing to report (run scripts/run.sh, or point "
                   "--in at its output folder)");
  return in;
}

}  // namespace ftmr::io
