// TOML writer of the airframe format (core/airframe_io.hpp); the inverse of parse_airframe.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "ftmr/core/airframe_io.hpp"

namespace ftmr {
namespace {

/// Shortest decimal form of a finite `v` that strtod reads back to `v`, always a TOML float
/// ("2.0", "0.13", "8.54858e-06").
std::string number(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s(buf);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

/// TOML basic string: "..." with \\, \", \n, \t and other control characters escaped.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", c);
          out += esc;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string vec3(const Vec3& v) { return "[" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + "]"; }

}  // namespace

std::string format_airframe(const Airframe& a) {
  std::ostringstream s;
  s << "name = " << quoted(a.name) << "\n";
  s << "source = " << quoted(a.source) << "\n";
  if (!a.notes.empty()) s << "notes = " << quoted(a.notes) << "\n";
  s << "\n[body]\n";
  s << "mass = " << number(a.body.mass) << "\n";
  const Mat3& I = a.body.inertia;
  const bool diagonal = I(0, 1) == 0 && I(0, 2) == 0 && I(1, 0) == 0 && I(1, 2) == 0 && I(2, 0) == 0 && I(2, 1) == 0;
  if (diagonal) {
    s << "inertia = " << vec3(I.diagonal()) << "\n";
  } else {
    s << "inertia = [" << vec3(I.row(0).transpose()) << ", " << vec3(I.row(1).transpose()) << ", "
      << vec3(I.row(2).transpose()) << "]\n";
  }
  s << "gravity = " << number(a.body.gravity) << "\n";
  s << "drag_translational = " << number(a.body.drag_translational) << "\n";
  s << "drag_yaw = " << number(a.body.drag_yaw) << "\n";
  for (const Rotor& r : a.rotors) {
    s << "\n[[rotors]]\n";
    s << "position = " << vec3(r.position_B) << "\n";
    s << "axis = " << vec3(r.axis_B) << "\n";
    s << "spin = " << (r.spin == Spin::kCW ? "\"cw\"" : "\"ccw\"") << "\n";
    s << "thrust_coefficient = " << number(r.thrust_coefficient) << "\n";
    s << "moment_ratio = " << number(r.moment_ratio) << "\n";
    s << "command_min = " << number(r.command_min) << "\n";
    s << "command_max = " << number(r.command_max) << "\n";
    // Rotor drag keys only where set: a drag-free airframe is written as before.
    if (r.drag_coefficient != 0) s << "drag_coefficient = " << number(r.drag_coefficient) << "\n";
    if (r.rolling_moment_coefficient != 0)
      s << "rolling_moment_coefficient = " << number(r.rolling_moment_coefficient) << "\n";
    if (r.motor_constant != 0) s << "motor_constant = " << number(r.motor_constant) << "\n";
  }
  return s.str();
}

}  // namespace ftmr
