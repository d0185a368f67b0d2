// import-airframe: bring your own vehicle. Turns PX4 control-allocation parameters (QGC .params,
// Mission Planner NAME,VALUE, or an airframe script's "param set-default" lines) or a Gazebo
// SDF/URDF model with MulticopterMotorModel plugins into an ordinary ftmr airframe TOML, merges
// the two, or compares them rotor by rotor. Flags and what they run: io/import_cli.hpp; formats,
// the FRD -> FLU conversion and every error: docs/importers.md.
// Exit codes: 0 written / consistent, 3 --check found differences beyond tolerance, 2 bad input
// (nothing written), 1 run-time failure.
#include "ftmr/io/cli.hpp"
#include "ftmr/io/import_cli.hpp"

int main(int argc, char** argv) {
  constexpr const char* kProg = "import-airframe";
  CLI::App app{
      "Import a vehicle: PX4 control-allocation parameters (--px4) or a Gazebo SDF/URDF model (--sdf) -> an "
      "ftmr airframe TOML (--out); both: merged (geometry from the model), or compared rotor by rotor (--check). "
      "Rotors are 1-based in the output (rotor k = CA_ROTOR{k-1} = motorNumber k-1). Exit: 0 ok/consistent, "
      "3 inconsistent, 2 bad input, 1 run-time failure."};
  ftmr::io::ImportCli c;
  ftmr::io::add_import_flags(app, c);
  if (auto rc = ftmr::io::parse_command_line(app, argc, argv, kProg)) return *rc;
  ftmr::io::note_given_flags(app, c);
  return ftmr::io::run_cli(kProg, [&] { return ftmr::io::run_import(c); });
}
