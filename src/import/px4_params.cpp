// PX4 parameter files (format and rules: include/ftmr/import/px4_params.hpp, docs/importers.md).
// Strategy: read every row into (name, value, line), keep the CA_ROTOR* ones (plus
// CA_SV_TL_COUNT), check names, duplicates and values, then assemble the rotors below
// CA_ROTOR_COUNT with PX4's defaults for what the file leaves out.
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>

#include "ftmr/core/format.hpp"
#include "ftmr/import/px4_params.hpp"

namespace ftmr::import {
namespace {

constexpr std::array<const char*, 9> kRotorKeys = {"PX", "PY", "PZ", "AX", "AY", "AZ", "CT", "KM", "TILT"};
// PX4 module.yaml defaults, in kRotorKeys order.
constexpr std::array<double, 9> kRotorDefaults = {0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 6.5, 0.05, 0.0};

struct Param {
  double value = 0;
  int line = 0;
};

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t end = s.find(sep, start);
    out.push_back(trim(std::string_view(s).substr(start, end == std::string::npos ? std::string::npos : end - start)));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(int line, const std::string& key, const std::string& condition) const {
    std::ostringstream s;
    s << file_;
    if (line > 0) s << ':' << line;
    s << ": " << key << ": " << condition;
    throw ImportError(s.str());
  }

  double number(const std::string& text, int line, const std::string& key) const {
    if (text.empty()) fail(line, key, "expected a number, got nothing");
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) fail(line, key, "expected a number, got \"" + text + "\"");
    if (!std::isfinite(v) || errno == ERANGE) fail(line, key, "expected a finite number, got \"" + text + "\"");
    return v;
  }

  long long integer(const std::string& text, int line, const std::string& key) const {
    const double v = number(text, line, key);
    if (v != std::floor(v) || std::abs(v) > 1e9) fail(line, key, "expected an integer, got \"" + text + "\"");
    return static_cast<long long>(v);
  }

  /// Records NAME = VALUE of `line` if it belongs to what the importer reads.
  void add(const std::string& name, const std::string& value, int line) {
    if (!is_ours(name)) return;
    if (name.rfind("CA_ROTOR", 0) == 0 && name != "CA_ROTOR_COUNT") check_rotor_name(name, line);
    const auto it = params_.find(name);
    if (it != params_.end())
      fail(line, name, "given twice (first on line " + std::to_string(it->second.line) + ")");
    params_[name] = Param{number(value, line, name), line};
  }

  /// The names this parser reads (everything else is ignored).
  static bool is_ours(const std::string& name) {
    return name.rfind("CA_ROTOR", 0) == 0 || name == "CA_SV_TL_COUNT" || name == "CA_R_REV";
  }

  /// A script line ". path" sourcing another airframe, or "set MIXER name" (hints only).
  void note_source(int line, const std::string& what) { hints_.push_back("line " + std::to_string(line) + ": " + what); }

  Px4Geometry finish(std::string format) const {
    Px4Geometry g;
    g.source = file_;
    g.format = std::move(format);
    const auto count_it = params_.find("CA_ROTOR_COUNT");
    if (count_it == params_.end()) {
      std::string hint;
      for (const std::string& h : hints_) hint += (hint.empty() ? "; the file " : ", ") + h;
      fail(0, "CA_ROTOR_COUNT", "required parameter is missing (the number of rotors PX4 allocates to)" + hint);
    }
    const Param& count_p = count_it->second;
    const double count_v = count_p.value;
    if (count_v != std::floor(count_v) || count_v < 1 || count_v > kPx4MaxRotors)
      fail(count_p.line, "CA_ROTOR_COUNT",
           "expected an integer 1.." + std::to_string(kPx4MaxRotors) + ", got " + format_number(count_v));
    const int n = static_cast<int>(count_v);
    std::optional<Param> tilt_count;
    if (const auto it = params_.find("CA_SV_TL_COUNT"); it != params_.end()) tilt_count = it->second;
    long long rev_mask = 0;
    if (const auto it = params_.find("CA_R_REV"); it != params_.end()) {
      const double v = it->second.value;
      if (v != std::floor(v) || v < 0 || v > 65535)
        fail(it->second.line, "CA_R_REV", "expected a bitmask 0..65535 (bit i: rotor i reversible), got " + format_number(v));
      rev_mask = static_cast<long long>(v);
    }
    g.reversible_mask = static_cast<int>(rev_mask);

    for (const auto& [name, p] : params_) {
      if (name == "CA_ROTOR_COUNT" || name == "CA_SV_TL_COUNT" || name == "CA_R_REV") continue;
      if (rotor_index(name) >= n) ++g.ignored_rotor_parameters;
    }
    for (int i = 0; i < n; ++i) {
      const std::string prefix = "CA_ROTOR" + std::to_string(i) + "_";
      std::array<double, 9> v = kRotorDefaults;
      std::array<int, 9> line{};
      bool any = false;
      for (size_t k = 0; k < kRotorKeys.size(); ++k) {
        const auto it = params_.find(prefix + kRotorKeys[k]);
        if (it != params_.end()) {
          v[k] = it->second.value;
          line[k] = it->second.line;
          any = true;
        } else if (k < 8) {
          g.defaulted.push_back(prefix + kRotorKeys[k] + " = " + format_number(kRotorDefaults[k]));
        }
      }
      if (!any)
        fail(count_p.line, prefix + "*",
             "no parameter of rotor " + std::to_string(i) + " although CA_ROTOR_COUNT = " + std::to_string(n) +
                 " (rotors 0.." + std::to_string(n - 1) + " must each be described: missing rotor)");
      Px4Rotor r;
      r.position_FRD = Vec3(v[0], v[1], v[2]);
      const Vec3 axis(v[3], v[4], v[5]);
      const double len = axis.norm();
      if (!(len > 1e-9)) {
        const int l = std::max({line[3], line[4], line[5]});
        fail(l, prefix + "AX/AY/AZ",
             "thrust axis must be non-zero, got (" + format_number(v[3]) + ", " + format_number(v[4]) + ", " +
                 format_number(v[5]) + ")");
      }
      r.axis_FRD = axis / len;
      r.thrust_coefficient = v[6];
      if (!(r.thrust_coefficient > 0))
        fail(line[6], prefix + "CT", "must be > 0 (a rotor with CT = 0 has no column in PX4's matrix), got " +
                                         format_number(r.thrust_coefficient));
      r.moment_ratio = v[7];
      const double tilt = v[8];
      if (tilt != std::floor(tilt) || tilt < 0)
        fail(line[8], prefix + "TILT", "expected 0 (no tilt) or a tilt servo number k >= 1, got " + format_number(tilt));
      if (tilt > 0) {
        // tilt stays a double: a huge integral value (1e101) does not fit an int (fuzz regression).
        if (!tilt_count || tilt_count->value < tilt)
          fail(line[8], prefix + "TILT",
               "refers to tilt servo " + format_number(tilt) + ", which the file does not define (CA_SV_TL_COUNT = " +
                   (tilt_count ? format_number(tilt_count->value) : std::string("not set")) + ")");
        fail(line[8], prefix + "TILT",
             "tilt servo " + format_number(tilt) +
                 ": tilting rotors are not supported (ftmr imports fixed rotor axes only; set TILT = 0 to import the "
                 "axis CA_ROTORi_AX/AY/AZ as fixed)");
      }
      r.reversible = ((rev_mask >> i) & 1) != 0;
      g.rotors.push_back(r);
    }
    return g;
  }

 private:
  /// The rotor index of a checked CA_ROTORi_XX name.
  static int rotor_index(const std::string& name) {
    return std::atoi(name.c_str() + 8);
  }

  void check_rotor_name(const std::string& name, int line) const {
    size_t pos = 8;  // after "CA_ROTOR"
    size_t digits = 0;
    while (pos + digits < name.size() && digits < 3 && name[pos + digits] >= '0' && name[pos + digits] <= '9') ++digits;
    const auto unknown = [&](const std::string& why) {
      fail(line, name,
           "unknown parameter in the CA_ROTOR namespace (" + why +
               "; known: CA_ROTOR_COUNT, CA_ROTORi_PX/PY/PZ/AX/AY/AZ/CT/KM/TILT with i = 0..11)");
    };
    if (digits == 0 || digits > 2 || pos + digits >= name.size() || name[pos + digits] != '_')
      unknown("not CA_ROTOR<index>_<key>");
    if (digits == 2 && name[pos] == '0') unknown("leading zero in the rotor index");
    const int index = std::atoi(name.substr(pos, digits).c_str());
    if (index >= kPx4MaxRotors) unknown("rotor index " + std::to_string(index) + " beyond PX4's 12 rotors");
    const std::string key = name.substr(pos + digits + 1);
    bool known = false;
    for (const char* k : kRotorKeys) known = known || key == k;
    if (!known) unknown("no key " + key);
  }

  std::string file_;
  std::map<std::string, Param> params_;
  std::vector<std::string> hints_;
};

enum class Format { kUnknown, kQgc, kMissionPlanner, kScript };

/// The commands of one shell line, split at ";", "&&" and "||" (no quoting rules: parameter
/// values have none of these characters).
std::vector<std::string> shell_commands(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (size_t k = 0; k < line.size(); ++k) {
    const bool two = k + 1 < line.size() && ((line[k] == '&' && line[k + 1] == '&') || (line[k] == '|' && line[k + 1] == '|'));
    if (line[k] == ';' || two) {
      out.push_back(cur);
      cur.clear();
      if (two) ++k;
    } else {
      cur += line[k];
    }
  }
  out.push_back(cur);
  return out;
}

/// A shell word without one pair of surrounding quotes.
std::string unquote(const std::string& w) {
  if (w.size() >= 2 && (w.front() == '"' || w.front() == '\'') && w.back() == w.front()) return w.substr(1, w.size() - 2);
  return w;
}

bool is_param_name(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

}  // namespace

Px4Geometry parse_px4_params(std::string_view text, std::string_view source_name) {
  Parser p{std::string(source_name)};
  Format format = Format::kUnknown;
  int line_no = 0;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = text.find('\n', start);
    const std::string raw(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    ++line_no;
    start = end == std::string_view::npos ? text.size() + 1 : end + 1;
    if (raw.find('\0') != std::string::npos) p.fail(line_no, "line", "contains a NUL byte (not a text file)");
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    if (format == Format::kUnknown) {
      const std::vector<std::string> w = words(line);
      if (line.find('\t') != std::string::npos && split(line, '\t').size() == 5) {
        format = Format::kQgc;
      } else if (!w.empty() && w[0] == "param") {
        format = Format::kScript;
      } else if (line.find(',') != std::string::npos && is_param_name(trim(line.substr(0, line.find(','))))) {
        format = Format::kMissionPlanner;
      } else {
        format = Format::kScript;  // a shell script: lines other than "param set..." are ignored
      }
    }
    switch (format) {
      case Format::kQgc: {
        const std::vector<std::string> f = split(line, '\t');
        if (f.size() != 5)
          p.fail(line_no, "row",
                 "expected 5 tab-separated fields (vehicle-id, component-id, name, value, type), got " +
                     std::to_string(f.size()));
        (void)p.integer(f[0], line_no, "vehicle-id");
        (void)p.integer(f[1], line_no, "component-id");
        if (!is_param_name(f[2])) p.fail(line_no, "name", "expected a parameter name, got \"" + f[2] + "\"");
        const long long type = p.integer(f[4], line_no, f[2] + " type");
        if (type < 1 || type > 10)
          p.fail(line_no, f[2] + " type", "expected a MAVLink parameter type 1..10 (6 = INT32, 9 = REAL32), got " + f[4]);
        p.add(f[2], f[3], line_no);
        break;
      }
      case Format::kMissionPlanner: {
        const std::vector<std::string> f = split(line, ',');
        if (f.size() != 2 || !is_param_name(f[0]))
          p.fail(line_no, "row", "expected NAME,VALUE (Mission Planner format), got \"" + line + "\"");
        p.add(f[0], f[1], line_no);
        break;
      }
      case Format::kScript: {
        // A shell line: drop a trailing comment, split at ";", "&&", "||", drop leading "if",
        // "then", "else", "elif", "do", "!" of each command, then read "param set[-default]".
        std::string code = line;
        for (size_t k = 0; k < code.size(); ++k)
          if (code[k] == '#' && (k == 0 || code[k - 1] == ' ' || code[k - 1] == '\t')) {
            code.resize(k);
            break;
          }
        for (const std::string& cmd : shell_commands(code)) {
          std::vector<std::string> w = words(cmd);
          size_t k = 0;
          while (k < w.size() && (w[k] == "if" || w[k] == "then" || w[k] == "else" || w[k] == "elif" || w[k] == "do" || w[k] == "!"))
            ++k;
          w.erase(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(k));
          if (w.size() >= 2 && w[0] == "." && w[1].find("airframes/") != std::string::npos)
            p.note_source(line_no, "sources " + w[1] + ": import that file, which may set the CA_* parameters");
          if (w.size() >= 3 && w[0] == "set" && w[1] == "MIXER")
            p.note_source(line_no, "sets MIXER " + w[2] + ": a mixer-file geometry of PX4 before control allocation "
                                   "(v1.13), which has no CA_* parameters: take the airframe from a newer PX4");
          if (w.size() < 2 || w[0] != "param" || (w[1] != "set-default" && w[1] != "set")) continue;
          const std::string verb = w[1];
          std::vector<std::string> args;
          for (size_t a = 2; a < w.size(); ++a)
            if (!(args.empty() && w[a].size() > 1 && w[a][0] == '-')) args.push_back(unquote(w[a]));  // options (-s)
          if (args.empty() || !Parser::is_ours(args[0])) continue;  // a parameter this importer does not read
          if (verb == "set" && args.size() == 3 && args[2] == "fail") args.pop_back();
          if (args.size() != 2 || !is_param_name(args[0]))
            p.fail(line_no, "param " + verb, "expected \"param " + verb + " [-s] NAME VALUE\", got \"" + line + "\"");
          if (args[1].find('$') != std::string::npos || args[1].find('`') != std::string::npos)
            p.fail(line_no, args[0], "value \"" + args[1] + "\" is a shell expression, which the importer does not evaluate: "
                                     "write the number");
          p.add(args[0], args[1], line_no);
        }
        break;
      }
      case Format::kUnknown: break;
    }
  }
  const char* name = format == Format::kQgc ? "qgc" : format == Format::kMissionPlanner ? "mission_planner" : "airframe_script";
  return p.finish(name);
}

Px4Geometry load_px4_params(const std::string& path) { return parse_px4_params(read_import_file(path), path); }

Px4GeometryScale px4_geometry_scale(const Px4Geometry& g) {
  Px4GeometryScale s;
  double r_min = INFINITY, c_max = 0;
  for (const Px4Rotor& r : g.rotors) {
    const double h = std::hypot(r.position_FRD.x(), r.position_FRD.y());
    s.arm_length_m = std::max(s.arm_length_m, h);
    r_min = std::min(r_min, h);
    c_max = std::max({c_max, std::abs(r.position_FRD.x()), std::abs(r.position_FRD.y())});
  }
  if (g.rotors.empty() || !(s.arm_length_m >= 0.95)) return s;
  if (std::abs(r_min - 1.0) <= 1e-3 && std::abs(s.arm_length_m - 1.0) <= 1e-3) {
    s.normalised = true;
    s.why = "every rotor is at hypot(PX, PY) = 1 (a unit arm: " + std::to_string(g.rotors.size()) +
            " rotors on the unit circle)";
  } else if (std::abs(c_max - 1.0) <= 1e-6) {
    s.normalised = true;
    s.why = "the largest |PX|, |PY| is exactly 1 (unit coordinates; farthest rotor at " + format_number(s.arm_length_m) + " m)";
  }
  if (s.normalised)
    s.why += ": PX4's allocation is scale-free, so airframe scripts often write a normalised geometry; a real vehicle "
             "of this size would span " + format_number(2 * s.arm_length_m) + " m";
  return s;
}

Px4Geometry scaled(const Px4Geometry& g, double k) {
  if (!(std::isfinite(k) && k > 0)) throw ImportError(g.source + ": geometry scale: expected a finite number > 0, got " + format_number(k));
  Px4Geometry out = g;
  for (Px4Rotor& r : out.rotors) r.position_FRD *= k;
  return out;
}

}  // namespace ftmr::import

