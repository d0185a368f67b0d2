// Tests of the TOML airframe loader (core/airframe_io.hpp): shipped presets, a corpus of malformed
// files (one violated condition each), and format details.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "ftmr/core/airframe_io.hpp"

namespace fs = std::filesystem;
using namespace ftmr;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// 1-based line of the first occurrence of `marker` in `text` (0 if absent).
int line_of(const std::string& text, const std::string& marker) {
  const auto pos = text.find(marker);
  if (pos == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

std::string load_error(const std::string& path) {
  try {
    (void)load_airframe(path);
  } catch (const AirframeError& e) {
    return e.what();
  }
  return "";
}

const std::string kMinimal = R"(name = "t"
source = "test"
[body]
mass = 2
inertia = [[0.01, 0.0, 0.001], [0.0, 0.02, 0.0], [0.001, 0.0, 0.03]]
[rotor_default]
thrust_coefficient = 1.5
moment_ratio = 0.02
command_min = 0
command_max = 10
[[rotors]]
position = [0.2, 0.0, 0.0]
axis = [0.0, 0.0, 2.0]
spin = "cw"
[[rotors]]
position = [0.0, 0.2, 0.0]
axis = [1.0, 0.0, 1.0]
spin = "ccw"
thrust_coefficient = 3.0
command_max = 4.0
[[rotors]]
position = [-0.2, 0.0, 0.0]
spin = "cw"
[[rotors]]
position = [0.0, -0.2, 0.0]
spin = "ccw"
moment_ratio = 0.05
command_min = -1
)";

}  // namespace

TEST_CASE("every shipped preset loads and passes IsValid", "[airframe_io][presets]") {
  const fs::path dir = fs::path(FTMR_DATA_DIR) / "airframes";
  int count = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    ++count;
    INFO(e.path().string());
    Airframe a;
    REQUIRE_NOTHROW(a = load_airframe(e.path().string()));
    std::string why;
    CHECK(IsValid(a, &why));
    CHECK(why.empty());
    // Convention of the data folder: name = file stem; source and notes are mandatory there.
    CHECK(a.name == e.path().stem().string());
    CHECK(!a.source.empty());
    CHECK(!a.notes.empty());
  }
  // 2 paper presets + the X variant of Table 1 (quadrotor_paper_x) + 5 vehicles (crazyflie2x,
  // px4_iris, rotors_hummingbird, rotors_firefly, mrs_f450) + the two x500 imports (x500_px4,
  // x500_gz; data/vehicles/x500/README.md).
  CHECK(count >= 10);
}

TEST_CASE("quadrotor preset holds Nam et al. Table 1", "[airframe_io][presets]") {
  const Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml");
  // Table 1: m, g, I_x, I_y, I_z, b, k_t, k_r; F_max = m g (authors' code; Table 1 prints 12.58).
  CHECK(a.body.mass == 1.282);
  CHECK(a.body.gravity == 9.81);
  CHECK(a.body.inertia == Vec3(4.856e-3, 4.856e-3, 8.801e-3).asDiagonal().toDenseMatrix());
  CHECK(a.body.drag_translational == 0.5);
  CHECK(a.body.drag_yaw == 0.02);
  REQUIRE(a.num_rotors() == 4);
  for (const Rotor& r : a.rotors) {
    CHECK(r.moment_ratio == 6.6e-3);
    CHECK(r.command_max == Approx(1.282 * 9.81).epsilon(1e-15));
    CHECK(std::abs(r.command_max - 12.58) < 0.005);  // rounds to the printed 12.58
    CHECK(r.position_B.norm() == Approx(0.1));        // l = 0.1
  }
}

TEST_CASE("quadrotor_paper_x holds the same Table 1 parameters as the + preset", "[airframe_io][presets]") {
  // Only the rotor positions may differ (file header); geometry: effectiveness_test.cpp.
  const std::string dir = std::string(FTMR_DATA_DIR) + "/airframes/";
  const Airframe x = load_airframe(dir + "quadrotor_paper_x.toml");
  const Airframe p = load_airframe(dir + "quadrotor_paper.toml");
  CHECK(x.body.mass == p.body.mass);
  CHECK(x.body.gravity == p.body.gravity);
  CHECK(x.body.inertia == p.body.inertia);
  CHECK(x.body.drag_translational == p.body.drag_translational);
  CHECK(x.body.drag_yaw == p.body.drag_yaw);
  REQUIRE(x.num_rotors() == 4);
  for (int i = 0; i < 4; ++i) {
    const Rotor &rx = x.rotors[static_cast<size_t>(i)], &rp = p.rotors[static_cast<size_t>(i)];
    CHECK(rx.axis_B == rp.axis_B);
    CHECK(rx.spin == rp.spin);
    CHECK(rx.thrust_coefficient == rp.thrust_coefficient);
    CHECK(rx.moment_ratio == rp.moment_ratio);
    CHECK(rx.command_min == rp.command_min);
    CHECK(rx.command_max == rp.command_max);
    CHECK(rx.position_B.norm() == Approx(0.1).epsilon(1e-15));  // l = 0.1 m (Table 1)
  }
}

TEST_CASE("hexacopter preset holds Giribet et al. Table I", "[airframe_io][presets]") {
  const Airframe a = load_airframe(std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml");
  CHECK(a.body.mass == 1.4);
  CHECK(a.body.inertia.diagonal() == Vec3(0.06, 0.06, 0.12));
  REQUIRE(a.num_rotors() == 6);
  for (int i = 0; i < 6; ++i) {
    const Rotor& r = a.rotors[static_cast<size_t>(i)];
    const double alpha = i * M_PI / 3;  // alpha_i = (i-1) pi/3, Sec. III-A
    CHECK((r.position_B - 0.275 * Vec3(std::cos(alpha), std::sin(alpha), 0)).norm() < 1e-15);
    CHECK(r.thrust_coefficient == 0.0667);                                       // k_f
    CHECK(r.thrust_coefficient * r.moment_ratio == Approx(0.0346).epsilon(1e-15));  // k_t
    CHECK(r.spin == (i % 2 == 0 ? Spin::kCW : Spin::kCCW));  // J = diag(+1,-1,...), eq. (2)
  }
}

TEST_CASE("malformed airframe corpus: each file is rejected with file, key, line and condition",
          "[airframe_io][bad]") {
  struct Expect {
    std::string key;        // key path that must appear in the message
    std::string condition;  // text of the violated condition
    std::string marker;     // the message's line is the first line containing this text
  };
  // Each file differs from tests/core/good_control.toml by one defect (generated from it).
  const std::map<std::string, Expect> expected = {
      {"negative_mass.toml", {"body.mass", "must be > 0", "mass = -1.0"}},
      {"zero_mass.toml", {"body.mass", "must be > 0", "mass = 0"}},
      {"nan_mass.toml", {"body.mass", "finite", "mass = nan"}},
      {"wrong_type_mass.toml", {"body.mass", "expected a number, got string", "mass = \"1.0\""}},
      {"missing_mass.toml", {"body.mass", "required key is missing", "[body]"}},
      {"non_spd_inertia_diag.toml", {"body.inertia", "positive definite", "inertia ="}},
      {"non_spd_inertia_3x3.toml", {"body.inertia", "positive definite", "inertia ="}},
      {"asymmetric_inertia.toml", {"body.inertia", "must be symmetric", "inertia ="}},
      {"inertia_two_elements.toml", {"body.inertia", "array of 3 elements, got 2", "inertia ="}},
      {"inf_inertia.toml", {"body.inertia[1]", "finite", "inertia ="}},
      {"zero_axis.toml", {"rotors[0].axis", "must be non-zero", "axis = [0.0, 0.0, 0.0]"}},
      {"command_min_equals_max.toml", {"rotors[0].command_min", "command_min < command_max", "command_min ="}},
      {"command_min_above_max.toml", {"rotors[0].command_min", "command_min < command_max", "command_min ="}},
      {"bad_spin.toml", {"rotors[0].spin", "expected \"cw\" or \"ccw\", got \"clockwise\"", "spin = \"clockwise\""}},
      {"three_rotors.toml", {"rotors", "at least 4 rotors required, got 3", "[[rotors]]"}},
      {"thirteen_rotors.toml", {"rotors", "at most 12 rotors supported, got 13", "[[rotors]]"}},
      {"zero_thrust_coefficient.toml", {"rotor_default.thrust_coefficient", "must be > 0", "thrust_coefficient ="}},
      {"negative_moment_ratio.toml", {"rotor_default.moment_ratio", "must be >= 0", "moment_ratio ="}},
      {"unknown_key_top.toml", {"colour", "unknown key", "colour ="}},
      {"unknown_key_body.toml", {"body.massive", "unknown key", "massive ="}},
      {"unknown_key_rotor.toml", {"rotors[3].propeller", "unknown key", "propeller ="}},
      {"missing_command_max.toml", {"rotors[0].command_max", "required key is missing", "[[rotors]]"}},
      {"wrong_type_position.toml", {"rotors[0].position", "expected an array, got float", "position = 0.2"}},
      {"missing_name.toml", {"name", "required key is missing", ""}},
      {"syntax_error.toml", {"TOML syntax error", "", ""}},
      // Plausibility gate (core/airframe.hpp check_plausibility): valid numbers, meaningless model.
      {"implausible_tiny_mass.toml", {"body.mass", "outside the plausible range [0.001, 10000] kg", ""}},
      {"implausible_tiny_inertia.toml", {"body.inertia", "outside the plausible range [1e-09, 100000] kg m^2", ""}},
      {"implausible_moment_ratio.toml", {"rotors[0].moment_ratio", "outside the plausible range [0, 10] m", ""}},
      {"implausible_duplicated_rotor.toml", {"rotors[1].position", "same as rotors[0] (within 1 mm): duplicated rotor", ""}},
      {"implausible_all_axes_down.toml", {"rotors", "no rotor has an upward thrust component", ""}},
  };
  const fs::path dir = fs::path(FTMR_TEST_DIR) / "bad_airframes";
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    const std::string name = e.path().filename().string();
    INFO(name);
    const auto it = expected.find(name);
    REQUIRE(it != expected.end());  // every corpus file has a stated expectation
    const std::string path = e.path().string();
    const std::string msg = load_error(path);
    INFO(msg);
    REQUIRE(!msg.empty());                               // AirframeError was thrown
    CHECK(msg.rfind(path, 0) == 0);                      // names the file (first)
    CHECK(msg.find(": " + it->second.key) != std::string::npos);
    CHECK(msg.find(it->second.condition) != std::string::npos);
    if (!it->second.marker.empty()) {
      const int line = line_of(read_text(e.path()), it->second.marker);
      REQUIRE(line > 0);
      CHECK(msg.rfind(path + ":" + std::to_string(line) + ":", 0) == 0);
    }
  }
  CHECK(files == static_cast<int>(expected.size()));
  CHECK(files >= 12);
}

TEST_CASE("syntax errors report line and column", "[airframe_io][bad]") {
  // syntax_error.toml: the array opened on line 6 is never closed; toml++ detects it on the
  // following non-empty line (8, "[rotor_default]"), column 1.
  const std::string path = std::string(FTMR_TEST_DIR) + "/bad_airframes/syntax_error.toml";
  const std::string msg = load_error(path);
  INFO(msg);
  CHECK(msg.rfind(path + ":8:1: TOML syntax error", 0) == 0);
}

TEST_CASE("control file of the corpus loads", "[airframe_io]") {
  // good_control.toml is negative_mass.toml with mass = 1.0: the corpus defects are isolated.
  const Airframe a = load_airframe(std::string(FTMR_TEST_DIR) + "/good_control.toml");
  CHECK(a.num_rotors() == 4);
  CHECK(a.body.mass == 1.0);
}

TEST_CASE("format details: 3x3 inertia, axis normalisation, overrides, integers", "[airframe_io]") {
  const Airframe a = parse_airframe(kMinimal, "minimal.toml");
  Mat3 I;
  I << 0.01, 0.0, 0.001, 0.0, 0.02, 0.0, 0.001, 0.0, 0.03;
  CHECK(a.body.inertia == I);
  CHECK(a.body.mass == 2.0);       // integer accepted for a number
  CHECK(a.body.gravity == 9.81);   // documented default
  CHECK(a.body.drag_yaw == 0.0);   // documented default
  CHECK(a.rotors[0].axis_B == Vec3(0, 0, 1));  // [0,0,2] normalised
  CHECK((a.rotors[1].axis_B - Vec3(1, 0, 1) / std::sqrt(2.0)).norm() < 1e-15);
  CHECK(a.rotors[2].axis_B == Vec3(0, 0, 1));  // default axis +z
  CHECK(a.rotors[0].thrust_coefficient == 1.5);  // from [rotor_default]
  CHECK(a.rotors[1].thrust_coefficient == 3.0);  // per-rotor override
  CHECK(a.rotors[1].command_max == 4.0);
  CHECK(a.rotors[1].moment_ratio == 0.02);
  CHECK(a.rotors[1].spin == Spin::kCCW);
  // The other two rotor_default keys overridden in rotors[3] only; the rest keep the defaults.
  CHECK(a.rotors[3].moment_ratio == 0.05);
  CHECK(a.rotors[3].command_min == -1.0);
  CHECK(a.rotors[3].command_max == 10.0);
  CHECK(a.rotors[3].thrust_coefficient == 1.5);
  for (int i = 0; i < 3; ++i) {
    CHECK(a.rotors[static_cast<size_t>(i)].moment_ratio == 0.02);
    CHECK(a.rotors[static_cast<size_t>(i)].command_min == 0.0);
  }
  CHECK(a.rotors[0].command_max == 10.0);
}

TEST_CASE("a per-rotor override is checked against the defaults it combines with", "[airframe_io][bad]") {
  // command_min = 12 in rotors[2] with command_max = 10 from [rotor_default]: 12 >= 10 violates
  // command_min < command_max; the message names the rotor key and the line of the override.
  std::string text = kMinimal;
  const std::string marker = "position = [-0.2, 0.0, 0.0]\nspin = \"cw\"\n";
  const auto pos = text.find(marker);
  REQUIRE(pos != std::string::npos);
  text.insert(pos + marker.size(), "command_min = 12\n");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos + marker.size()), '\n'));
  try {
    (void)parse_airframe(text, "override.toml");
    FAIL("no exception");
  } catch (const AirframeError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).rfind("override.toml:" + std::to_string(line) +
                                          ": rotors[2].command_min: command_min < command_max required, got 12 >= 10",
                                      0) == 0);
  }
}

TEST_CASE("parse_airframe names the source and rejects a non-table rotor", "[airframe_io][bad]") {
  std::string text = kMinimal;
  text += "rotors_extra = 1\n";  // lands inside the last [[rotors]] table -> unknown key there
  try {
    (void)parse_airframe(text, "mem.toml");
    FAIL("no exception");
  } catch (const AirframeError& e) {
    const std::string msg = e.what();
    CHECK(msg.rfind("mem.toml:", 0) == 0);
    CHECK(msg.find("rotors[3].rotors_extra: unknown key") != std::string::npos);
  }
  const std::string inline_bad = R"(name = "t"
source = "s"
rotors = [1, 2, 3, 4]
[body]
mass = 1
inertia = [1, 1, 1]
)";
  try {
    (void)parse_airframe(inline_bad, "inline.toml");
    FAIL("no exception");
  } catch (const AirframeError& e) {
    CHECK(std::string(e.what()).find("inline.toml:3: rotors[0]: expected a table, got integer") !=
          std::string::npos);
  }
}

TEST_CASE("unreadable file is an AirframeError naming the path", "[airframe_io][bad]") {
  const std::string path = std::string(FTMR_TEST_DIR) + "/does_not_exist.toml";
  const std::string msg = load_error(path);
  CHECK(msg.rfind(path + ": cannot open", 0) == 0);
}

TEST_CASE("IsValid(airframe) names the field and the offending value", "[airframe]") {
  // Code-built airframes bypass the loader; IsValid is their gate (airframe.hpp).
  Airframe a = parse_airframe(kMinimal, "minimal.toml");
  std::string why;
  REQUIRE(IsValid(a, &why));
  Airframe b = a;
  b.body.mass = -2;
  CHECK_FALSE(IsValid(b, &why));
  CHECK(why == "body.mass: must be finite and > 0, got -2");
  b = a;
  b.rotors[2].axis_B = Vec3(0, 0, 2);
  CHECK_FALSE(IsValid(b, &why));
  CHECK(why == "rotors[2].axis: must be a unit vector, got norm 2");
  b = a;
  b.rotors.pop_back();
  CHECK_FALSE(IsValid(b, &why));
  CHECK(why == "rotors: at least 4 rotors required, got 3");
  b = a;
  b.body.inertia(0, 0) = -1;
  CHECK_FALSE(IsValid(b, &why));
  CHECK(why.rfind("body.inertia: must be positive definite", 0) == 0);
}

TEST_CASE("load_airframe refuses directories, devices and oversized files before reading", "[airframe_io][bad]") {
  CHECK_THAT(load_error(FTMR_DATA_DIR), Catch::Contains("not a regular file"));
  CHECK_THAT(load_error("/dev/zero"), Catch::Contains("/dev/zero: not a regular file"));
  const fs::path big = fs::temp_directory_path() / "ftmr_big_airframe.toml";
  {
    std::ofstream f(big);
    f << "# padding\n" << std::string(kMaxAirframeFileBytes, '#') << "\n";
  }
  CHECK_THAT(load_error(big.string()), Catch::Contains("an airframe file is at most 1048576 bytes"));
  fs::remove(big);
}

TEST_CASE("plausibility: every preset passes without warnings, unusual models warn", "[airframe][plausibility]") {
  for (const auto& e : fs::directory_iterator(fs::path(FTMR_DATA_DIR) / "airframes")) {
    INFO(e.path().string());
    const Plausibility p = check_plausibility(load_airframe(e.path().string()));
    CHECK(p.errors.empty());
    if (e.path().filename() == "rotors_firefly.toml") {
      // RotorS firefly.xacro inertia 0.0347563, 0.0458929, 0.0977 kg m^2: 0.0806 < 0.0977.
      REQUIRE(p.warnings.size() == 1);
      CHECK_THAT(p.warnings[0], Catch::Contains("violate I_a + I_b >= I_c"));
    } else {
      CHECK(p.warnings.empty());
    }
  }
  Airframe a = load_airframe(std::string(FTMR_TEST_DIR) + "/good_control.toml");
  a.rotors[2].axis_B = -a.rotors[2].axis_B;  // one pusher pointing down: unusual, not meaningless
  const Plausibility down = check_plausibility(a);
  CHECK(down.errors.empty());
  REQUIRE(down.warnings.size() == 1);
  CHECK_THAT(down.warnings[0], Catch::Contains("rotors[2].axis: points down"));
  // The same rotor reversible (command_min = -command_max): it lifts at command_min, no warning.
  a.rotors[2].command_min = -a.rotors[2].command_max;
  CHECK(check_plausibility(a).warnings.empty());
  // good_control: 4 rotors x 5 N = 20 N upward; a 3 kg body (29.4 N) cannot hover.
  a = load_airframe(std::string(FTMR_TEST_DIR) + "/good_control.toml");
  a.body.mass = 3.0;
  const Plausibility heavy = check_plausibility(a);
  CHECK(heavy.errors.empty());
  REQUIRE(heavy.warnings.size() == 1);
  CHECK_THAT(heavy.warnings[0], Catch::Contains("total upward thrust 20 N is below the weight"));
}

TEST_CASE("plausibility: a singular or near-singular hover allocation is flagged with its condition number",
          "[airframe][plausibility]") {
  // good_control: "+" layout, arm 0.2 m, k = 1, spins cw/ccw/cw/ccw, moment ratio c. Hand
  // derivation: the rows of the hover map [tau_x; tau_y; tau_z; f_z] are (0, .2, 0, -.2),
  // (-.2, 0, .2, 0), c (-1, 1, -1, 1) up to sign, (1, 1, 1, 1): mutually orthogonal, so the
  // singular values are the row norms 0.2 sqrt 2, 0.2 sqrt 2, 2 c, 2 and for c < 0.1414 the
  // condition number is 2 / (2 c) = 1 / c.
  Airframe a = load_airframe(std::string(FTMR_TEST_DIR) + "/good_control.toml");
  CHECK(check_plausibility(a).warnings.empty());  // c = 0.01: condition 100
  for (Rotor& r : a.rotors) r.moment_ratio = 1e-5;  // condition 1e5 > kNearSingularCondition = 1e4
  Plausibility p = check_plausibility(a);
  CHECK(p.errors.empty());
  REQUIRE(p.warnings.size() == 1);
  CHECK_THAT(p.warnings[0], Catch::Contains("near singular: condition number 100000 > 10000"));
  for (Rotor& r : a.rotors) r.moment_ratio = 2e-4;  // condition 5000: below the threshold
  CHECK(check_plausibility(a).warnings.empty());
  for (Rotor& r : a.rotors) r.moment_ratio = 0;  // no yaw torque at all: rank 3
  p = check_plausibility(a);
  REQUIRE(p.warnings.size() == 1);
  CHECK_THAT(p.warnings[0], Catch::Contains("has rank < 4"));
}

TEST_CASE("format_airframe: every preset reads back to the same airframe", "[airframe_io][format]") {
  // The loader is the reference: parse(format(a)) must reproduce a; axes are re-normalised on load.
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(FTMR_DATA_DIR) / "airframes")) {
    if (e.path().extension() != ".toml") continue;
    INFO(e.path().string());
    const Airframe a = load_airframe(e.path().string());
    const Airframe b = parse_airframe(format_airframe(a), "formatted.toml");
    CHECK(b.name == a.name);
    CHECK(b.source == a.source);
    CHECK(b.notes == a.notes);
    CHECK(b.body.mass == a.body.mass);
    CHECK(b.body.inertia == a.body.inertia);
    CHECK(b.body.gravity == a.body.gravity);
    CHECK(b.body.drag_translational == a.body.drag_translational);
    CHECK(b.body.drag_yaw == a.body.drag_yaw);
    REQUIRE(b.num_rotors() == a.num_rotors());
    for (int i = 0; i < a.num_rotors(); ++i) {
      const Rotor &ra = a.rotors[static_cast<size_t>(i)], &rb = b.rotors[static_cast<size_t>(i)];
      CHECK(rb.position_B == ra.position_B);
      CHECK((rb.axis_B - ra.axis_B).norm() < 4e-16);
      CHECK(rb.spin == ra.spin);
      CHECK(rb.thrust_coefficient == ra.thrust_coefficient);
      CHECK(rb.moment_ratio == ra.moment_ratio);
      CHECK(rb.command_min == ra.command_min);
      CHECK(rb.command_max == ra.command_max);
      CHECK(rb.drag_coefficient == ra.drag_coefficient);
      CHECK(rb.rolling_moment_coefficient == ra.rolling_moment_coefficient);
      CHECK(rb.motor_constant == ra.motor_constant);
    }
    ++n;
  }
  CHECK(n >= 10);
  // Strings with quotes, backslashes, newlines and control characters survive; inertia off-diagonals too.
  Airframe a = load_airframe(std::string(FTMR_TEST_DIR) + "/good_control.toml");
  a.name = "odd \"name\" \\ with\ttab";
  a.notes = "line 1\nline 2\x01";
  a.body.inertia(0, 1) = a.body.inertia(1, 0) = 1e-4;
  const Airframe b = parse_airframe(format_airframe(a), "odd.toml");
  CHECK(b.name == a.name);
  CHECK(b.notes == a.notes);
  CHECK(b.body.inertia == a.body.inertia);
}

TEST_CASE("rotor drag keys: default 0, [rotor_default] inheritance, per-rotor override, round trip", "[airframe_io][drag]") {
  // Defaults (core/airframe_io.hpp): no key, no drag.
  const Airframe plain = parse_airframe(kMinimal, "minimal.toml");
  for (const Rotor& r : plain.rotors) {
    CHECK(r.drag_coefficient == 0.0);
    CHECK(r.rolling_moment_coefficient == 0.0);
    CHECK(r.motor_constant == 0.0);
  }
  CHECK(!plain.has_rotor_drag());
  CHECK(format_airframe(plain).find("drag_coefficient") == std::string::npos);  // not written when 0
  CHECK(format_airframe(plain).find("motor_constant") == std::string::npos);
  // [rotor_default] gives every rotor the Gazebo x500's constants (data/vehicles/x500/models/x500/model.sdf);
  // rotors[1] overrides drag_coefficient, rotors[3] motor_constant and rolling_moment_coefficient.
  std::string text = kMinimal;
  const auto insert_after = [&](const std::string& marker, const std::string& lines) {
    const auto pos = text.find(marker);
    REQUIRE(pos != std::string::npos);
    text.insert(pos + marker.size(), lines);
  };
  insert_after("command_max = 10\n",
               "drag_coefficient = 8.06428e-05\nrolling_moment_coefficient = 1e-06\nmotor_constant = 8.54858e-06\n");
  insert_after("command_max = 4.0\n", "drag_coefficient = 2e-4\n");
  insert_after("command_min = -1\n", "motor_constant = 1e-5\nrolling_moment_coefficient = 0\n");
  const Airframe a = parse_airframe(text, "drag.toml");
  CHECK(a.rotors[0].drag_coefficient == 8.06428e-05);
  CHECK(a.rotors[0].rolling_moment_coefficient == 1e-06);
  CHECK(a.rotors[0].motor_constant == 8.54858e-06);
  CHECK(a.rotors[1].drag_coefficient == 2e-4);
  CHECK(a.rotors[1].motor_constant == 8.54858e-06);
  CHECK(a.rotors[2].drag_coefficient == 8.06428e-05);
  CHECK(a.rotors[3].motor_constant == 1e-5);
  CHECK(a.rotors[3].rolling_moment_coefficient == 0.0);
  CHECK(a.rotors[3].drag_coefficient == 8.06428e-05);
  CHECK(a.has_rotor_drag());
  // format then parse: the same constants, bit for bit.
  const Airframe b = parse_airframe(format_airframe(a), "formatted.toml");
  for (size_t i = 0; i < 4; ++i) {
    INFO("rotor " << i);
    CHECK(b.rotors[i].drag_coefficient == a.rotors[i].drag_coefficient);
    CHECK(b.rotors[i].rolling_moment_coefficient == a.rotors[i].rolling_moment_coefficient);
    CHECK(b.rotors[i].motor_constant == a.rotors[i].motor_constant);
  }
}

TEST_CASE("rotor drag keys: a drag term without motor_constant, or a negative value, is refused", "[airframe_io][drag][bad]") {
  const auto error = [](const std::string& text) {
    try {
      (void)parse_airframe(text, "drag.toml");
    } catch (const AirframeError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto with = [](const std::string& marker, const std::string& lines) {
    std::string text = kMinimal;
    const auto pos = text.find(marker);
    REQUIRE(pos != std::string::npos);
    text.insert(pos + marker.size(), lines);
    return text;
  };
  // drag_coefficient in [rotor_default], no motor_constant anywhere: the first rotor's table is named.
  std::string t = with("command_max = 10\n", "drag_coefficient = 8.06428e-05\n");
  CHECK_THAT(error(t), Catch::StartsWith("drag.toml:" + std::to_string(line_of(t, "[[rotors]]")) +
                                         ": rotors[0].motor_constant: required (> 0, N s^2/rad^2) when drag_coefficient "
                                         "or rolling_moment_coefficient is set"));
  // Only rotors[1] has a rolling moment: that rotor is named.
  t = with("command_max = 4.0\n", "rolling_moment_coefficient = 1e-06\n");
  CHECK_THAT(error(t), Catch::Contains(": rotors[1].motor_constant: required (> 0, N s^2/rad^2)"));
  // motor_constant alone, or a zero drag term without it, is accepted (no drag).
  CHECK(error(with("command_max = 10\n", "motor_constant = 8.54858e-06\n")) == "no error");
  CHECK(error(with("command_max = 10\n", "drag_coefficient = 0\n")) == "no error");
  // Negative values: file, line, key, condition.
  t = with("command_max = 10\n", "drag_coefficient = -1e-4\nmotor_constant = 8.54858e-06\n");
  CHECK_THAT(error(t), Catch::StartsWith("drag.toml:" + std::to_string(line_of(t, "drag_coefficient = -1e-4")) +
                                         ": rotor_default.drag_coefficient: must be >= 0, got -0.0001"));
  t = with("command_max = 4.0\n", "rolling_moment_coefficient = -0.125\n");  // binary-exact: the message prints 17 digits
  CHECK_THAT(error(t), Catch::StartsWith("drag.toml:" + std::to_string(line_of(t, "rolling_moment_coefficient = -0.125")) +
                                         ": rotors[1].rolling_moment_coefficient: must be >= 0, got -0.125"));
  t = with("command_min = -1\n", "motor_constant = -0.5\n");
  CHECK_THAT(error(t), Catch::StartsWith("drag.toml:" + std::to_string(line_of(t, "motor_constant = -0.5")) +
                                         ": rotors[3].motor_constant: must be >= 0, got -0.5"));
  t = with("command_max = 10\n", "drag_coefficient = nan\nmotor_constant = 8.54858e-06\n");
  CHECK_THAT(error(t), Catch::Contains(": rotor_default.drag_coefficient: expected a finite number"));
}
