// Imported descriptions -> ftmr rotors and airframes (include/ftmr/import/convert.hpp; the frame
// conversion is derived in docs/importers.md "Frame conversion").
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ftmr/core/format.hpp"
#include "ftmr/import/convert.hpp"

namespace ftmr::import {
namespace {

/// FRD -> FLU: T = diag(1, -1, -1), a rotation by pi about x. (0 - v, not -v: a zero stays +0,
/// so written files never show "-0.0".)
Vec3 frd_to_flu(const Vec3& v) { return Vec3(v.x(), 0.0 - v.y(), 0.0 - v.z()); }

void gate(Airframe& a, const std::string& source) {
  std::string why;
  if (!IsValid(a, &why)) throw ImportError(source + ": imported airframe: " + why);
  const Plausibility p = check_plausibility(a);
  if (!p.errors.empty()) throw ImportError(source + ": imported airframe fails the plausibility gate: " + p.errors.front());
}

double required(const std::optional<double>& v, const char* key, const char* flag, const char* unit) {
  if (!v)
    throw ImportError(std::string(key) + ": required: PX4 parameters carry no " + key + "; give " + flag + " " + unit +
                      " or " + key + " = ... in the --overlay file");
  if (!(std::isfinite(*v) && *v > 0))
    throw ImportError(std::string(key) + " (" + flag + "): expected a finite value > 0 " + unit + ", got " + format_number(*v));
  return *v;
}

/// Rotor i's drag from the overlay (nullopt where it gives none), checked as rotors_from_px4 says.
std::vector<std::optional<RotorDragConstants>> px4_rotor_drag(const Px4Geometry& g, const VehicleOverlay& o) {
  if (!o.rotors.empty() && o.rotors.size() != g.rotors.size())
    throw ImportError(o.rotors_where + ": " + std::to_string(o.rotors.size()) +
                      " [[rotors]] tables, but the PX4 parameters (" + g.source + ") have CA_ROTOR_COUNT = " +
                      std::to_string(g.rotors.size()) + ": give one per rotor, in CA_ROTOR order");
  std::vector<std::optional<RotorDragConstants>> out(g.rotors.size());
  for (size_t i = 0; i < g.rotors.size(); ++i) {
    const OverlayRotorDrag d = o.rotor_drag(i);
    if (!d.any()) continue;
    const auto check = [&](const std::optional<double>& v, const char* key, bool positive, const char* unit) {
      if (v && !(std::isfinite(*v) && (positive ? *v > 0 : *v >= 0)))
        throw ImportError("CA_ROTOR" + std::to_string(i) + ": " + key + ": expected a finite value " +
                          (positive ? "> 0 " : ">= 0 ") + unit + ", got " + format_shortest(*v));
    };
    check(d.drag_coefficient, "drag_coefficient", false, "N s/m per rad/s");
    check(d.rolling_moment_coefficient, "rolling_moment_coefficient", false, "N s per rad/s");
    check(d.motor_constant, "motor_constant", true, "N s^2/rad^2");
    RotorDragConstants c;
    c.drag_coefficient = d.drag_coefficient.value_or(0.0);
    c.rolling_moment_coefficient = d.rolling_moment_coefficient.value_or(0.0);
    c.motor_constant = d.motor_constant.value_or(0.0);
    if ((c.drag_coefficient > 0 || c.rolling_moment_coefficient > 0) && !(c.motor_constant > 0)) {
      const std::string given = c.drag_coefficient > 0 ? "drag_coefficient = " + format_shortest(c.drag_coefficient)
                                                       : "rolling_moment_coefficient = " + format_shortest(c.rolling_moment_coefficient);
      throw ImportError("CA_ROTOR" + std::to_string(i) + ": motor_constant: required (> 0 N s^2/rad^2) with a drag term (" +
                        given + "): the drag scales with the rotor speed omega = sqrt(F / motor_constant); give " +
                        "--motor-constant K, or motor_constant = K under [rotor_default] (or in the rotor's [[rotors]] " +
                        "table) of the --overlay file" + (o.file.empty() ? std::string() : " (" + o.file + ")"));
    }
    out[i] = c;
  }
  return out;
}

}  // namespace

std::vector<ImportedRotor> rotors_from_px4(const Px4Geometry& g, const VehicleOverlay& overlay) {
  const std::vector<std::optional<RotorDragConstants>> drag = px4_rotor_drag(g, overlay);
  double ct_max = 0;
  for (const Px4Rotor& r : g.rotors) ct_max = std::max(ct_max, r.thrust_coefficient);
  std::vector<ImportedRotor> out;
  for (size_t i = 0; i < g.rotors.size(); ++i) {
    const Px4Rotor& r = g.rotors[i];
    ImportedRotor o;
    o.label = "CA_ROTOR" + std::to_string(i);
    o.position_B = frd_to_flu(r.position_FRD);
    o.axis_B = frd_to_flu(r.axis_FRD).normalized();
    o.spin = r.moment_ratio > 0 ? Spin::kCCW : Spin::kCW;
    o.moment_ratio = std::abs(r.moment_ratio);
    o.relative_thrust = r.thrust_coefficient / ct_max;
    o.reversible = r.reversible;
    o.drag = drag[i];
    out.push_back(o);
  }
  return out;
}

std::vector<ImportedRotor> rotors_from_sdf(const SdfModel& m) {
  double t_max = 0;
  for (const SdfRotor& r : m.rotors) t_max = std::max(t_max, r.max_thrust());
  std::vector<ImportedRotor> out;
  for (const SdfRotor& r : m.rotors) {
    ImportedRotor o;
    o.label = "motorNumber " + std::to_string(r.motor_number) + " (" + r.link + ")";
    o.position_B = r.position_B;
    o.axis_B = r.axis_B;
    o.spin = r.spin;
    o.moment_ratio = r.moment_ratio;
    o.relative_thrust = r.max_thrust() / t_max;
    o.reversible = r.reversible;
    o.drag = RotorDragConstants{r.rotor_drag_coefficient, r.rolling_moment_coefficient, r.motor_constant};
    out.push_back(o);
  }
  return out;
}

Airframe airframe_from_px4(const Px4Geometry& g, const VehicleOverlay& overlay, const AirframeLabel& label) {
  if (label.name.empty()) throw ImportError("name: must not be empty");
  Airframe a;
  a.name = label.name;
  a.source = label.source;
  a.notes = label.notes;
  a.body.mass = required(overlay.mass, "mass", "--mass", "kg");
  if (!overlay.inertia)
    throw ImportError(
        "inertia: required: PX4 parameters carry no inertia; give --inertia IXX,IYY,IZZ (or 9 values) kg m^2 or "
        "inertia = [...] in the --overlay file");
  a.body.inertia = *overlay.inertia;
  const double f_max = required(overlay.max_thrust_per_rotor, "max_thrust_per_rotor", "--max-thrust-per-rotor", "N");
  if (overlay.gravity) a.body.gravity = *overlay.gravity;
  for (const ImportedRotor& r : rotors_from_px4(g, overlay)) {
    Rotor rot;
    rot.position_B = r.position_B;
    rot.axis_B = r.axis_B;
    rot.spin = r.spin;
    rot.moment_ratio = r.moment_ratio;
    rot.thrust_coefficient = 1.0;
    rot.command_max = f_max * r.relative_thrust;
    rot.command_min = r.reversible ? -rot.command_max : 0.0;
    if (r.drag) {
      rot.drag_coefficient = r.drag->drag_coefficient;
      rot.rolling_moment_coefficient = r.drag->rolling_moment_coefficient;
      rot.motor_constant = r.drag->motor_constant;
    }
    a.rotors.push_back(rot);
  }
  gate(a, g.source);
  return a;
}

Airframe airframe_from_sdf(const SdfModel& m, const AirframeLabel& label) {
  if (label.name.empty()) throw ImportError("name: must not be empty");
  Airframe a;
  a.name = label.name;
  a.source = label.source;
  a.notes = label.notes;
  a.body.mass = m.mass;
  a.body.inertia = m.inertia;
  for (const SdfRotor& r : m.rotors) {
    Rotor rot;
    rot.position_B = r.position_B;
    rot.axis_B = r.axis_B;
    rot.spin = r.spin;
    rot.moment_ratio = r.moment_ratio;
    rot.thrust_coefficient = 1.0;
    rot.command_max = r.max_thrust();
    rot.command_min = r.reversible ? -rot.command_max : 0.0;
    rot.drag_coefficient = r.rotor_drag_coefficient;
    rot.rolling_moment_coefficient = r.rolling_moment_coefficient;
    rot.motor_constant = r.motor_constant;
    a.rotors.push_back(rot);
  }
  gate(a, m.source);
  return a;
}

}  // namespace ftmr::import
