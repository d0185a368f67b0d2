// import-airframe end to end (apps/import-airframe.cpp, docs/importers.md): bad input exits 2 with
// the file/line/key/condition and writes nothing; an import loads with the ordinary loader and
// passes the plausibility gate; --check exits 3 on the published x500 pair (the documented
// "inconsistent" code) and 0 when the tolerances cover the differences; the shipped presets are
// what the importer makes of the shipped data.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ftmr/core/airframe_io.hpp"
#include "run_process.hpp"

namespace fs = std::filesystem;
using ftmr::test::RunResult;

namespace {

fs::path scratch(const std::string& name) { return ftmr::test::scratch_dir("import_cli", name); }

/// Runs import-airframe without a shell (tests/support/run_process.hpp); stdout captured, on
/// /dev/full or closed (`stdout_mode` 0, 1, 2).
RunResult run(const std::vector<std::string>& args, int stdout_mode = 0) {
  ftmr::test::RunOptions o;
  o.stdout_mode = stdout_mode == 1 ? ftmr::test::Stdout::kDevFull
                  : stdout_mode == 2 ? ftmr::test::Stdout::kClosed
                                     : ftmr::test::Stdout::kCapture;
  return ftmr::test::run_process(FTMR_IMPORT_AIRFRAME_EXE, args, o);
}

const std::string kV = std::string(FTMR_DATA_DIR) + "/vehicles/x500/";
const std::string kScript = kV + "4001_gz_x500", kParams = kV + "x500.params", kOverlay = kV + "px4_overlay.toml";
const std::string kSdfFile = kV + "models/x500/model.sdf", kModels = kV + "models";
const std::string kBadSdf = std::string(FTMR_SOURCE_DIR) + "/tests/import/data/sdf/";
const std::string kUp = std::string(FTMR_SOURCE_DIR) + "/tests/import/data/upstream/";  // README.md there: sources

}  // namespace

TEST_CASE("import-airframe: bad input exits 2 naming file, line, key and condition, writes nothing", "[apps][import]") {
  const fs::path out = scratch("import_out_stays_empty");
  const std::string o = (out / "v.toml").string();
  const fs::path bad = scratch("import_bad_inputs");
  const auto file = [&](const std::string& name, const std::string& text) {
    std::ofstream(bad / name) << text;
    return (bad / name).string();
  };
  const std::string gap = file("gap.params", "CA_ROTOR_COUNT,4\nCA_ROTOR0_PX,1\nCA_ROTOR1_PX,-1\nCA_ROTOR3_PY,1\n");
  const std::string dup = file("dup.params", "CA_ROTOR_COUNT,4\nCA_ROTOR0_PX,1\nCA_ROTOR0_PX,2\n");
  const std::string unknown = file("unknown.params", "CA_ROTOR_COUNT,4\nCA_ROTOR0_PXX,1\n");
  const std::string zero_axis = file("axis.params", "CA_ROTOR_COUNT,1\nCA_ROTOR0_AZ,0\n");
  const std::string tilt = file("tilt.params", "CA_ROTOR_COUNT,1\nCA_ROTOR0_TILT,1\n");
  const std::string bad_overlay = file("overlay.toml", "mass = 2.0\nmas = 1\n");
  const std::string drag_only = file("drag_only.toml",
                                     "mass = 2.0\ninertia = [0.02, 0.02, 0.04]\nmax_thrust_per_rotor = 8.54858\n"
                                     "[rotor_default]\ndrag_coefficient = 8.06428e-05\n");
  const std::string negative_drag = file("negative_drag.toml", "[rotor_default]\n\nrolling_moment_coefficient = -1e-06\n");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--no-such-flag"}, "no-such-flag"},
      {{"--out", o}, "give --px4 FILE or --sdf FILE"},
      {{"--px4", kScript}, "--out: required"},
      {{"--px4", kScript, "--overlay", kOverlay, "--mass", "-1", "--out", o}, "mass (--mass): expected a finite value > 0 kg"},
      {{"--px4", kScript, "--mass", "2", "--inertia", "0.02,0.02,0.04", "--out", o}, "max_thrust_per_rotor: required"},
      {{"--px4", kScript, "--inertia", "0.02,0.02,0.04", "--max-thrust-per-rotor", "8", "--out", o}, "mass: required"},
      {{"--px4", kScript, "--mass", "2", "--max-thrust-per-rotor", "8", "--out", o}, "inertia: required"},
      {{"--px4", kScript, "--mass", "2", "--inertia", "1,2", "--max-thrust-per-rotor", "8", "--out", o}, "--inertia: expected 3 values"},
      {{"--px4", kScript, "--overlay", bad_overlay, "--out", o}, "--overlay: " + bad_overlay + ":2: mas: unknown key"},
      {{"--px4", kScript, "--overlay", kV + "none.toml", "--out", o}, "none.toml: cannot open for reading"},
      {{"--px4", gap, "--overlay", kOverlay, "--out", o}, "--px4: " + gap + ":1: CA_ROTOR2_*: no parameter of rotor 2"},
      {{"--px4", dup, "--overlay", kOverlay, "--out", o}, dup + ":3: CA_ROTOR0_PX: given twice (first on line 2)"},
      {{"--px4", unknown, "--overlay", kOverlay, "--out", o}, unknown + ":2: CA_ROTOR0_PXX: unknown parameter"},
      {{"--px4", zero_axis, "--overlay", kOverlay, "--out", o}, zero_axis + ":2: CA_ROTOR0_AX/AY/AZ: thrust axis must be non-zero"},
      {{"--px4", tilt, "--overlay", kOverlay, "--out", o}, tilt + ":2: CA_ROTOR0_TILT: refers to tilt servo 1, which the file does not define"},
      {{"--sdf", kSdfFile, "--out", o}, "--sdf: " + kSdfFile + ": base_link: no link named base_link"},
      {{"--sdf", kSdfFile, "--out", o}, kSdfFile + ":7: include/uri: skipped: cannot resolve \"model://x500_base\""},
      {{"--sdf", kSdfFile, "--model-path", (out / "none").string(), "--out", o}, "--model-path: "},
      {{"--sdf", kBadSdf + "malformed.sdf", "--out", o}, "malformed.sdf:5: XML: malformed"},
      {{"--sdf", kBadSdf + "plugin_without_link.sdf", "--out", o}, "plugin_without_link.sdf:39: plugin/linkName: plugin without its link"},
      {{"--sdf", kBadSdf + "cycle.sdf", "--model-path", kBadSdf + "models", "--out", o}, "include cycle: "},
      {{"--sdf", kSdfFile, "--model-path", kModels, "--mass", "2", "--out", o}, "apply to --px4 only"},
      {{"--px4", kScript, "--sdf", kSdfFile, "--model-path", kModels, "--mass", "2", "--out", o},
       "--px4 with --sdf (merge): geometry, mass, inertia, thrust and rotor drag come from the model"},
      // A normalised geometry (every rotor at hypot(PX, PY) = 1) is refused until scaled.
      {{"--px4", kUp + "px4/10044_sihsim_hex", "--mass", "1", "--inertia", "0.025,0.025,0.03", "--max-thrust-per-rotor", "5", "--out", o},
       "the rotor geometry looks normalised, not in metres: every rotor is at hypot(PX, PY) = 1"},
      {{"--px4", kUp + "px4/10044_sihsim_hex", "--mass", "1", "--inertia", "0.025,0.025,0.03", "--max-thrust-per-rotor", "5",
        "--arm-length", "0", "--out", o},
       "--arm-length: expected a finite number > 0 m, got 0"},
      {{"--px4", kScript, "--overlay", kOverlay, "--arm-length", "0.2", "--scale", "2", "--out", o}, "--arm-length and --scale: give one of them"},
      {{"--sdf", kSdfFile, "--model-path", kModels, "--scale", "2", "--out", o}, "apply to --px4 only"},
      {{"--sdf", kUp + "classic/iris/iris.sdf.jinja", "--out", o}, "iris.sdf.jinja: file: a Jinja template"},
      {{"--px4", kUp + "px4/1042_gazebo-classic_tiltrotor", "--overlay", kOverlay, "--out", o}, "CA_ROTOR0_TILT: tilt servo 1: tilting rotors are not supported"},
      {{"--sdf", kUp + "gz/tiltrotor/model.sdf", "--out", o}, "joint motor_0_joint: tilting rotor"},
      {{"--px4", kScript, "--check"}, "--check: needs both"},
      {{"--px4", kScript, "--sdf", kSdfFile, "--model-path", kModels, "--check", "--out", o}, "--out: not with --check"},
      {{"--px4", kScript, "--sdf", kSdfFile, "--model-path", kModels, "--check", "--match", "name"}, "--match: expected number or position"},
      {{"--px4", kScript, "--sdf", kSdfFile, "--model-path", kModels, "--check", "--position-tolerance", "0"}, "--position-tolerance: expected"},
      {{"--px4", kScript, "--sdf", kSdfFile, "--model-path", kModels, "--check", "--axis-tolerance", "nan"}, "--axis-tolerance"},
      {{"--px4", kScript, "--overlay", kOverlay, "--out", "/dev/full"}, "/dev/full: exists and is not a regular file"},
      // Rotor drag (docs/importers.md "Rotor drag"): a drag term needs a motor constant; values checked.
      {{"--px4", kScript, "--overlay", drag_only, "--out", o},
       "CA_ROTOR0: motor_constant: required (> 0 N s^2/rad^2) with a drag term (drag_coefficient = 8.06428e-05)"},
      {{"--px4", kScript, "--overlay", drag_only, "--out", o}, "of the --overlay file (" + drag_only + ")"},
      {{"--px4", kScript, "--mass", "2", "--inertia", "0.02,0.02,0.04", "--max-thrust-per-rotor", "8", "--rotor-drag-coefficient",
        "1e-4", "--out", o},
       "CA_ROTOR0: motor_constant: required"},
      {{"--px4", kScript, "--overlay", kOverlay, "--rotor-drag-coefficient", "-1e-4", "--out", o},
       "--rotor-drag-coefficient: expected a finite number >= 0 N s/m per rad/s, got -0.0001"},
      {{"--px4", kScript, "--overlay", kOverlay, "--rolling-moment-coefficient", "nan", "--out", o},
       "--rolling-moment-coefficient: expected a finite number >= 0 N s per rad/s, got nan"},
      {{"--px4", kScript, "--overlay", kOverlay, "--motor-constant", "0", "--out", o},
       "--motor-constant: expected a finite number > 0 N s^2/rad^2, got 0"},
      {{"--px4", kScript, "--overlay", negative_drag, "--out", o},
       "--overlay: " + negative_drag + ":3: rotor_default.rolling_moment_coefficient: must be >= 0 N s per rad/s, got -1e-06"},
      {{"--sdf", kSdfFile, "--model-path", kModels, "--motor-constant", "8.54858e-06", "--out", o}, "apply to --px4 only"},
      {{"--px4", kScript, "--sdf", kSdfFile, "--model-path", kModels, "--check", "--mass", "2"}, "--check compares rotor geometry and drag only"},
      {{"--px4", kScript, "--sdf", kSdfFile, "--model-path", kModels, "--check", "--drag-tolerance", "0"}, "--drag-tolerance: expected"},
  };
  for (const Case& c : cases) {
    std::string line = "import-airframe";
    for (const auto& a : c.args) line += " " + a;
    INFO(line);
    const RunResult r = run(c.args);
    INFO("stderr: " << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(r.err.find("terminate called") == std::string::npos);
    CHECK(fs::is_empty(out));  // nothing written, no temporary left behind
  }
}

TEST_CASE("import-airframe: PX4 and SDF imports load, pass the gate, and name their source", "[apps][import]") {
  const fs::path d = scratch("import_ok");
  struct Import {
    std::vector<std::string> args;
    std::string file, source;
  };
  const std::vector<Import> imports = {
      {{"--px4", kScript, "--overlay", kOverlay}, "px4_script.toml", kScript},
      {{"--px4", kParams, "--mass", "2.0", "--inertia", "0.02166666666666667,0.02166666666666667,0.04000000000000001",
        "--max-thrust-per-rotor", "8.54858"},
       "px4_qgc.toml",
       kParams},
      {{"--sdf", kSdfFile, "--model-path", kModels}, "gz.toml", kSdfFile},
  };
  for (const Import& im : imports) {
    std::vector<std::string> args = im.args;
    args.push_back("--out");
    args.push_back((d / im.file).string());
    const RunResult r = run(args);
    INFO(im.file << "\nstderr: " << r.err);
    REQUIRE(r.code == 0);
    CHECK(r.out.find("wrote " + (d / im.file).string()) != std::string::npos);
    const ftmr::Airframe a = ftmr::load_airframe((d / im.file).string());
    CHECK(a.name == fs::path(im.file).stem().string());  // default name: the --out stem
    CHECK(a.source.find(im.source) != std::string::npos);
    CHECK(ftmr::check_plausibility(a).warnings.empty());
    CHECK(a.num_rotors() == 4);
    CHECK(a.body.mass == 2.0);
    // x500 spins (README table): rotors 1, 2 ccw, 3, 4 cw, from KM signs and turningDirection alike.
    CHECK(a.rotors[0].spin == ftmr::Spin::kCCW);
    CHECK(a.rotors[3].spin == ftmr::Spin::kCW);
  }
  // The QGC export and the airframe script describe the same rotors (REAL32 rounding aside).
  const ftmr::Airframe s = ftmr::load_airframe((d / "px4_script.toml").string());
  const ftmr::Airframe q = ftmr::load_airframe((d / "px4_qgc.toml").string());
  for (size_t i = 0; i < 4; ++i) CHECK((s.rotors[i].position_B - q.rotors[i].position_B).norm() < 1e-7);
  // The drag flags give every rotor of a PX4 import the values the flags name (here the x500 SDF's,
  // data/vehicles/x500/README.md); the notes say so.
  const RunResult flagged = run({"--px4", kParams, "--mass", "2.0", "--inertia", "0.02,0.02,0.04", "--max-thrust-per-rotor",
                                 "8.54858", "--rotor-drag-coefficient", "8.06428e-05", "--rolling-moment-coefficient", "1e-06",
                                 "--motor-constant", "8.54858e-06", "--out", (d / "px4_drag.toml").string()});
  INFO(flagged.err);
  REQUIRE(flagged.code == 0);
  CHECK(flagged.out.find("drag c_d 8.06428e-05 N s/m per rad/s, c_roll 1e-06 N s per rad/s, k_w 8.54858e-06 N s^2/rad^2") !=
        std::string::npos);
  const ftmr::Airframe fa = ftmr::load_airframe((d / "px4_drag.toml").string());
  for (const ftmr::Rotor& r : fa.rotors) {
    CHECK(r.drag_coefficient == 8.06428e-05);
    CHECK(r.rolling_moment_coefficient == 1e-06);
    CHECK(r.motor_constant == 8.54858e-06);
  }
  CHECK(fa.notes.find("Rotor drag given by flags (every rotor): --rotor-drag-coefficient 8.06428e-05; "
                      "--rolling-moment-coefficient 1e-06; --motor-constant 8.54858e-06.") != std::string::npos);
  // A flag over the overlay's [rotor_default].
  REQUIRE(run({"--px4", kScript, "--overlay", kOverlay, "--rotor-drag-coefficient", "1e-4", "--out",
               (d / "px4_flag_over_file.toml").string()})
              .code == 0);
  const ftmr::Airframe over = ftmr::load_airframe((d / "px4_flag_over_file.toml").string());
  CHECK(over.rotors[0].drag_coefficient == 1e-4);
  CHECK(over.rotors[0].motor_constant == 8.54858e-06);  // from px4_overlay.toml
  // An SDF whose plugins leave the drag out gets Gazebo's defaults, with a note on stderr and in the notes.
  const RunResult tilted = run({"--sdf", kBadSdf + "tilted.sdf", "--out", (d / "tilted.toml").string()});
  INFO(tilted.err);
  REQUIRE(tilted.code == 0);
  CHECK(tilted.err.find("not in the motor plugins, Gazebo's default used: motorNumber 0 (r0) rotorDragCoefficient = 0.0001,") !=
        std::string::npos);
  const ftmr::Airframe ta = ftmr::load_airframe((d / "tilted.toml").string());
  CHECK(ta.rotors[0].drag_coefficient == 1e-4);  // gz-sim MulticopterMotorModel.cc default
  CHECK(ta.notes.find("Gazebo's default used (as Gazebo does): motorNumber 0 (r0) rotorDragCoefficient = 0.0001;") !=
        std::string::npos);
  // --name, and an existing target is replaced.
  const RunResult named = run({"--sdf", kSdfFile, "--model-path", kModels, "--name", "my_x500", "--out", (d / "gz.toml").string()});
  REQUIRE(named.code == 0);
  CHECK(ftmr::load_airframe((d / "gz.toml").string()).name == "my_x500");
}

TEST_CASE("import-airframe: the x500 presets are what the importer makes of the shipped data", "[apps][import][presets]") {
  const fs::path d = scratch("import_presets");
  REQUIRE(run({"--px4", kScript, "--overlay", kOverlay, "--out", (d / "x500_px4.toml").string()}).code == 0);
  REQUIRE(run({"--sdf", kSdfFile, "--model-path", kModels, "--out", (d / "x500_gz.toml").string()}).code == 0);
  for (const char* name : {"x500_px4.toml", "x500_gz.toml"}) {
    INFO(name);
    const ftmr::Airframe fresh = ftmr::load_airframe((d / name).string());
    const ftmr::Airframe preset = ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + name);
    CHECK(preset.name == fresh.name);
    CHECK(preset.body.mass == fresh.body.mass);
    CHECK(preset.body.inertia == fresh.body.inertia);
    REQUIRE(preset.num_rotors() == fresh.num_rotors());
    for (int i = 0; i < fresh.num_rotors(); ++i) {
      const auto &p = preset.rotors[static_cast<size_t>(i)], &f = fresh.rotors[static_cast<size_t>(i)];
      CHECK(p.position_B == f.position_B);
      CHECK(p.axis_B == f.axis_B);
      CHECK(p.spin == f.spin);
      CHECK(p.moment_ratio == f.moment_ratio);
      CHECK(p.command_max == f.command_max);
      CHECK(p.drag_coefficient == f.drag_coefficient);
      CHECK(p.rolling_moment_coefficient == f.rolling_moment_coefficient);
      CHECK(p.motor_constant == f.motor_constant);
    }
    // source and notes as the importer writes them (the presets were written from the repository
    // root with relative paths: data/vehicles/...).
    std::string source = fresh.source;
    for (size_t at; (at = source.find(FTMR_DATA_DIR)) != std::string::npos;) source.replace(at, std::string(FTMR_DATA_DIR).size(), "data");
    CHECK(preset.source == source);
    CHECK(preset.notes == fresh.notes);
  }
  // Both carry the Gazebo x500's rotor drag (data/vehicles/x500/README.md: rotorDragCoefficient
  // 8.06428e-05, rollingMomentCoefficient 1e-06, motorConstant 8.54858e-06): x500_gz from the SDF,
  // x500_px4 from px4_overlay.toml's [rotor_default].
  for (const char* name : {"x500_px4.toml", "x500_gz.toml"}) {
    INFO(name);
    const ftmr::Airframe preset = ftmr::load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/" + name);
    for (const ftmr::Rotor& r : preset.rotors) {
      CHECK(r.drag_coefficient == 8.06428e-05);
      CHECK(r.rolling_moment_coefficient == 1e-06);
      CHECK(r.motor_constant == 8.54858e-06);
    }
  }
}

TEST_CASE("import-airframe --check: the published x500 pair is inconsistent (exit 3), JSON parses", "[apps][import][check]") {
  const std::vector<std::string> base = {"--px4", kScript, "--sdf", kSdfFile, "--model-path", kModels, "--check"};
  const RunResult text = run(base);
  INFO(text.err);
  CHECK(text.code == 3);
  CHECK(text.out.find("verdict: INCONSISTENT (4 of 4 rotor pairs differ)") != std::string::npos);
  CHECK(text.out.find("rotors matched by number") != std::string::npos);
  std::vector<std::string> json_args = base;
  json_args.push_back("--json");
  const RunResult js = run(json_args);
  CHECK(js.code == 3);
  const auto j = nlohmann::json::parse(js.out);
  CHECK(j.at("consistent") == false);
  CHECK(j.at("matching") == "number");
  REQUIRE(j.at("rotors").size() == 4);
  // Rotor 1: (0.13, -0.22, 0) vs (0.174, -0.174, 0.06): sqrt(0.044^2 + 0.046^2 + 0.06^2) m.
  CHECK(j["rotors"][0].at("position_difference_m").get<double>() == Approx(std::sqrt(0.007652)).epsilon(1e-12));
  CHECK(j["rotors"][0].at("spin_a") == "ccw");
  CHECK(j["rotors"][0].at("rotor_a") == 1);
  // Tolerances wider than every difference (0.0875 m, 0.034 m): consistent, exit 0.
  std::vector<std::string> loose = base;
  for (const char* a : {"--position-tolerance", "0.1", "--moment-tolerance", "0.04", "--match", "position"}) loose.push_back(a);
  const RunResult ok = run(loose);
  CHECK(ok.code == 0);
  CHECK(ok.out.find("verdict: consistent") != std::string::npos);
  CHECK(ok.out.find("rotors matched by position") != std::string::npos);
  // Rotor drag: compared only where both sides have it. Without an overlay PX4 has none.
  CHECK(j.at("drag_compared") == 0);
  CHECK(j["rotors"][0].at("drag_a").is_null());
  CHECK(j["rotors"][0].at("drag_b").at("drag_coefficient").get<double>() == 8.06428e-05);  // the SDF (README)
  std::vector<std::string> with_overlay = json_args;
  with_overlay.push_back("--overlay");
  with_overlay.push_back(kOverlay);
  const RunResult jd = run(with_overlay);
  INFO(jd.err);
  CHECK(jd.code == 3);  // the geometric differences remain
  CHECK(jd.err.find("note: --check: only the rotor drag of " + kOverlay + " is compared") != std::string::npos);
  const auto k = nlohmann::json::parse(jd.out);
  CHECK(k.at("drag_compared") == 4);
  CHECK(k["rotors"][0].at("drag_a").at("motor_constant").get<double>() == 8.54858e-06);  // px4_overlay.toml
  CHECK(k["rotors"][0].at("differences").size() == 2);  // the overlay has the SDF's drag: position, moment ratio only
  CHECK(k.at("tolerances").at("drag_relative").get<double>() == 0.01);
  // A different c_d by flag: reported per rotor (relative difference (1e-4 - 8.06428e-5) / 1e-4 = 0.1936).
  std::vector<std::string> other = base;
  for (const char* a : {"--overlay", kOverlay.c_str(), "--rotor-drag-coefficient", "1e-4"}) other.push_back(a);
  const RunResult td = run(other);
  CHECK(td.code == 3);
  CHECK(td.out.find("rotor drag compared for 4 of 4 rotor pairs") != std::string::npos);
  CHECK(td.out.find("rotor 1 (CA_ROTOR0) vs 1 (motorNumber 0 (rotor_0)): drag coefficient: 0.0001 vs 8.064e-05 N s/m per "
                    "rad/s (relative difference 0.1936 > 0.01)") != std::string::npos);
  // Lost standard output is a run-time failure (exit 1), whatever the verdict.
  for (int mode : {1, 2}) {
    const RunResult lost = run(base, mode);
    CHECK(lost.code == 1);
    CHECK(lost.err.find("standard output: write failed") != std::string::npos);
  }
}

TEST_CASE("import-airframe: a normalised PX4 geometry is scaled by --arm-length, merged with its model, or checked up to a factor",
          "[apps][import][scale]") {
  const fs::path out = scratch("import_scale");
  // 10044_sihsim_hex with --arm-length 0.2: k = 0.2 / 1 (the farthest rotor, (0, 1), at hypot 1);
  // rotor 1 FRD (0.866, 0.5, 0) -> FLU 0.2 (0.866, -0.5, 0) = (0.1732, -0.1, 0).
  const std::string hex = (out / "hex.toml").string();
  const RunResult h = run({"--px4", kUp + "px4/10044_sihsim_hex", "--mass", "1", "--inertia", "0.025,0.025,0.03",
                           "--max-thrust-per-rotor", "5", "--arm-length", "0.2", "--out", hex});
  INFO(h.err);
  REQUIRE(h.code == 0);
  CHECK(h.err.find("note: --px4: positions scaled by 0.2 (--arm-length 0.2 m") != std::string::npos);
  const ftmr::Airframe a = ftmr::load_airframe(hex);
  CHECK(a.rotors[0].position_B.x() == Approx(0.1732).epsilon(1e-12));
  CHECK(a.rotors[0].position_B.y() == Approx(-0.1).epsilon(1e-12));
  CHECK(a.notes.find("the file's geometry is normalised") != std::string::npos);
  // 4016_holybro_px4vision merged with the gz px4vision model: rotor 1 at the model's rotor_0
  // (0.0935, -0.107, 0.03), moment ratio 0.06 (model), spin ccw (PX4: KM default 0.05 > 0).
  const std::string vis = (out / "vision.toml").string();
  const RunResult m = run({"--px4", kUp + "px4/4016_holybro_px4vision", "--sdf", kUp + "gz/px4vision/model.sdf", "--out", vis});
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(m.err.find("note: merge: 5 disagreement(s)") != std::string::npos);
  const ftmr::Airframe v = ftmr::load_airframe(vis);
  CHECK(v.rotors[0].position_B.x() == 0.0935);
  CHECK(v.rotors[0].position_B.y() == -0.107);
  CHECK(v.rotors[0].moment_ratio == 0.06);
  CHECK(v.rotors[0].spin == ftmr::Spin::kCCW);
  // --check: the same up to k = 4 (0.0935 + 0.107) / 8 = 0.10025 (least squares, by symmetry);
  // still INCONSISTENT through the moment ratios (0.05 vs 0.06 m), exit 3.
  const RunResult c = run({"--px4", kUp + "px4/4016_holybro_px4vision", "--sdf", kUp + "gz/px4vision/model.sdf", "--check", "--json"});
  CHECK(c.code == 3);
  const auto j = nlohmann::json::parse(c.out);
  CHECK(j.at("uniform_scale").get<double>() == Approx(0.10025).epsilon(1e-12));
  // Reversible rotors: the classic omnicopter imports with command_min = -30.367612 N (2.50972e-05 * 1100^2).
  const std::string omni = (out / "omni.toml").string();
  const RunResult o = run({"--sdf", kUp + "classic/omnicopter/omnicopter.sdf", "--out", omni});
  INFO(o.err);
  REQUIRE(o.code == 0);
  CHECK(o.err.find("include/uri: skipped: cannot resolve \"model://gps\"") != std::string::npos);
  CHECK(ftmr::load_airframe(omni).rotors[7].command_min == Approx(-30.367612).epsilon(1e-12));
  // hover-after-failure on it: the gz omnicopter has the same rotor poses and constants (both
  // files) but no <reversible>; widening every [0, F] to [-F, F] only enlarges the still-hover LP's
  // feasible set, so the reversible margin is >= the fixed-sign one (an invariant, not a number).
  const std::string fixed = (out / "omni_gz.toml").string();
  REQUIRE(run({"--sdf", kUp + "gz/omnicopter/model.sdf", "--out", fixed}).code == 0);
  const auto hover = [](const std::string& airframe) {
    const RunResult h = ftmr::test::run_process(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", airframe, "--failed", "1", "--json"}, {});
    INFO(h.err);
    REQUIRE(h.code == 0);
    return nlohmann::json::parse(h.out);
  };
  const auto jr = hover(omni), jf = hover(fixed);
  const auto& cr = jr.at("cases").at(0);
  const auto& cf = jf.at("cases").at(0);
  CHECK(cr.at("verdict") == "controllable");
  CHECK(cr.at("controllable").at("fault_tolerant") == true);
  CHECK(cr.at("controllable").at("kernel_margin").is_null());  // every healthy rotor reversible: no LP
  CHECK(cr.at("controllable").at("kernel_margin_reason").get<std::string>().find("every healthy rotor is reversible") !=
        std::string::npos);
  CHECK(cr.at("still_hover").at("margin_N").get<double>() >= cf.at("still_hover").at("margin_N").get<double>());
}
