// JSON and text of import-airframe (io/import_io.hpp).
#include "ftmr/io/import_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ftmr/core/constants.hpp"

namespace ftmr::io {

using nlohmann::json;
namespace im = ftmr::import;

namespace {

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json vec3(const Vec3& v) { return json::array({num(v.x()), num(v.y()), num(v.z())}); }
const char* spin(Spin s) { return s == Spin::kCW ? "cw" : "ccw"; }
const char* matching(im::RotorMatching m) { return m == im::RotorMatching::kByNumber ? "number" : "position"; }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

json drag(const std::optional<im::RotorDragConstants>& d) {
  if (!d) return nullptr;
  return {{"drag_coefficient", num(d->drag_coefficient)},
          {"rolling_moment_coefficient", num(d->rolling_moment_coefficient)},
          {"motor_constant", num(d->motor_constant)}};
}

std::string drag_text(const std::optional<im::RotorDragConstants>& d) {
  if (!d) return "-";
  return fmt("%.4g", d->drag_coefficient) + " " + fmt("%.4g", d->rolling_moment_coefficient) + " " +
         fmt("%.6g", d->motor_constant);
}

std::string pos(const Vec3& p) { return "(" + fmt("%.3f", p.x()) + ", " + fmt("%.3f", p.y()) + ", " + fmt("%.3f", p.z()) + ")"; }

}  // namespace

std::string consistency_json(const im::ConsistencyReport& r, const ComparedSide& a, const ComparedSide& b) {
  json j;
  j["a"] = {{"name", a.name}, {"file", a.file}, {"rotors", r.rotors_a}};
  j["b"] = {{"name", b.name}, {"file", b.file}, {"rotors", r.rotors_b}};
  j["matching"] = matching(r.matching);
  j["tolerances"] = {{"position_m", num(r.options.position_tolerance_m)},
                     {"axis_deg", num(rad_to_deg(r.options.axis_tolerance_rad))},
                     {"relative_thrust", num(r.options.thrust_tolerance)},
                     {"moment_ratio_m", num(r.options.moment_ratio_tolerance_m)},
                     {"drag_relative", num(r.options.drag_tolerance)}};
  j["consistent"] = r.consistent();
  j["rotors_differing"] = r.rotors_differing;
  j["drag_compared"] = r.drag_compared;
  j["uniform_scale"] = r.uniform_scale ? num(*r.uniform_scale) : json(nullptr);
  j["differences"] = r.differences;
  json rows = json::array();
  for (const im::RotorComparison& c : r.rotors) {
    rows.push_back({{"rotor_a", c.index_a + 1},
                    {"rotor_b", c.index_b + 1},
                    {"label_a", c.label_a},
                    {"label_b", c.label_b},
                    {"position_a_m", vec3(c.position_a)},
                    {"position_b_m", vec3(c.position_b)},
                    {"position_difference_m", num(c.position_difference_m)},
                    {"axis_angle_deg", num(rad_to_deg(c.axis_angle_rad))},
                    {"spin_a", spin(c.spin_a)},
                    {"spin_b", spin(c.spin_b)},
                    {"relative_thrust_a", num(c.relative_thrust_a)},
                    {"relative_thrust_b", num(c.relative_thrust_b)},
                    {"moment_ratio_a_m", num(c.moment_ratio_a)},
                    {"moment_ratio_b_m", num(c.moment_ratio_b)},
                    {"scaled_position_difference_m",
                     c.scaled_position_difference_m ? num(*c.scaled_position_difference_m) : json(nullptr)},
                    {"reversible_a", c.reversible_a},
                    {"reversible_b", c.reversible_b},
                    {"drag_a", drag(c.drag_a)},
                    {"drag_b", drag(c.drag_b)},
                    {"nearest_rotor_b", c.nearest_b + 1},
                    {"differences", c.differences}});
  }
  j["rotors"] = rows;
  return j.dump(2) + "\n";
}

std::string consistency_text(const im::ConsistencyReport& r, const ComparedSide& a, const ComparedSide& b) {
  std::ostringstream s;
  s << "A: " << a.name << " (" << a.file << "), " << r.rotors_a << " rotors\n";
  s << "B: " << b.name << " (" << b.file << "), " << r.rotors_b << " rotors\n";
  s << "rotors matched by " << (r.matching == im::RotorMatching::kByNumber ? "number (rotor k of A with rotor k of B)"
                                                                            : "position (nearest pairs first)")
    << "; body frame FLU (x forward, y left, z up), m\n";
  s << "tolerances: position " << r.options.position_tolerance_m << " m, axis "
    << fmt("%.3g", rad_to_deg(r.options.axis_tolerance_rad)) << " deg, relative thrust " << r.options.thrust_tolerance
    << ", moment ratio " << r.options.moment_ratio_tolerance_m << " m, rotor drag " << r.options.drag_tolerance
    << " (relative)\n\n";
  s << "A  B  position A               position B               |dp| m   axis deg  spin A/B  thrust A/B   c A/B m\n";
  for (const im::RotorComparison& c : r.rotors) {
    char line[256];
    std::snprintf(line, sizeof line, "%-2d %-2d %-24s %-24s %-8.4f %-9.3f %-9s %.3f/%.3f  %.4f/%.4f\n", c.index_a + 1,
                  c.index_b + 1, pos(c.position_a).c_str(), pos(c.position_b).c_str(), c.position_difference_m,
                  rad_to_deg(c.axis_angle_rad), (std::string(spin(c.spin_a)) + "/" + spin(c.spin_b)).c_str(),
                  c.relative_thrust_a, c.relative_thrust_b, c.moment_ratio_a, c.moment_ratio_b);
    s << line;
  }
  s << "\n";
  bool any_drag = false;
  for (const im::RotorComparison& c : r.rotors) any_drag = any_drag || c.drag_a || c.drag_b;
  if (any_drag) {
    s << "rotor drag (c_d N s/m per rad/s, c_roll N s per rad/s, k_w N s^2/rad^2; - = none):\n";
    for (const im::RotorComparison& c : r.rotors)
      s << c.index_a + 1 << "  " << c.index_b + 1 << "  A: " << drag_text(c.drag_a) << "  B: " << drag_text(c.drag_b) << "\n";
    s << "rotor drag compared for " << r.drag_compared << " of " << r.rotors.size()
      << " rotor pairs (only where both descriptions have it)\n\n";
  }
  if (r.uniform_scale) {
    double worst = 0;
    for (const im::RotorComparison& c : r.rotors) worst = std::max(worst, c.scaled_position_difference_m.value_or(0.0));
    s << "positions: the same up to a uniform factor k = " << fmt("%.6g", *r.uniform_scale) << " (B = k A; largest |k q_A - q_B| = "
      << fmt("%.4g", worst) << " m, positions perpendicular to each rotor axis: an offset along the axis gives no moment): the descriptions "
      << "differ by one scale factor (PX4's allocation is scale-free, so a PX4 geometry may be normalised); import with "
      << "--arm-length M or --scale K, or merge (--px4 with --sdf, without --check)\n";
  }
  bool any_rev = false;
  for (const im::RotorComparison& c : r.rotors) any_rev = any_rev || c.reversible_a || c.reversible_b;
  if (any_rev) {
    s << "reversible rotors (A/B):";
    for (const im::RotorComparison& c : r.rotors)
      s << " " << c.index_a + 1 << ":" << (c.reversible_a ? "yes" : "no") << "/" << (c.reversible_b ? "yes" : "no");
    s << "\n";
  }
  for (const std::string& d : r.differences) s << "difference: " << d << "\n";
  for (const im::RotorComparison& c : r.rotors)
    for (const std::string& d : c.differences)
      s << "rotor " << c.index_a + 1 << " (" << c.label_a << ") vs " << c.index_b + 1 << " (" << c.label_b << "): " << d
        << "\n";
  if (r.consistent() && r.uniform_scale) {
    s << "verdict: consistent up to a uniform geometry scale k = " << fmt("%.6g", *r.uniform_scale)
      << " (every other quantity within tolerance)\n";
  } else if (r.consistent()) {
    s << "verdict: consistent (every rotor within tolerance)\n";
  } else {
    s << "verdict: INCONSISTENT (" << r.rotors_differing << " of " << r.rotors.size() << " rotor pairs differ"
      << (r.differences.empty() ? "" : ", and the vehicles differ") << ")\n";
  }
  return s.str();
}

std::string imported_airframe_text(const Airframe& a, const std::string& out_file) {
  std::ostringstream s;
  s << "airframe " << a.name << ": mass " << a.body.mass << " kg, inertia diagonal (" << a.body.inertia(0, 0) << ", "
    << a.body.inertia(1, 1) << ", " << a.body.inertia(2, 2) << ") kg m^2, " << a.num_rotors() << " rotors (FLU, m)\n";
  for (int i = 0; i < a.num_rotors(); ++i) {
    const Rotor& r = a.rotors[static_cast<size_t>(i)];
    s << "  rotor " << i + 1 << ": position " << pos(r.position_B) << " axis " << pos(r.axis_B) << " " << spin(r.spin)
      << " moment ratio " << r.moment_ratio << " m, max thrust " << fmt("%.4f", r.thrust_coefficient * r.command_max)
      << " N";
    if (r.has_drag() || r.motor_constant > 0)
      s << ", drag c_d " << r.drag_coefficient << " N s/m per rad/s, c_roll " << r.rolling_moment_coefficient
        << " N s per rad/s, k_w " << r.motor_constant << " N s^2/rad^2";
    s << "\n";
  }
  s << "wrote " << out_file << "\n";
  return s.str();
}

}  // namespace ftmr::io
