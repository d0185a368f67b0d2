// Rotor drag through the importers (import/sdf_model.hpp, overlay.hpp, convert.hpp,
// consistency.hpp; docs/importers.md "Rotor drag"). Expected values: the numbers written in the
// shipped Gazebo x500 (data/vehicles/x500/models/x500/model.sdf), read here by a regular
// expression over its text, not by the importer; the defaults of Gazebo's two motor plugins
// (gz-sim src/systems/multicopter_motor_model/MulticopterMotorModel.cc: rotorDragCoefficient =
// 1.0e-4, rollingMomentCoefficient = 1.0e-6; PX4-SITL_gazebo-classic include/gazebo_motor_model.h:
// kDefaultRotorDragCoefficient = 1.0e-4, kDefaultRollingMomentCoefficient = 1.0e-6); hand-written
// overlays and hand-derived differences.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/import/consistency.hpp"
#include "ftmr/import/convert.hpp"

using namespace ftmr;
using namespace ftmr::import;
namespace fs = std::filesystem;

namespace {

const std::string kX500 = std::string(FTMR_DATA_DIR) + "/vehicles/x500/";
const std::string kX500Sdf = kX500 + "models/x500/model.sdf";
const std::string kSdf = std::string(FTMR_TEST_DIR) + "/data/sdf/";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

SdfOptions x500_path() {
  SdfOptions o;
  o.model_path = {kX500 + "models"};
  return o;
}

/// The numbers of every MulticopterMotorModel plugin in an SDF text, by motorNumber.
struct PluginNumbers {
  double drag = NAN, rolling = NAN, motor = NAN;
};
std::map<int, PluginNumbers> plugin_numbers(const std::string& text) {
  const std::regex plugin(R"(<plugin[^>]*MulticopterMotorModel[^>]*>([\s\S]*?)</plugin>)");
  const auto element = [](const std::string& body, const std::string& name) {
    std::smatch m;
    const std::regex e("<" + name + R"(>\s*([^<\s]+)\s*</)" + name + ">");
    return std::regex_search(body, m, e) ? std::strtod(m[1].str().c_str(), nullptr) : NAN;
  };
  std::map<int, PluginNumbers> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), plugin); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[1].str();
    out[static_cast<int>(element(body, "motorNumber"))] =
        PluginNumbers{element(body, "rotorDragCoefficient"), element(body, "rollingMomentCoefficient"),
                      element(body, "motorConstant")};
  }
  return out;
}

/// 1-based line of the n-th (0-based) occurrence of `marker`.
int line_of(const std::string& text, const std::string& marker, int n = 0) {
  size_t pos = text.find(marker);
  for (int k = 0; k < n && pos != std::string::npos; ++k) pos = text.find(marker, pos + 1);
  REQUIRE(pos != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

/// Replaces the n-th occurrence of `from` in `text`.
std::string replace_nth(std::string text, const std::string& from, const std::string& to, int n) {
  size_t pos = text.find(from);
  for (int k = 0; k < n && pos != std::string::npos; ++k) pos = text.find(from, pos + 1);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

std::string sdf_error(const std::string& text, const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ftmr_drag_sdf_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string path = (d / name).string();
  std::ofstream(path) << text;
  std::string what = "no error";
  try {
    (void)load_sdf_model(path, x500_path());
  } catch (const ImportError& e) {
    what = e.what();
  }
  fs::remove_all(d);
  return what;
}

std::string overlay_error(const std::string& text) {
  try {
    (void)parse_overlay(text, "o.toml");
  } catch (const ImportError& e) {
    return e.what();
  }
  return "no error";
}

VehicleOverlay body_overlay() {
  VehicleOverlay o;
  o.mass = 2.0;
  o.inertia = Vec3(0.02, 0.02, 0.04).asDiagonal().toDenseMatrix();
  o.max_thrust_per_rotor = 8.54858;
  return o;
}

std::string px4_error(const VehicleOverlay& o) {
  try {
    (void)airframe_from_px4(load_px4_params(kX500 + "4001_gz_x500"), o, {"x", "s", ""});
  } catch (const ImportError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("rotor drag: the x500's SDF values are the numbers in its motor plugins", "[import][sdf][drag]") {
  const std::map<int, PluginNumbers> file = plugin_numbers(slurp(kX500Sdf));
  REQUIRE(file.size() == 4);
  const SdfModel m = load_sdf_model(kX500Sdf, x500_path());
  const Airframe a = airframe_from_sdf(m, {"x500_gz", "src", ""});
  REQUIRE(m.rotors.size() == 4);
  CHECK(m.defaulted.empty());  // every plugin gives both drag elements
  for (int k = 0; k < 4; ++k) {
    INFO("motorNumber " << k);
    REQUIRE(file.count(k) == 1);
    const PluginNumbers& f = file.at(k);
    // The file's numbers as data/vehicles/x500/README.md quotes them (the regex read the right elements).
    CHECK(f.drag == 8.06428e-05);
    CHECK(f.rolling == 1e-06);
    CHECK(f.motor == 8.54858e-06);
    const SdfRotor& r = m.rotors[static_cast<size_t>(k)];
    CHECK(r.rotor_drag_coefficient == f.drag);
    CHECK(r.rolling_moment_coefficient == f.rolling);
    CHECK(r.motor_constant == f.motor);
    CHECK(r.joint == "rotor_" + std::to_string(k) + "_joint");
    const Rotor& q = a.rotors[static_cast<size_t>(k)];
    CHECK(q.drag_coefficient == f.drag);
    CHECK(q.rolling_moment_coefficient == f.rolling);
    CHECK(q.motor_constant == f.motor);
  }
  // Written and read back by the ordinary loader: the same constants, bit for bit.
  const std::string text = format_airframe(a);
  CHECK_THAT(text, Catch::Contains("drag_coefficient = 8.06428e-05\nrolling_moment_coefficient = 1e-06\nmotor_constant = 8.54858e-06\n"));
  const Airframe b = parse_airframe(text, "roundtrip.toml");
  for (size_t k = 0; k < 4; ++k) {
    CHECK(b.rotors[k].drag_coefficient == a.rotors[k].drag_coefficient);
    CHECK(b.rotors[k].rolling_moment_coefficient == a.rotors[k].rolling_moment_coefficient);
    CHECK(b.rotors[k].motor_constant == a.rotors[k].motor_constant);
  }
  // rotors_from_sdf carries them for --check.
  const std::vector<ImportedRotor> ir = rotors_from_sdf(m);
  REQUIRE(ir[0].drag);
  CHECK(ir[0].drag->drag_coefficient == file.at(0).drag);
  CHECK(ir[0].drag->motor_constant == file.at(0).motor);
}

TEST_CASE("rotor drag: a plugin without the drag elements gets Gazebo's defaults, listed", "[import][sdf][drag]") {
  const std::string text = slurp(kSdf + "tilted.sdf");
  REQUIRE(text.find("rotorDragCoefficient") == std::string::npos);  // the test file gives none
  REQUIRE(text.find("rollingMomentCoefficient") == std::string::npos);
  const SdfModel m = load_sdf_model(kSdf + "tilted.sdf");
  REQUIRE(m.rotors.size() == 4);
  for (const SdfRotor& r : m.rotors) {
    CHECK(r.rotor_drag_coefficient == 1.0e-4);      // both plugins' default (file header)
    CHECK(r.rolling_moment_coefficient == 1.0e-6);  // both plugins' default
    CHECK(r.joint.empty());                         // tilted.sdf names no joint
  }
  REQUIRE(m.defaulted.size() == 8);
  CHECK(m.defaulted[0] == "motorNumber 0 (r0) rotorDragCoefficient = 0.0001");
  CHECK(m.defaulted[1] == "motorNumber 0 (r0) rollingMomentCoefficient = 1e-06");
  CHECK(m.defaulted[7] == "motorNumber 3 (r3) rollingMomentCoefficient = 1e-06");
  // The imported airframe has the drag, and a motor constant for it.
  const Airframe a = airframe_from_sdf(m, {"tilted", "src", ""});
  CHECK(a.rotors[2].drag_coefficient == 1.0e-4);
  CHECK(a.rotors[2].motor_constant == m.rotors[2].motor_constant);
  CHECK(a.has_rotor_drag());
}

TEST_CASE("rotor drag: a negative, NaN or non-numeric SDF value is refused naming file, line, plugin and element",
          "[import][sdf][drag][errors]") {
  const std::string x500 = slurp(kX500Sdf);
  {
    // Second plugin (motorNumber 1, link rotor_1): rotorDragCoefficient negative.
    const std::string t = replace_nth(x500, "<rotorDragCoefficient>8.06428e-05<", "<rotorDragCoefficient>-8.06428e-05<", 1);
    const std::string e = sdf_error(t, "negative_drag.sdf");
    CHECK_THAT(e, Catch::EndsWith("negative_drag.sdf:" + std::to_string(line_of(t, "<rotorDragCoefficient>", 1)) +
                                  ": plugin/rotorDragCoefficient: must be >= 0 N s/m per rad/s, got -8.06428e-05 "
                                  "(motor plugin of link rotor_1, joint rotor_1_joint)"));
  }
  {
    const std::string t = replace_nth(x500, "<rollingMomentCoefficient>1e-06<", "<rollingMomentCoefficient>nan<", 0);
    const std::string e = sdf_error(t, "nan_rolling.sdf");
    CHECK_THAT(e, Catch::EndsWith("nan_rolling.sdf:" + std::to_string(line_of(t, "<rollingMomentCoefficient>", 0)) +
                                  ": plugin/rollingMomentCoefficient: expected a finite number, got \"nan\" "
                                  "(motor plugin of link rotor_0, joint rotor_0_joint)"));
  }
  {
    const std::string t = replace_nth(x500, "<rollingMomentCoefficient>1e-06<", "<rollingMomentCoefficient>-1e-06<", 3);
    CHECK_THAT(sdf_error(t, "negative_rolling.sdf"),
               Catch::Contains(":" + std::to_string(line_of(t, "<rollingMomentCoefficient>", 3)) +
                               ": plugin/rollingMomentCoefficient: must be >= 0 N s per rad/s, got -1e-06 (motor plugin "
                               "of link rotor_3, joint rotor_3_joint)"));
  }
  {
    const std::string t = replace_nth(x500, "<rotorDragCoefficient>8.06428e-05<", "<rotorDragCoefficient>small<", 2);
    CHECK_THAT(sdf_error(t, "word_drag.sdf"),
               Catch::Contains(": plugin/rotorDragCoefficient: expected a number, got \"small\" (motor plugin of link rotor_2"));
  }
  // Zero is a valid value (no drag from that rotor), and is not replaced by the default.
  const std::string zero = replace_nth(x500, "<rotorDragCoefficient>8.06428e-05<", "<rotorDragCoefficient>0<", 0);
  CHECK(sdf_error(zero, "zero_drag.sdf") == "no error");
}

TEST_CASE("rotor drag: overlay [rotor_default] and [[rotors]] keys, and their errors", "[import][overlay][drag]") {
  const VehicleOverlay shipped = load_overlay(kX500 + "px4_overlay.toml");
  CHECK(*shipped.rotor_default.drag_coefficient == 8.06428e-05);  // data/vehicles/x500/px4_overlay.toml
  CHECK(*shipped.rotor_default.rolling_moment_coefficient == 1e-06);
  CHECK(*shipped.rotor_default.motor_constant == 8.54858e-06);
  CHECK(shipped.rotors.empty());
  CHECK(shipped.has_rotor_drag());

  const VehicleOverlay o = parse_overlay(
      "mass = 1\n[rotor_default]\ndrag_coefficient = 1e-4\nmotor_constant = 2e-6\n"
      "[[rotors]]\n[[rotors]]\ndrag_coefficient = 3e-4\nrolling_moment_coefficient = 2e-6\n[[rotors]]\n[[rotors]]\n"
      "motor_constant = 4e-6\n",
      "o.toml");
  REQUIRE(o.rotors.size() == 4);
  // Rotor 1 inherits [rotor_default]; rotor 2 overrides c_d and adds c_roll; rotor 4 overrides k_w.
  CHECK(*o.rotor_drag(0).drag_coefficient == 1e-4);
  CHECK(!o.rotor_drag(0).rolling_moment_coefficient);
  CHECK(*o.rotor_drag(1).drag_coefficient == 3e-4);
  CHECK(*o.rotor_drag(1).rolling_moment_coefficient == 2e-6);
  CHECK(*o.rotor_drag(1).motor_constant == 2e-6);
  CHECK(*o.rotor_drag(3).motor_constant == 4e-6);
  CHECK(*o.rotor_drag(3).drag_coefficient == 1e-4);

  CHECK_THAT(overlay_error("[rotor_default]\n\ndrag_coefficient = -1e-4\n"),
             Catch::StartsWith("o.toml:3: rotor_default.drag_coefficient: must be >= 0 N s/m per rad/s, got -0.0001"));
  CHECK_THAT(overlay_error("[rotor_default]\nrolling_moment_coefficient = nan\n"),
             Catch::StartsWith("o.toml:2: rotor_default.rolling_moment_coefficient: expected a finite number"));
  CHECK_THAT(overlay_error("[rotor_default]\nmotor_constant = 0\n"),
             Catch::StartsWith("o.toml:2: rotor_default.motor_constant: must be > 0 N s^2/rad^2"));
  CHECK_THAT(overlay_error("[[rotors]]\n[[rotors]]\ndrag_coefficient = -2\n"),
             Catch::StartsWith("o.toml:3: rotors[1].drag_coefficient: must be >= 0"));
  CHECK_THAT(overlay_error("[rotor_default]\nrotorDragCoefficient = 1e-4\n"),
             Catch::StartsWith("o.toml:2: rotor_default.rotorDragCoefficient: unknown key (allowed: drag_coefficient, "
                               "rolling_moment_coefficient, motor_constant)"));
  CHECK_THAT(overlay_error("rotor_default = 1\n"), Catch::StartsWith("o.toml:1: rotor_default: expected a table"));
  CHECK_THAT(overlay_error("rotors = 1\n"), Catch::StartsWith("o.toml:1: rotors: expected [[rotors]] tables"));
}

TEST_CASE("rotor drag: the overlay supplies it to a PX4 import, flags override it for every rotor", "[import][convert][drag]") {
  // The shipped overlay carries the SDF's numbers (its comment), so x500_px4 gets exactly the
  // drag of the Gazebo x500's plugins, read from the SDF text here.
  const std::map<int, PluginNumbers> file = plugin_numbers(slurp(kX500Sdf));
  const Airframe a = airframe_from_px4(load_px4_params(kX500 + "4001_gz_x500"), load_overlay(kX500 + "px4_overlay.toml"),
                                       {"x500_px4", "s", ""});
  for (int k = 0; k < 4; ++k) {
    INFO("rotor " << k);
    const Rotor& r = a.rotors[static_cast<size_t>(k)];
    CHECK(r.drag_coefficient == file.at(k).drag);
    CHECK(r.rolling_moment_coefficient == file.at(k).rolling);
    CHECK(r.motor_constant == file.at(k).motor);
    // The speed at full thrust: sqrt(8.54858 N / 8.54858e-6 N s^2/rad^2) = 1000 rad/s, the SDF's maxRotVelocity.
    CHECK(std::sqrt(r.command_max * r.thrust_coefficient / r.motor_constant) == Approx(1000.0).epsilon(1e-12));
  }
  // Without drag in the overlay: none, as before.
  const Airframe plain = airframe_from_px4(load_px4_params(kX500 + "4001_gz_x500"), body_overlay(), {"x", "s", ""});
  CHECK(!plain.has_rotor_drag());
  CHECK(plain.rotors[0].motor_constant == 0.0);
  CHECK(format_airframe(plain).find("drag_coefficient") == std::string::npos);  // written as before

  // Per rotor from [[rotors]], and a flag (rotor_default of the flags' overlay) over every rotor.
  VehicleOverlay file_o = parse_overlay(
      "[rotor_default]\nmotor_constant = 8.54858e-6\n[[rotors]]\ndrag_coefficient = 1e-4\n[[rotors]]\n"
      "drag_coefficient = 2e-4\n[[rotors]]\n[[rotors]]\nmotor_constant = 9e-6\n",
      "o.toml");
  VehicleOverlay o = merged(body_overlay(), file_o);
  const Airframe per = airframe_from_px4(load_px4_params(kX500 + "4001_gz_x500"), o, {"x", "s", ""});
  CHECK(per.rotors[0].drag_coefficient == 1e-4);
  CHECK(per.rotors[1].drag_coefficient == 2e-4);
  CHECK(per.rotors[2].drag_coefficient == 0.0);  // no drag term: k_w kept, the rotor drag-free
  CHECK(per.rotors[2].motor_constant == 8.54858e-6);
  CHECK(!per.rotors[2].has_drag());
  CHECK(per.rotors[3].motor_constant == 9e-6);
  VehicleOverlay flags;
  flags.rotor_default.drag_coefficient = 5e-5;
  const VehicleOverlay with_flags = merged(o, flags);
  const Airframe f = airframe_from_px4(load_px4_params(kX500 + "4001_gz_x500"), with_flags, {"x", "s", ""});
  for (const Rotor& r : f.rotors) CHECK(r.drag_coefficient == 5e-5);
  CHECK(f.rotors[3].motor_constant == 9e-6);  // the flag replaced c_d only
}

TEST_CASE("rotor drag: a drag term without a motor constant, or [[rotors]] of the wrong count, is refused",
          "[import][convert][drag][errors]") {
  VehicleOverlay o = merged(body_overlay(), parse_overlay("[rotor_default]\ndrag_coefficient = 1e-4\n", "o.toml"));
  CHECK_THAT(px4_error(o),
             Catch::StartsWith("CA_ROTOR0: motor_constant: required (> 0 N s^2/rad^2) with a drag term (drag_coefficient "
                               "= 0.0001): the drag scales with the rotor speed omega = sqrt(F / motor_constant)") &&
                 Catch::Contains("--motor-constant") && Catch::EndsWith("(o.toml)"));
  o = merged(body_overlay(), parse_overlay("[[rotors]]\n[[rotors]]\n[[rotors]]\nrolling_moment_coefficient = 1e-6\n[[rotors]]\n",
                                           "o.toml"));
  CHECK_THAT(px4_error(o), Catch::StartsWith("CA_ROTOR2: motor_constant: required") &&
                               Catch::Contains("(rolling_moment_coefficient = 1e-06)"));
  // A zero drag term needs no motor constant (no drag).
  o = merged(body_overlay(), parse_overlay("[rotor_default]\ndrag_coefficient = 0\n", "o.toml"));
  CHECK(px4_error(o) == "no error");
  // Flags only (no file): the same message, without a file.
  VehicleOverlay flags = body_overlay();
  flags.rotor_default.drag_coefficient = 1e-4;
  CHECK_THAT(px4_error(flags), Catch::StartsWith("CA_ROTOR0: motor_constant: required") && Catch::EndsWith("of the --overlay file"));
  flags.rotor_default.motor_constant = -1.0;  // programmatic values are checked too
  CHECK_THAT(px4_error(flags), Catch::StartsWith("CA_ROTOR0: motor_constant: expected a finite value > 0 N s^2/rad^2, got -1"));
  // 3 [[rotors]] for CA_ROTOR_COUNT = 4.
  o = merged(body_overlay(), parse_overlay("mass = 2\n[[rotors]]\n[[rotors]]\n[[rotors]]\n", "o.toml"));
  CHECK_THAT(px4_error(o), Catch::StartsWith("o.toml:") &&
                               Catch::Contains(": rotors: 3 [[rotors]] tables, but the PX4 parameters (" + kX500 +
                                               "4001_gz_x500) have CA_ROTOR_COUNT = 4: give one per rotor, in CA_ROTOR order"));
}

TEST_CASE("rotor drag: --check compares it where both sides have it", "[import][check][drag]") {
  const Px4Geometry g = load_px4_params(kX500 + "4001_gz_x500");
  const std::vector<ImportedRotor> gz = rotors_from_sdf(load_sdf_model(kX500Sdf, x500_path()));
  // Without an overlay PX4 has no drag: nothing compared, the differences are the geometric ones.
  const ConsistencyReport none = compare_rotors(rotors_from_px4(g), gz);
  CHECK(none.drag_compared == 0);
  CHECK(!none.rotors[0].drag_a);
  REQUIRE(none.rotors[0].drag_b);
  CHECK(none.rotors[0].differences.size() == 2);  // position and moment ratio (consistency_test.cpp)
  // The shipped overlay: the SDF's own numbers, no drag difference.
  const ConsistencyReport same = compare_rotors(rotors_from_px4(g, load_overlay(kX500 + "px4_overlay.toml")), gz);
  CHECK(same.drag_compared == 4);
  for (const RotorComparison& c : same.rotors) CHECK(c.differences.size() == 2);
  // c_d 1e-4 (Gazebo's default) against the x500's 8.06428e-5: relative difference
  // (1e-4 - 8.06428e-5) / 1e-4 = 0.193572 > 0.01; k_w 9e-6 vs 8.54858e-6: 0.45142e-6 / 9e-6 = 0.050158.
  VehicleOverlay o;
  o.rotor_default.drag_coefficient = 1e-4;
  o.rotor_default.rolling_moment_coefficient = 1e-6;
  o.rotor_default.motor_constant = 9e-6;
  const ConsistencyReport diff = compare_rotors(rotors_from_px4(g, o), gz);
  CHECK(diff.drag_compared == 4);
  REQUIRE(diff.rotors[0].differences.size() == 4);
  CHECK(diff.rotors[0].differences[2] ==
        "drag coefficient: 0.0001 vs 8.064e-05 N s/m per rad/s (relative difference 0.1936 > 0.01)");
  CHECK(diff.rotors[0].differences[3] == "motor constant: 9e-06 vs 8.549e-06 N s^2/rad^2 (relative difference 0.05016 > 0.01)");
  ConsistencyOptions loose;
  loose.drag_tolerance = 0.2;  // above 0.193572 and 0.050158
  for (const RotorComparison& c : compare_rotors(rotors_from_px4(g, o), gz, loose).rotors) CHECK(c.differences.size() == 2);
  ConsistencyOptions bad;
  bad.drag_tolerance = 0;
  CHECK_THROWS_WITH(compare_rotors(gz, gz, bad), Catch::Contains("drag_tolerance: expected a finite value > 0"));
}
