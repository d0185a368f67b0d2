// TOML airframe loader (format: include/ftmr/core/airframe_io.hpp). toml++ stays private to
// this translation unit. Strategy: parse the whole document, check every key, type and
// physical condition while filling a local Airframe, then run IsValid() as a final gate and
// only then return it. Any error throws AirframeError("<file>:<line>: <key>: <condition>").
#include "ftmr/core/airframe_io.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <toml++/toml.h>
#include "ftmr/core/format.hpp"

namespace ftmr {
namespace {

std::string fmt(double v) { return format_number(v); }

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

/// Error reporting context: file name plus the dotted key path of the current value.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::node* where, const std::string& key, const std::string& condition) const {
    std::ostringstream s;
    s << file_;
    if (where && where->source().begin.line > 0) s << ':' << where->source().begin.line;
    s << ": " << key << ": " << condition;
    throw AirframeError(s.str());
  }

  /// Rejects keys of `t` that are not in `allowed`.
  void check_keys(const toml::table& t, const std::string& prefix, std::initializer_list<const char*> allowed) const {
    for (const auto& [k, v] : t) {
      const std::string_view name = k.str();
      const bool ok = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; });
      if (!ok) {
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

  std::string string(const toml::node& n, const std::string& key) const {
    const auto* s = n.as_string();
    if (!s) fail(&n, key, std::string("expected a string, got ") + type_name(n));
    return s->get();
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
      fail(&n, key, "expected an array of " + std::to_string(*size) + " elements, got " + std::to_string(a->size()));
    return *a;
  }

  Vec3 vec3(const toml::node& n, const std::string& key) const {
    const toml::array& a = array(n, key, 3);
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = number(*a.get(static_cast<size_t>(i)), key + "[" + std::to_string(i) + "]");
    return v;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// Inertia: [Ixx, Iyy, Izz] (diagonal) or [[..],[..],[..]] (3x3 rows). Checked symmetric and
/// positive definite (smallest eigenvalue > 0).
Mat3 read_inertia(const Reader& r, const toml::node& n, const std::string& key) {
  const toml::array& a = r.array(n, key, 3);
  Mat3 I = Mat3::Zero();
  const bool rows = a.get(0)->is_array();
  for (size_t i = 0; i < 3; ++i) {
    const toml::node& e = *a.get(i);
    const std::string ki = key + "[" + std::to_string(i) + "]";
    if (rows) {
      if (!e.is_array()) r.fail(&e, ki, std::string("expected a row (array of 3 numbers) like inertia[0], got ") + type_name(e));
      I.row(static_cast<int>(i)) = r.vec3(e, ki).transpose();
    } else {
      if (e.is_array()) r.fail(&e, ki, "expected a number like inertia[0] (diagonal form), got array");
      I(static_cast<int>(i), static_cast<int>(i)) = r.number(e, ki);
    }
  }
  const double scale = I.cwiseAbs().maxCoeff();
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (std::abs(I(i, j) - I(j, i)) > 1e-12 * scale)
        r.fail(&n, key,
               "must be symmetric, got [" + std::to_string(i) + "][" + std::to_string(j) + "] = " + fmt(I(i, j)) +
                   " but [" + std::to_string(j) + "][" + std::to_string(i) + "] = " + fmt(I(j, i)));
  const double lmin = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  if (!(lmin > 0)) r.fail(&n, key, "must be positive definite, got smallest eigenvalue " + fmt(lmin));
  return I;
}

/// Rotor properties that may come from [rotor_default] or be overridden per rotor.
struct RotorParams {
  std::optional<double> thrust_coefficient, moment_ratio, command_min, command_max;
  std::optional<double> drag_coefficient, rolling_moment_coefficient, motor_constant;
  const toml::node* where_min = nullptr;  ///< where command_min was set (for error lines)
};

void read_rotor_params(const Reader& r, const toml::table& t, const std::string& prefix, RotorParams& p) {
  if (const toml::node* n = t.get("thrust_coefficient")) {
    p.thrust_coefficient = r.number(*n, prefix + "thrust_coefficient");
    if (!(*p.thrust_coefficient > 0))
      r.fail(n, prefix + "thrust_coefficient", "must be > 0, got " + fmt(*p.thrust_coefficient));
  }
  if (const toml::node* n = t.get("moment_ratio")) {
    p.moment_ratio = r.number(*n, prefix + "moment_ratio");
    if (!(*p.moment_ratio >= 0)) r.fail(n, prefix + "moment_ratio", "must be >= 0, got " + fmt(*p.moment_ratio));
  }
  if (const toml::node* n = t.get("command_min")) {
    p.command_min = r.number(*n, prefix + "command_min");
    p.where_min = n;
  }
  if (const toml::node* n = t.get("command_max")) p.command_max = r.number(*n, prefix + "command_max");
  const auto non_negative = [&](const char* key, std::optional<double>& out) {
    if (const toml::node* n = t.get(key)) {
      out = r.number(*n, prefix + key);
      if (!(*out >= 0)) r.fail(n, prefix + key, "must be >= 0, got " + fmt(*out));
    }
  };
  non_negative("drag_coefficient", p.drag_coefficient);
  non_negative("rolling_moment_coefficient", p.rolling_moment_coefficient);
  non_negative("motor_constant", p.motor_constant);
}

constexpr std::initializer_list<const char*> kRotorParamKeys = {
    "thrust_coefficient", "moment_ratio", "command_min", "command_max",
    "drag_coefficient", "rolling_moment_coefficient", "motor_constant"};

Airframe read_airframe(const Reader& r, const toml::table& root) {
  Airframe a;
  r.check_keys(root, "", {"name", "source", "notes", "body", "rotor_default", "rotors"});
  a.name = r.string(*r.require(root, "", "name"), "name");
  if (a.name.empty()) r.fail(root.get("name"), "name", "must not be empty");
  a.source = r.string(*r.require(root, "", "source"), "source");
  if (a.source.empty()) r.fail(root.get("source"), "source", "must not be empty");
  if (const toml::node* n = root.get("notes")) a.notes = r.string(*n, "notes");

  // [body]
  const toml::table& body = r.table(*r.require(root, "", "body"), "body");
  r.check_keys(body, "body.", {"mass", "inertia", "gravity", "drag_translational", "drag_yaw"});
  {
    const toml::node* n = r.require(body, "body.", "mass");
    a.body.mass = r.number(*n, "body.mass");
    if (!(a.body.mass > 0)) r.fail(n, "body.mass", "must be > 0 kg, got " + fmt(a.body.mass));
  }
  a.body.inertia = read_inertia(r, *r.require(body, "body.", "inertia"), "body.inertia");
  if (const toml::node* n = body.get("gravity")) {
    a.body.gravity = r.number(*n, "body.gravity");
    if (!(a.body.gravity > 0)) r.fail(n, "body.gravity", "must be > 0 m/s^2, got " + fmt(a.body.gravity));
  }
  if (const toml::node* n = body.get("drag_translational")) {
    a.body.drag_translational = r.number(*n, "body.drag_translational");
    if (!(a.body.drag_translational >= 0))
      r.fail(n, "body.drag_translational", "must be >= 0, got " + fmt(a.body.drag_translational));
  }
  if (const toml::node* n = body.get("drag_yaw")) {
    a.body.drag_yaw = r.number(*n, "body.drag_yaw");
    if (!(a.body.drag_yaw >= 0)) r.fail(n, "body.drag_yaw", "must be >= 0, got " + fmt(a.body.drag_yaw));
  }

  // [rotor_default]
  RotorParams defaults;
  if (const toml::node* n = root.get("rotor_default")) {
    const toml::table& t = r.table(*n, "rotor_default");
    r.check_keys(t, "rotor_default.", kRotorParamKeys);
    read_rotor_params(r, t, "rotor_default.", defaults);
  }

  // [[rotors]]
  const toml::node* rn = r.require(root, "", "rotors");
  const toml::array& rotors = r.array(*rn, "rotors");
  const size_t n = rotors.size();
  if (n < 4) r.fail(rn, "rotors", "at least 4 rotors required, got " + std::to_string(n));
  if (n > static_cast<size_t>(kMaxRotors))
    r.fail(rn, "rotors", "at most " + std::to_string(kMaxRotors) + " rotors supported, got " + std::to_string(n));
  a.rotors.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const std::string prefix = "rotors[" + std::to_string(i) + "].";
    const toml::node& node = *rotors.get(i);
    const toml::table& t = r.table(node, "rotors[" + std::to_string(i) + "]");
    r.check_keys(t, prefix,
                 {"position", "axis", "spin", "thrust_coefficient", "moment_ratio", "command_min", "command_max",
                  "drag_coefficient", "rolling_moment_coefficient", "motor_constant"});
    Rotor rot;
    rot.position_B = r.vec3(*r.require(t, prefix, "position"), prefix + "position");
    if (const toml::node* an = t.get("axis")) {
      const Vec3 axis = r.vec3(*an, prefix + "axis");
      const double len = axis.norm();
      if (!(len > 1e-9)) r.fail(an, prefix + "axis", "must be non-zero, got norm " + fmt(len));
      rot.axis_B = axis / len;
    }
    {
      const toml::node* sn = r.require(t, prefix, "spin");
      const std::string s = r.string(*sn, prefix + "spin");
      if (s == "cw") {
        rot.spin = Spin::kCW;
      } else if (s == "ccw") {
        rot.spin = Spin::kCCW;
      } else {
        r.fail(sn, prefix + "spin", "expected \"cw\" or \"ccw\", got \"" + s + "\"");
      }
    }
    RotorParams p = defaults;
    read_rotor_params(r, t, prefix, p);
    const auto need = [&](const std::optional<double>& v, const char* key) {
      if (!v) r.fail(&t, prefix + key, "required key is missing (set it in [rotor_default] or in this rotor)");
      return *v;
    };
    rot.thrust_coefficient = need(p.thrust_coefficient, "thrust_coefficient");
    rot.moment_ratio = need(p.moment_ratio, "moment_ratio");
    rot.command_min = need(p.command_min, "command_min");
    rot.command_max = need(p.command_max, "command_max");
    rot.drag_coefficient = p.drag_coefficient.value_or(0.0);
    rot.rolling_moment_coefficient = p.rolling_moment_coefficient.value_or(0.0);
    rot.motor_constant = p.motor_constant.value_or(0.0);
    if (rot.has_drag() && !(rot.motor_constant > 0))
      r.fail(&t, prefix + "motor_constant",
             "required (> 0, N s^2/rad^2) when drag_coefficient or rolling_moment_coefficient is set: the drag scales "
             "with the rotor speed sqrt(F / motor_constant)");
    if (!(rot.command_min < rot.command_max))
      r.fail(p.where_min ? p.where_min : &t, prefix + "command_min",
             "command_min < command_max required, got " + fmt(rot.command_min) + " >= " + fmt(rot.command_max));
    a.rotors.push_back(rot);
  }

  // Final gate: the model-level checks (airframe.hpp) must agree.
  std::string why;
  if (!IsValid(a, &why)) throw AirframeError(r.file() + ": " + why);
  const Plausibility plausible = check_plausibility(a);
  if (!plausible.errors.empty()) throw AirframeError(r.file() + ": " + plausible.errors.front());
  return a;
}

}  // namespace

Airframe parse_airframe(std::string_view toml_text, std::string_view source_name) {
  const Reader reader{std::string(source_name)};
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source_name << ':' << e.source().begin.line << ':' << e.source().begin.column
      << ": TOML syntax error: " << e.description();
    throw AirframeError(s.str());
  }
  return read_airframe(reader, root);
}

Airframe load_airframe(const std::string& path) {
  // Only regular files of bounded size: a directory, a device (/dev/zero) or a FIFO is refused
  // before anything is read.
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw AirframeError(path + ": cannot open airframe file for reading: no such file");
  if (!std::filesystem::is_regular_file(st)) throw AirframeError(path + ": not a regular file (an airframe is a TOML file)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw AirframeError(path + ": cannot read its size: " + ec.message());
  if (size > kMaxAirframeFileBytes)
    throw AirframeError(path + ": " + std::to_string(size) + " bytes; an airframe file is at most " +
                        std::to_string(kMaxAirframeFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw AirframeError(path + ": cannot open airframe file for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw AirframeError(path + ": read error");
  return parse_airframe(buf.str(), path);
}

}  // namespace ftmr
