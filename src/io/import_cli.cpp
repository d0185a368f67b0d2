// The command line of import-airframe (io/import_cli.hpp; docs/importers.md).
#include "ftmr/io/import_cli.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/core/format.hpp"
#include "ftmr/import/consistency.hpp"
#include "ftmr/import/convert.hpp"
#include "ftmr/io/cli.hpp"
#include "ftmr/io/import_io.hpp"
#include "ftmr/io/output.hpp"

namespace ftmr::io {
namespace {

namespace im = ftmr::import;
using Cli = ImportCli;

bool body_flags(const Cli& c) {
  return c.mass_given || !c.inertia.empty() || c.max_thrust_given || c.gravity_given;
}
bool drag_flags(const Cli& c) { return c.drag_given || c.rolling_given || c.motor_given; }
bool scale_flags(const Cli& c) { return c.arm_given || c.scale_given; }

std::vector<std::string> split_paths(const std::vector<std::string>& given) {
  std::vector<std::string> dirs;
  for (const std::string& g : given) {
    size_t start = 0;
    while (true) {
      const size_t end = g.find(':', start);
      const std::string d = g.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!d.empty()) dirs.push_back(d);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  for (const std::string& d : dirs)
    if (!std::filesystem::is_directory(d)) throw BadInput("--model-path: " + d + ": not a directory");
  return dirs;
}

im::SdfModel load_sdf(const Cli& c) {
  im::SdfOptions o;
  o.model_path = split_paths(c.model_path);
  im::SdfModel m;
  try {
    m = im::load_sdf_model(c.sdf, o);
  } catch (const im::ImportError& e) {
    throw BadInput(std::string("--sdf: ") + e.what());
  }
  for (const std::string& w : m.warnings) std::cerr << "warning: --sdf: " << w << "\n";
  return m;
}

im::Px4Geometry load_px4(const Cli& c) {
  try {
    return im::load_px4_params(c.px4);
  } catch (const im::ImportError& e) {
    throw BadInput(std::string("--px4: ") + e.what());
  }
}

/// The PX4 geometry scaled by --arm-length or --scale (unchanged without them). `how` receives a
/// sentence for the notes ("" without a scale flag).
im::Px4Geometry apply_scale(const Cli& c, const im::Px4Geometry& g, std::string* how) {
  if (c.arm_given && c.scale_given) throw BadInput("--arm-length and --scale: give one of them");
  if (!scale_flags(c)) return g;
  const im::Px4GeometryScale s = im::px4_geometry_scale(g);
  double k = c.scale;
  if (c.arm_given) {
    if (!(std::isfinite(c.arm_length) && c.arm_length > 0))
      throw BadInput("--arm-length: expected a finite number > 0 m, got " + format_shortest(c.arm_length));
    if (!(s.arm_length_m > 0))
      throw BadInput("--arm-length: " + c.px4 + ": every rotor is on the z axis (hypot(PX, PY) = 0): nothing to scale");
    k = c.arm_length / s.arm_length_m;
    *how = "positions scaled by " + format_shortest(k) + " (--arm-length " + format_shortest(c.arm_length) +
           " m over the file's farthest hypot(PX, PY) = " + format_shortest(s.arm_length_m) + ")";
  } else {
    if (!(std::isfinite(k) && k > 0)) throw BadInput("--scale: expected a finite number > 0, got " + format_shortest(k));
    *how = k == 1.0 ? std::string("positions as written (--scale 1)") : "positions scaled by " + format_shortest(k) + " (--scale)";
  }
  return im::scaled(g, k);
}

/// The --overlay file with the flags over it (--px4). `file` receives the file's overlay alone.
im::VehicleOverlay px4_overlay(const Cli& c, im::VehicleOverlay* file = nullptr) {
  im::VehicleOverlay file_overlay;
  if (!c.overlay.empty()) {
    try {
      file_overlay = im::load_overlay(c.overlay);
    } catch (const im::ImportError& e) {
      throw BadInput(std::string("--overlay: ") + e.what());
    }
  }
  im::VehicleOverlay flags;
  // A given flag is used or refused, never dropped ("--mass nan" reaches the overlay's check and
  // is refused there, naming --mass; "--gravity nan" is refused here, not replaced by 9.81).
  if (c.mass_given) flags.mass = c.mass;
  if (c.max_thrust_given) flags.max_thrust_per_rotor = c.max_thrust;
  if (c.gravity_given) {
    if (!(std::isfinite(c.gravity) && c.gravity > 0))
      throw BadInput("--gravity: expected a finite number > 0 m/s^2, got " + format_shortest(c.gravity));
    flags.gravity = c.gravity;
  }
  if (!c.inertia.empty()) flags.inertia = im::inertia_from_values(c.inertia, "--inertia");
  const auto drag = [](bool given, double v, const char* flag, bool positive, const char* unit) -> std::optional<double> {
    if (!given) return std::nullopt;
    if (!(std::isfinite(v) && (positive ? v > 0 : v >= 0)))
      throw BadInput(std::string(flag) + ": expected a finite number " + (positive ? "> 0 " : ">= 0 ") + unit + ", got " +
                     format_shortest(v));
    return v;
  };
  flags.rotor_default.drag_coefficient =
      drag(c.drag_given, c.drag_coefficient, "--rotor-drag-coefficient", false, "N s/m per rad/s");
  flags.rotor_default.rolling_moment_coefficient =
      drag(c.rolling_given, c.rolling_moment_coefficient, "--rolling-moment-coefficient", false, "N s per rad/s");
  flags.rotor_default.motor_constant = drag(c.motor_given, c.motor_constant, "--motor-constant", true, "N s^2/rad^2");
  if (file) *file = file_overlay;
  return im::merged(file_overlay, flags);
}

std::string stem_name(const Cli& c) {
  if (!c.name.empty()) return c.name;
  return std::filesystem::path(c.out).stem().string();
}

im::RotorMatching matching(const Cli& c) {
  if (c.match == "number") return im::RotorMatching::kByNumber;
  if (c.match == "position") return im::RotorMatching::kByPosition;
  throw BadInput("--match: expected number or position, got \"" + c.match + "\"");
}

int write_airframe(const Cli& c, const Airframe& a) {
  // The text must read back through the ordinary loader (and its plausibility gate) before it is
  // written: what this CLI writes, every other CLI accepts.
  const std::string text = format_airframe(a);
  try {
    (void)parse_airframe(text, c.out);
  } catch (const AirframeError& e) {
    throw BadInput(std::string("imported airframe does not load: ") + e.what());
  }
  for (const std::string& w : check_plausibility(a).warnings) std::cerr << "warning: " << c.out << ": " << w << "\n";
  write_file_atomic(c.out, text);
  write_stdout(imported_airframe_text(a, c.out));
  return kExitOk;
}

std::string reversible_note(const std::vector<bool>& rev) {
  std::string list;
  for (size_t i = 0; i < rev.size(); ++i)
    if (rev[i]) list += (list.empty() ? "" : ", ") + std::to_string(i + 1);
  return list.empty() ? std::string() : " Reversible rotors (command_min = -command_max): " + list + ".";
}

int run_check(const Cli& c) {
  if (!c.out.empty()) throw BadInput("--out: not with --check (the report goes to stdout; use --json)");
  if (body_flags(c))
    throw BadInput("--check compares rotor geometry and drag only: --mass, --inertia, --max-thrust-per-rotor, --gravity do not apply");
  im::ConsistencyOptions o;
  o.matching = matching(c);
  const auto positive = [](double v, const char* flag) {
    if (!(std::isfinite(v) && v > 0)) throw BadInput(std::string(flag) + ": expected a finite number > 0, got " + std::to_string(v));
    return v;
  };
  o.position_tolerance_m = positive(c.position_tolerance, "--position-tolerance");
  o.axis_tolerance_rad = deg_to_rad(positive(c.axis_tolerance_deg, "--axis-tolerance"));
  o.thrust_tolerance = positive(c.thrust_tolerance, "--thrust-tolerance");
  o.moment_ratio_tolerance_m = positive(c.moment_tolerance, "--moment-tolerance");
  o.drag_tolerance = positive(c.drag_tolerance, "--drag-tolerance");
  // The PX4 side's rotor drag, if any, from --overlay and the drag flags (its mass, inertia and
  // thrust are not compared: the SDF's are the only ones).
  const im::VehicleOverlay overlay = px4_overlay(c);
  if (overlay.mass || overlay.inertia || overlay.max_thrust_per_rotor || overlay.gravity)
    std::cerr << "note: --check: only the rotor drag of " << c.overlay << " is compared (not its mass, inertia, thrust, gravity)\n";
  std::string how;
  const im::Px4Geometry g = apply_scale(c, load_px4(c), &how);
  if (!how.empty()) std::cerr << "note: --px4: " << how << "\n";
  const im::SdfModel m = load_sdf(c);
  const im::ConsistencyReport rep = im::compare_rotors(im::rotors_from_px4(g, overlay), im::rotors_from_sdf(m), o);
  const ComparedSide a{"PX4 parameters", c.px4}, b{"Gazebo " + m.format + " model " + m.model_name, c.sdf};
  write_stdout(c.json_out ? consistency_json(rep, a, b) : consistency_text(rep, a, b));
  return rep.consistent() ? kExitOk : kExitInconsistent;
}

int run_merge(const Cli& c) {
  if (body_flags(c) || drag_flags(c) || !c.overlay.empty() || scale_flags(c))
    throw BadInput("--px4 with --sdf (merge): geometry, mass, inertia, thrust and rotor drag come from the model; "
                   "--overlay, --mass, --inertia, --max-thrust-per-rotor, --gravity, the drag flags, --arm-length and "
                   "--scale do not apply (use --check to compare instead)");
  const im::Px4Geometry g = load_px4(c);
  const im::SdfModel m = load_sdf(c);
  im::ConsistencyOptions o;
  o.matching = matching(c);
  im::AirframeLabel label;
  label.name = stem_name(c);
  std::string files;
  for (const std::string& f : m.files) files += (files.empty() ? "" : ", ") + f;
  label.source = "PX4 control-allocation parameters " + c.px4 + " merged with the Gazebo " + m.format + " model " +
                 m.model_name + " (" + files + ") by import-airframe";
  std::vector<bool> rev;
  for (const im::Px4Rotor& r : g.rotors) rev.push_back(r.reversible);
  label.notes = "Merged by import-airframe (docs/importers.md I8): rotor order, spin (sign of CA_ROTORi_KM) and "
                "reversibility (CA_R_REV) from PX4; position, axis, max thrust (motorConstant * maxRotVelocity^2), "
                "moment ratio, rotor drag, mass and inertia from the model; rotors paired by " +
                c.match + "." + reversible_note(rev);
  im::MergeResult r;
  try {
    r = im::merge_px4_with_sdf(g, m, label, o);
  } catch (const im::ImportError& e) {
    throw BadInput(std::string("--px4 with --sdf: ") + e.what());
  }
  if (r.disagreements.empty()) {
    std::cerr << "note: merge: the two descriptions agree within the --check tolerances\n";
  } else {
    std::cerr << "note: merge: " << r.disagreements.size() << " disagreement(s) between " << c.px4 << " and " << c.sdf << ":\n";
    for (const std::string& d : r.disagreements) std::cerr << "  " << d << "\n";
  }
  return write_airframe(c, r.airframe);
}

int run_px4(const Cli& c) {
  im::VehicleOverlay file_overlay;
  const im::VehicleOverlay overlay = px4_overlay(c, &file_overlay);
  const im::Px4Geometry raw = load_px4(c);
  const im::Px4GeometryScale scale = im::px4_geometry_scale(raw);
  if (scale.normalised && !scale_flags(c))
    throw BadInput("--px4: " + c.px4 + ": the rotor geometry looks normalised, not in metres: " + scale.why +
                   ". Give --arm-length M (the real distance of the farthest rotor from the vehicle's z axis), "
                   "--scale K, or --scale 1 to import it as written; or add --sdf MODEL to take the geometry from the "
                   "Gazebo model (merge)");
  std::string how;
  const im::Px4Geometry g = apply_scale(c, raw, &how);
  im::AirframeLabel label;
  label.name = stem_name(c);
  const std::string fmt_name = g.format == "qgc" ? "QGroundControl .params" : g.format == "mission_planner" ? "Mission Planner NAME,VALUE" : "PX4 airframe script";
  const std::string given = std::string("mass, inertia, thrust") + (file_overlay.has_rotor_drag() ? ", rotor drag" : "");
  label.source = "PX4 control-allocation parameters " + c.px4 + " (" + fmt_name + "), imported by import-airframe" +
                 (c.overlay.empty() ? std::string() : "; " + given + " from " + c.overlay);
  std::string notes = "Imported from PX4 parameters (body FRD) by import-airframe: position (PX, -PY, -PZ), axis (AX, -AY, -AZ), "
                      "spin ccw where KM > 0, moment_ratio |KM|, command_max = max_thrust_per_rotor * CT / max CT "
                      "(docs/importers.md).";
  if (!how.empty()) notes += " Geometry: " + how + (scale.normalised ? " (the file's geometry is normalised: " + scale.why + ")" : "") + ".";
  std::vector<bool> rev;
  for (const im::Px4Rotor& r : g.rotors) rev.push_back(r.reversible);
  notes += reversible_note(rev);
  std::string what = given;
  what[0] = 'M';
  notes += overlay.source.empty() ? " " + what + " given by flags." : " " + what + ": " + overlay.source + ".";
  if (drag_flags(c)) {
    notes += " Rotor drag given by flags (every rotor):";
    const std::tuple<const char*, bool, double> flag[] = {
        {"--rotor-drag-coefficient", c.drag_given, c.drag_coefficient},
        {"--rolling-moment-coefficient", c.rolling_given, c.rolling_moment_coefficient},
        {"--motor-constant", c.motor_given, c.motor_constant}};
    for (const auto& [name, set, v] : flag)
      if (set) notes += std::string(" ") + name + " " + format_shortest(v) + ";";
    notes.back() = '.';
  }
  if (!g.defaulted.empty()) {
    notes += " PX4 defaults used for:";
    for (const std::string& d : g.defaulted) notes += " " + d + ";";
    notes.back() = '.';
  }
  label.notes = notes;
  const Airframe a = im::airframe_from_px4(g, overlay, label);
  if (!how.empty()) std::cerr << "note: --px4: " << how << "\n";
  if (!g.defaulted.empty()) {
    std::cerr << "note: " << c.px4 << ": not in the file, PX4's default used:";
    for (const std::string& d : g.defaulted) std::cerr << " " << d << (&d == &g.defaulted.back() ? "\n" : ",");
  }
  if (g.ignored_rotor_parameters > 0)
    std::cerr << "note: " << c.px4 << ": " << g.ignored_rotor_parameters
              << " parameter(s) of rotors at or above CA_ROTOR_COUNT ignored\n";
  return write_airframe(c, a);
}

int run_sdf(const Cli& c) {
  if (!c.overlay.empty() || body_flags(c) || drag_flags(c) || scale_flags(c))
    throw BadInput("--overlay, --mass, --inertia, --max-thrust-per-rotor, --gravity, --rotor-drag-coefficient, "
                   "--rolling-moment-coefficient, --motor-constant, --arm-length, --scale apply to --px4 only (an SDF "
                   "model carries them)");
  const im::SdfModel m = load_sdf(c);
  im::AirframeLabel label;
  label.name = stem_name(c);
  std::string files;
  for (const std::string& f : m.files) files += (files.empty() ? "" : ", ") + f;
  label.source = "Gazebo " + m.format + " model " + m.model_name + " (" + files + "), imported by import-airframe";
  label.notes = "Imported by import-airframe (docs/importers.md): mass and inertia of base_link (rotor link masses "
                "neglected), rotor position and axis (+z) of each MulticopterMotorModel plugin's link in base_link's frame "
                "at its centre of mass (Gazebo is FLU, as ftmr), spin = turningDirection, moment_ratio = momentConstant, "
                "command_max = motorConstant * maxRotVelocity^2 N, drag_coefficient = rotorDragCoefficient, "
                "rolling_moment_coefficient = rollingMomentCoefficient, motor_constant = motorConstant, rotors in "
                "motorNumber order. gravity 9.81.";
  std::vector<bool> rev;
  for (const im::SdfRotor& r : m.rotors) rev.push_back(r.reversible);
  label.notes += reversible_note(rev);
  for (const std::string& w : m.warnings) label.notes += " Skipped: " + w + ".";
  if (!m.defaulted.empty()) {
    label.notes += " Not in the motor plugins, Gazebo's default used (as Gazebo does):";
    for (const std::string& d : m.defaulted) label.notes += " " + d + ";";
    label.notes.back() = '.';
    std::cerr << "note: " << c.sdf << ": not in the motor plugins, Gazebo's default used:";
    for (const std::string& d : m.defaulted) std::cerr << " " << d << (&d == &m.defaulted.back() ? "\n" : ",");
  }
  return write_airframe(c, im::airframe_from_sdf(m, label));
}

}  // namespace

void add_import_flags(CLI::App& app, ImportCli& c) {
  app.add_option("--px4", c.px4, "PX4 parameters: QGC .params, Mission Planner NAME,VALUE or airframe script");
  app.add_option("--sdf", c.sdf, "Gazebo model.sdf (or expanded URDF) with MulticopterMotorModel plugins");
  app.add_option("--model-path", c.model_path, "directory(ies) holding model://NAME folders (repeat or DIR:DIR)");
  app.add_option("--overlay", c.overlay,
                 "TOML with mass, inertia, max_thrust_per_rotor, gravity, source, [rotor_default] / [[rotors]] rotor drag (--px4)");
  app.add_option("--mass", c.mass, "vehicle mass [kg] (--px4; overrides the overlay)");
  app.add_option("--inertia", c.inertia, "Ixx,Iyy,Izz or 9 row-major values [kg m^2] (--px4)")->delimiter(',');
  app.add_option("--max-thrust-per-rotor", c.max_thrust,
                 "full-command thrust [N] of the rotor with the largest CT; others scale by CT (--px4)");
  app.add_option("--gravity", c.gravity, "gravity [m/s^2] (--px4; default 9.81)");
  app.add_option("--rotor-drag-coefficient", c.drag_coefficient,
                 "rotor drag c_d [N s/m per rad/s] of every rotor, as SDF rotorDragCoefficient (--px4; needs a motor constant)");
  app.add_option("--rolling-moment-coefficient", c.rolling_moment_coefficient,
                 "rolling moment c_roll [N s per rad/s] of every rotor, as SDF rollingMomentCoefficient (--px4)");
  app.add_option("--motor-constant", c.motor_constant,
                 "k_w [N s^2/rad^2], thrust = k_w omega^2, of every rotor, as SDF motorConstant (--px4)");
  app.add_option("--arm-length", c.arm_length,
                 "[m] scale the PX4 positions so that the farthest rotor is this far from the z axis (a normalised geometry)");
  app.add_option("--scale", c.scale, "multiply every PX4 rotor position by this factor (1: import as written)");
  app.add_option("--out", c.out, "airframe TOML to write (atomically)");
  app.add_option("--name", c.name, "airframe name (default: the --out file's stem)");
  app.add_flag("--check", c.check, "compare --px4 with --sdf rotor by rotor");
  app.add_option("--match", c.match, "--check and merge: pair rotors by number or by position")->capture_default_str();
  app.add_option("--position-tolerance", c.position_tolerance, "--check: position difference allowed [m]")->capture_default_str();
  app.add_option("--axis-tolerance", c.axis_tolerance_deg, "--check: axis angle allowed [deg]")->capture_default_str();
  app.add_option("--thrust-tolerance", c.thrust_tolerance, "--check: relative-thrust difference allowed")->capture_default_str();
  app.add_option("--moment-tolerance", c.moment_tolerance, "--check: moment-ratio difference allowed [m]")->capture_default_str();
  app.add_option("--drag-tolerance", c.drag_tolerance, "--check: relative difference of each rotor drag constant allowed")
      ->capture_default_str();
  app.add_flag("--json", c.json_out, "--check: print one JSON object");
}

void note_given_flags(const CLI::App& app, ImportCli& c) {
  c.mass_given = app.count("--mass") > 0;
  c.max_thrust_given = app.count("--max-thrust-per-rotor") > 0;
  c.gravity_given = app.count("--gravity") > 0;
  c.drag_given = app.count("--rotor-drag-coefficient") > 0;
  c.rolling_given = app.count("--rolling-moment-coefficient") > 0;
  c.motor_given = app.count("--motor-constant") > 0;
  c.arm_given = app.count("--arm-length") > 0;
  c.scale_given = app.count("--scale") > 0;
}

int run_import(const ImportCli& c) {
  const bool px4 = !c.px4.empty(), sdf = !c.sdf.empty();
  if (!px4 && !sdf) throw BadInput("give --px4 FILE or --sdf FILE (or both: --check compares, without it they merge)");
  if (c.check) {
    if (!px4 || !sdf) throw BadInput("--check: needs both --px4 FILE and --sdf FILE");
    return run_check(c);
  }
  if (c.out.empty()) throw BadInput("--out: required (the airframe TOML to write)");
  if (c.json_out) throw BadInput("--json: only with --check");
  if (px4 && sdf) return run_merge(c);
  return px4 ? run_px4(c) : run_sdf(c);
}

}  // namespace ftmr::io
