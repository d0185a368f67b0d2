// Overlay files (include/ftmr/import/overlay.hpp). toml++ stays private to this file.
#include <Eigen/Eigenvalues>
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
    } else {
      r.fail(&node, key, "unknown key (allowed: source, mass, inertia, max_thrust_per_rotor, gravity)");
    }
  }
  return o;
}

VehicleOverlay load_overlay(const std::string& path) { return parse_overlay(read_import_file(path), path); }

VehicleOverlay merged(const VehicleOverlay& base, const VehicleOverlay& over) {
  VehicleOverlay m = base;
  if (over.mass) m.mass = over.mass;
  if (over.inertia) m.inertia = over.inertia;
  if (over.max_thrust_per_rotor) m.max_thrust_per_rotor = over.max_thrust_per_rotor;
  if (over.gravity) m.gravity = over.gravity;
  if (!over.source.empty()) m.source = base.source.empty() ? over.source : base.source + "; " + over.source;
  return m;
}

}  // namespace ftmr::import
