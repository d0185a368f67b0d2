// import-airframe: bring your own vehicle. Turns PX4 control-allocation parameters (QGC .params,
// Mission Planner NAME,VALUE, or an airframe script's "param set-default" lines) or a Gazebo
// SDF/URDF model with MulticopterMotorModel plugins into an ordinary ftmr airframe TOML, or
// compares the two descriptions of one vehicle rotor by rotor. Library calls: ftmr::import
// (import/px4_params.hpp, sdf_model.hpp, convert.hpp, consistency.hpp); formats, the FRD -> FLU
// conversion and every error: docs/importers.md.
//
//   import-airframe --px4 FILE [--overlay TOML] [--mass KG] [--inertia IXX,IYY,IZZ|9 values]
//                   [--max-thrust-per-rotor N] [--gravity G] [--rotor-drag-coefficient CD]
//                   [--rolling-moment-coefficient CR] [--motor-constant KW] --out vehicle.toml [--name NAME]
//   import-airframe --sdf model.sdf [--model-path DIR]... --out vehicle.toml [--name NAME]
//   import-airframe --px4 FILE --sdf model.sdf [--model-path DIR]... --check [--match number|position]
//                   [--position-tolerance M] [--axis-tolerance DEG] [--thrust-tolerance F]
//                   [--moment-tolerance M] [--drag-tolerance F] [--json]
//                   [--overlay TOML | --rotor-drag-coefficient ... (the PX4 side's rotor drag)]
//
// Flags override the overlay file. The written TOML (atomically) loads with the ordinary loader and
// passes the plausibility gate; its name defaults to the --out file's stem, its source names the
// input file(s). Exit codes: 0 written / consistent, 3 --check found differences beyond tolerance,
// 2 bad input (nothing written), 1 run-time failure.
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

namespace {

constexpr const char* kProg = "import-airframe";
/// --check found at least one difference beyond tolerance.
constexpr int kExitInconsistent = 3;

namespace im = ftmr::import;
using ftmr::io::BadInput;

struct Cli {
  std::string px4, sdf, overlay, out, name;
  std::vector<std::string> model_path;
  double mass = NAN, max_thrust = NAN, gravity = NAN;
  double drag_coefficient = NAN, rolling_moment_coefficient = NAN, motor_constant = NAN;  ///< rotor drag, every rotor
  bool drag_given = false, rolling_given = false, motor_given = false;  ///< the flag was given (a NaN value too)
  std::vector<double> inertia;
  bool check = false, json_out = false;
  std::string match = "number";
  double position_tolerance = 0.01, axis_tolerance_deg = 1.0, thrust_tolerance = 0.02, moment_tolerance = 0.002;
  double drag_tolerance = 0.01;
  bool body_flags() const { return !std::isnan(mass) || !inertia.empty() || !std::isnan(max_thrust) || !std::isnan(gravity); }
  bool drag_flags() const { return drag_given || rolling_given || motor_given; }
};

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
  try {
    return im::load_sdf_model(c.sdf, o);
  } catch (const im::ImportError& e) {
    throw BadInput(std::string("--sdf: ") + e.what());
  }
}

im::Px4Geometry load_px4(const Cli& c) {
  try {
    return im::load_px4_params(c.px4);
  } catch (const im::ImportError& e) {
    throw BadInput(std::string("--px4: ") + e.what());
  }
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
  if (!std::isnan(c.mass)) flags.mass = c.mass;
  if (!std::isnan(c.max_thrust)) flags.max_thrust_per_rotor = c.max_thrust;
  if (!std::isnan(c.gravity)) {
    if (!(std::isfinite(c.gravity) && c.gravity > 0)) throw BadInput("--gravity: expected a finite number > 0 m/s^2");
    flags.gravity = c.gravity;
  }
  if (!c.inertia.empty()) flags.inertia = im::inertia_from_values(c.inertia, "--inertia");
  const auto drag = [](bool given, double v, const char* flag, bool positive, const char* unit) -> std::optional<double> {
    if (!given) return std::nullopt;
    if (!(std::isfinite(v) && (positive ? v > 0 : v >= 0)))
      throw BadInput(std::string(flag) + ": expected a finite number " + (positive ? "> 0 " : ">= 0 ") + unit + ", got " +
                     ftmr::format_shortest(v));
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

int write_airframe(const Cli& c, const ftmr::Airframe& a) {
  // The text must read back through the ordinary loader (and its plausibility gate) before it is
  // written: what this CLI writes, every other CLI accepts.
  const std::string text = ftmr::format_airframe(a);
  try {
    (void)ftmr::parse_airframe(text, c.out);
  } catch (const ftmr::AirframeError& e) {
    throw BadInput(std::string("imported airframe does not load: ") + e.what());
  }
  for (const std::string& w : ftmr::check_plausibility(a).warnings) std::cerr << "warning: " << c.out << ": " << w << "\n";
  ftmr::io::write_file_atomic(c.out, text);
  ftmr::io::write_stdout(ftmr::io::imported_airframe_text(a, c.out));
  return ftmr::io::kExitOk;
}

int run(const Cli& c) {
  const bool px4 = !c.px4.empty(), sdf = !c.sdf.empty();
  const bool overlay_given = !c.overlay.empty() || c.body_flags() || c.drag_flags();
  if (!px4 && !sdf) throw BadInput("give --px4 FILE or --sdf FILE (or both with --check)");
  if (c.check) {
    if (!px4 || !sdf) throw BadInput("--check: needs both --px4 FILE and --sdf FILE");
    if (!c.out.empty()) throw BadInput("--out: not with --check (the report goes to stdout; use --json)");
    if (c.body_flags())
      throw BadInput("--check compares rotor geometry and drag only: --mass, --inertia, --max-thrust-per-rotor, --gravity do not apply");
    im::ConsistencyOptions o;
    if (c.match == "number") {
      o.matching = im::RotorMatching::kByNumber;
    } else if (c.match == "position") {
      o.matching = im::RotorMatching::kByPosition;
    } else {
      throw BadInput("--match: expected number or position, got \"" + c.match + "\"");
    }
    const auto positive = [](double v, const char* flag) {
      if (!(std::isfinite(v) && v > 0)) throw BadInput(std::string(flag) + ": expected a finite number > 0, got " + std::to_string(v));
      return v;
    };
    o.position_tolerance_m = positive(c.position_tolerance, "--position-tolerance");
    o.axis_tolerance_rad = ftmr::deg_to_rad(positive(c.axis_tolerance_deg, "--axis-tolerance"));
    o.thrust_tolerance = positive(c.thrust_tolerance, "--thrust-tolerance");
    o.moment_ratio_tolerance_m = positive(c.moment_tolerance, "--moment-tolerance");
    o.drag_tolerance = positive(c.drag_tolerance, "--drag-tolerance");
    // The PX4 side's rotor drag, if any, from --overlay and the drag flags (its mass, inertia and
    // thrust are not compared: the SDF's are the only ones).
    const im::VehicleOverlay overlay = px4_overlay(c);
    if (overlay.mass || overlay.inertia || overlay.max_thrust_per_rotor || overlay.gravity)
      std::cerr << "note: --check: only the rotor drag of " << c.overlay << " is compared (not its mass, inertia, thrust, gravity)\n";
    const im::Px4Geometry g = load_px4(c);
    const im::SdfModel m = load_sdf(c);
    const im::ConsistencyReport rep = im::compare_rotors(im::rotors_from_px4(g, overlay), im::rotors_from_sdf(m), o);
    const ftmr::io::ComparedSide a{"PX4 parameters", c.px4}, b{"Gazebo " + m.format + " model " + m.model_name, c.sdf};
    ftmr::io::write_stdout(c.json_out ? ftmr::io::consistency_json(rep, a, b) : ftmr::io::consistency_text(rep, a, b));
    return rep.consistent() ? ftmr::io::kExitOk : kExitInconsistent;
  }
  if (px4 && sdf) throw BadInput("--px4 and --sdf together need --check (import one description at a time)");
  if (c.out.empty()) throw BadInput("--out: required (the airframe TOML to write)");
  if (c.json_out) throw BadInput("--json: only with --check");
  if (px4) {
    im::VehicleOverlay file_overlay;
    const im::VehicleOverlay overlay = px4_overlay(c, &file_overlay);
    const im::Px4Geometry g = load_px4(c);
    im::AirframeLabel label;
    label.name = stem_name(c);
    const std::string fmt_name = g.format == "qgc" ? "QGroundControl .params" : g.format == "mission_planner" ? "Mission Planner NAME,VALUE" : "PX4 airframe script";
    const std::string given = std::string("mass, inertia, thrust") + (file_overlay.has_rotor_drag() ? ", rotor drag" : "");
    label.source = "PX4 control-allocation parameters " + c.px4 + " (" + fmt_name + "), imported by import-airframe" +
                   (c.overlay.empty() ? std::string() : "; " + given + " from " + c.overlay);
    std::string notes = "Imported from PX4 parameters (body FRD) by import-airframe: position (PX, -PY, -PZ), axis (AX, -AY, -AZ), "
                        "spin ccw where KM > 0, moment_ratio |KM|, command_max = max_thrust_per_rotor * CT / max CT "
                        "(docs/importers.md).";
    std::string what = given;
    what[0] = 'M';
    notes += overlay.source.empty() ? " " + what + " given by flags." : " " + what + ": " + overlay.source + ".";
    if (c.drag_flags()) {
      notes += " Rotor drag given by flags (every rotor):";
      const std::tuple<const char*, bool, double> flag[] = {
          {"--rotor-drag-coefficient", c.drag_given, c.drag_coefficient},
          {"--rolling-moment-coefficient", c.rolling_given, c.rolling_moment_coefficient},
          {"--motor-constant", c.motor_given, c.motor_constant}};
      for (const auto& [name, set, v] : flag)
        if (set) notes += std::string(" ") + name + " " + ftmr::format_shortest(v) + ";";
      notes.back() = '.';
    }
    if (!g.defaulted.empty()) {
      notes += " PX4 defaults used for:";
      for (const std::string& d : g.defaulted) notes += " " + d + ";";
      notes.back() = '.';
    }
    label.notes = notes;
    const ftmr::Airframe a = im::airframe_from_px4(g, overlay, label);
    if (!g.defaulted.empty()) {
      std::cerr << "note: " << c.px4 << ": not in the file, PX4's default used:";
      for (const std::string& d : g.defaulted) std::cerr << " " << d << (&d == &g.defaulted.back() ? "\n" : ",");
    }
    if (g.ignored_rotor_parameters > 0)
      std::cerr << "note: " << c.px4 << ": " << g.ignored_rotor_parameters
                << " parameter(s) of rotors at or above CA_ROTOR_COUNT ignored\n";
    return write_airframe(c, a);
  }
  if (overlay_given)
    throw BadInput("--overlay, --mass, --inertia, --max-thrust-per-rotor, --gravity, --rotor-drag-coefficient, "
                   "--rolling-moment-coefficient, --motor-constant apply to --px4 only (an SDF model carries them)");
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

int main(int argc, char** argv) {
  CLI::App app{
      "Import a vehicle: PX4 control-allocation parameters (--px4) or a Gazebo SDF/URDF model (--sdf) -> an "
      "ftmr airframe TOML (--out), or compare the two rotor by rotor (--check). Rotors are 1-based in the "
      "output (rotor k = CA_ROTOR{k-1} = motorNumber k-1). Exit: 0 ok/consistent, 3 inconsistent, 2 bad input, "
      "1 run-time failure."};
  Cli c;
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
  app.add_option("--out", c.out, "airframe TOML to write (atomically)");
  app.add_option("--name", c.name, "airframe name (default: the --out file's stem)");
  app.add_flag("--check", c.check, "compare --px4 with --sdf rotor by rotor");
  app.add_option("--match", c.match, "--check: pair rotors by number or by position")->capture_default_str();
  app.add_option("--position-tolerance", c.position_tolerance, "--check: position difference allowed [m]")->capture_default_str();
  app.add_option("--axis-tolerance", c.axis_tolerance_deg, "--check: axis angle allowed [deg]")->capture_default_str();
  app.add_option("--thrust-tolerance", c.thrust_tolerance, "--check: relative-thrust difference allowed")->capture_default_str();
  app.add_option("--moment-tolerance", c.moment_tolerance, "--check: moment-ratio difference allowed [m]")->capture_default_str();
  app.add_option("--drag-tolerance", c.drag_tolerance, "--check: relative difference of each rotor drag constant allowed")
      ->capture_default_str();
  app.add_flag("--json", c.json_out, "--check: print one JSON object");
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  c.drag_given = app.count("--rotor-drag-coefficient") > 0;
  c.rolling_given = app.count("--rolling-moment-coefficient") > 0;
  c.motor_given = app.count("--motor-constant") > 0;
  return ftmr::io::run_cli(kProg, [&] { return run(c); });
}
