#pragma once
// The command line of import-airframe (apps/import-airframe.cpp): its flags (CLI11) and what they
// run, in one place so the app's main stays thin. Formats, conversion, errors: docs/importers.md.
//
//   import-airframe --px4 FILE [--overlay TOML] [--mass KG] [--inertia IXX,IYY,IZZ|9 values]
//                   [--max-thrust-per-rotor N] [--gravity G] [--rotor-drag-coefficient CD]
//                   [--rolling-moment-coefficient CR] [--motor-constant KW]
//                   [--arm-length M | --scale K] --out vehicle.toml [--name NAME]
//   import-airframe --sdf model.sdf [--model-path DIR]... --out vehicle.toml [--name NAME]
//   import-airframe --px4 FILE --sdf model.sdf [--model-path DIR]... [--match number|position]
//                   --out vehicle.toml [--name NAME]        (merge: geometry from the model)
//   import-airframe --px4 FILE --sdf model.sdf [--model-path DIR]... --check [--match number|position]
//                   [--position-tolerance M] [--axis-tolerance DEG] [--thrust-tolerance F]
//                   [--moment-tolerance M] [--drag-tolerance F] [--json] [--arm-length M | --scale K]
//                   [--overlay TOML | --rotor-drag-coefficient ... (the PX4 side's rotor drag)]
// Exit codes: 0 written / consistent (also: consistent up to a uniform geometry scale), 3 --check
// found differences beyond tolerance, 2 bad input (nothing written), 1 run-time failure.
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <vector>

namespace ftmr::io {

/// What the flags of import-airframe hold after parsing (NaN: not given).
struct ImportCli {
  std::string px4, sdf, overlay, out, name;
  std::vector<std::string> model_path;
  double mass = NAN, max_thrust = NAN, gravity = NAN;
  bool mass_given = false, max_thrust_given = false, gravity_given = false;  ///< the flag was given (a NaN value too)
  double drag_coefficient = NAN, rolling_moment_coefficient = NAN, motor_constant = NAN;  ///< rotor drag, every rotor
  bool drag_given = false, rolling_given = false, motor_given = false;  ///< the flag was given (a NaN value too)
  std::vector<double> inertia;
  double arm_length = NAN;  ///< --arm-length M: scale the PX4 positions so the farthest rotor is M from the z axis
  double scale = NAN;       ///< --scale K: multiply the PX4 positions by K (1: as written)
  bool arm_given = false, scale_given = false;
  bool check = false, json_out = false;
  std::string match = "number";
  double position_tolerance = 0.01, axis_tolerance_deg = 1.0, thrust_tolerance = 0.02, moment_tolerance = 0.002;
  double drag_tolerance = 0.01;
};

/// Adds every flag of import-airframe to `app`, bound to `c`.
void add_import_flags(CLI::App& app, ImportCli& c);
/// Records which of the flags whose value may be NaN were given (call after parsing).
void note_given_flags(const CLI::App& app, ImportCli& c);

/// Runs what the flags ask. Throws io::BadInput (exit 2) for bad input; returns the exit code.
int run_import(const ImportCli& c);

/// Exit code of --check when a difference is beyond tolerance.
inline constexpr int kExitInconsistent = 3;

}  // namespace ftmr::io
