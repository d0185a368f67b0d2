// Overlay files (include/ftmr/import/overlay.hpp). toml++ stays private to this file.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <toml++/toml.h>

#include "ftmr/core/format.hpp"
#include "ftmr/import/overlay.hpp"

namespace ftmr::import {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::node* where, const std::string& key, const std::string& condition) const {
    std::ostringstream s;
    s << file_;
    if (where && where->source().begin.line > 0) s << ':' << where->source().begin.line;
    s << ": " << key << ": " << condition;
    throw ImportError(s.str());
  }

  double number(const toml::node& n, const std::string& key) const {
    double v = 0;
    if (const auto* i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = n.as_floating_point()) {
      v = f->get();
    } else {
      fail(&n, key, "expected a number");
    }
    if (!std::isfinite(v)) fail(&n, key, "expected a finite number, got " + format_number(v));
    return v;
  }

  double positive(const toml::node& n, const std::string& key, const char* unit) const {
    const double v = number(n, key);
    if (!(v > 0)) fail(&n, key, std::string("must be > 0 ") + unit + ", got " + format_number(v));
    return v;
  }

  double non_negative(const toml::node& n, const std::string& key, const char* unit) const {
    const double v = number(n, key);
    if (!(v >= 0)) fail(&n, key, std::string("must be >= 0 ") + unit + ", got " + format_shortest(v));
    return v;
  }

  /// The rotor drag keys of a [rotor_default] or [[rotors]] table named `name` ("rotor_default", "rotors[0]").
  OverlayRotorDrag rotor_drag(const toml::node& n, const std::string& name) const {
    const auto* t = n.as_table();
    if (!t) fail(&n, name, "expected a table of drag_coefficient, rolling_moment_coefficient, motor_constant");
    OverlayRotorDrag d;
    for (const auto& [k, v] : *t) {
      const std::string key = name + "." + std::string(k.str());
      if (k.str() == "drag_coefficient") {
        d.drag_coefficient = non_negative(v, key, "N s/m per rad/s");
      } else if (k.str() == "rolling_moment_coefficient") {
        d.rolling_moment_coefficient = non_negative(v, key, "N s per rad/s");
      } else if (k.str() == "motor_constant") {
        d.motor_constant = positive(v, key, "N s^2/rad^2 (F = motor_constant * omega^2)");
      } else {
        fail(&v, key, "unknown key (allowed: drag_coefficient, rolling_moment_coefficient, motor_constant)");
      }
    }
    return d;
  }

  std::string where(const toml::node& n, const std::string& key) const {
    std::ostringstream s;
    s << file_;
    if (n.source().begin.line > 0) s << ':' << n.source().begin.line;
    s << ": " << key;
    return s.str();
  }

 private:
  std::string file_;
};

}  // namespace

Mat3 inertia_from_values(const std::vector<double>& v, const std::string& key) {
  if (v.size() != 3 && v.size() != 9)
    throw ImportError(key + ": expected 3 values (Ixx, Iyy, Izz) or 9 (3x3 rows), got " + std::to_string(v.size()));
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw ImportError(key + ": value " + std::to_string(i + 1) + " is not finite");
  Mat3 I = Mat3::Zero();
  if (v.size() == 3) {
    I.diagonal() << v[0], v[1], v[2];
  } else {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c) = v[static_cast<size_t>(3 * r + c)];
  }
  const double scale = I.cwiseAbs().maxCoeff();
  if (!(I - I.transpose()).isZero(1e-12 * scale)) throw ImportError(key + ": must be symmetric");
  const double lmin = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  if (!(lmin > 0)) throw ImportError(key + ": must be positive definite, got smallest eigenvalue " + format_number(lmin));
  return I;
}

VehicleOverlay parse_overlay(std::string_view toml_text, std::string_view source_name) {
  const Reader r{std::string(source_name)};
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source_name << ':' << e.source().begin.line << ':' << e.source().begin.column
      << ": TOML syntax error: " << e.description();
    throw ImportError(s.str());
  }
  VehicleOverlay o;
  o.file = std::string(source_name);
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key == "source") {
      const auto* s = node.as_string();
      if (!s) r.fail(&node, key, "expected a string");
      o.source = s->get();
    } else if (key == "mass") {
      o.mass = r.positive(node, key, "kg");
    } else if (key == "max_thrust_per_rotor") {
      o.max_thrust_per_rotor = r.positive(node, key, "N");
    } else if (key == "gravity") {
      o.gravity = r.positive(node, key, "m/s^2");
    } else if (key == "inertia") {
      const auto* a = node.as_array();
      if (!a) r.fail(&node, key, "expected [Ixx, Iyy, Izz] or 3 rows of 3 numbers");
      std::vector<double> values;
      for (size_t i = 0; i < a->size(); ++i) {
        const toml::node& e = *a->get(i);
        const std::string ki = key + "[" + std::to_string(i) + "]";
        if (const auto* row = e.as_array()) {
          if (a->size() != 3 || row->size() != 3) r.fail(&e, ki, "expected a row of 3 numbers in 3 rows");
          for (size_t j = 0; j < 3; ++j) values.push_back(r.number(*row->get(j), ki + "[" + std::to_string(j) + "]"));
        } else {
          values.push_back(r.number(e, ki));
        }
      }
      if (values.size() != 3 && values.size() != 9) r.fail(&node, key, "expected [Ixx, Iyy, Izz] or 3 rows of 3 numbers");
      try {
        o.inertia = inertia_from_values(values, key);
      } catch (const ImportError& e) {
        r.fail(&node, key, std::string(e.what()).substr(key.size() + 2));
      }
    } else if (key == "rotor_default") {
      o.rotor_default = r.rotor_drag(node, key);
    } else if (key == "rotors") {
      const auto* a = node.as_array();
      if (!a) r.fail(&node, key, "expected [[rotors]] tables, one per PX4 rotor in CA_ROTOR order");
      for (size_t i = 0; i < a->size(); ++i) o.rotors.push_back(r.rotor_drag(*a->get(i), key + "[" + std::to_string(i) + "]"));
      o.rotors_where = r.where(node, key);
    } else {
      r.fail(&node, key,
             "unknown key (allowed: source, mass, inertia, max_thrust_per_rotor, gravity, [rotor_default], [[rotors]])");
    }
  }
  return o;
}

bool VehicleOverlay::has_rotor_drag() const {
  return rotor_default.any() || std::any_of(rotors.begin(), rotors.end(), [](const OverlayRotorDrag& r) { return r.any(); });
}

OverlayRotorDrag VehicleOverlay::rotor_drag(size_t i) const {
  OverlayRotorDrag d = rotor_default;
  if (i < rotors.size()) {
    const OverlayRotorDrag& r = rotors[i];
    if (r.drag_coefficient) d.drag_coefficient = r.drag_coefficient;
    if (r.rolling_moment_coefficient) d.rolling_moment_coefficient = r.rolling_moment_coefficient;
    if (r.motor_constant) d.motor_constant = r.motor_constant;
  }
  return d;
}

VehicleOverlay load_overlay(const std::string& path) { return parse_overlay(read_import_file(path), path); }

VehicleOverlay merged(const VehicleOverlay& base, const VehicleOverlay& over) {
  VehicleOverlay m = base;
  if (over.mass) m.mass = over.mass;
  if (over.inertia) m.inertia = over.inertia;
  if (over.max_thrust_per_rotor) m.max_thrust_per_rotor = over.max_thrust_per_rotor;
  if (over.gravity) m.gravity = over.gravity;
  const auto take = [&](std::optional<double> OverlayRotorDrag::*key) {
    if (!(over.rotor_default.*key)) return;
    m.rotor_default.*key = over.rotor_default.*key;
    for (OverlayRotorDrag& r : m.rotors) r.*key = std::nullopt;
  };
  take(&OverlayRotorDrag::drag_coefficient);
  take(&OverlayRotorDrag::rolling_moment_coefficient);
  take(&OverlayRotorDrag::motor_constant);
  if (!over.rotors.empty()) {
    m.rotors = over.rotors;
    m.rotors_where = over.rotors_where;
  }
  if (m.file.empty()) m.file = over.file;
  if (!over.source.empty()) m.source = base.source.empty() ? over.source : base.source + "; " + over.source;
  return m;
}

}  // namespace ftmr::import
