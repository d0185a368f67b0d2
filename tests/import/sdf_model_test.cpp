// Gazebo SDF / URDF models (import/sdf_model.hpp). Expected values: the numbers written in the
// shipped files (data/vehicles/x500/README.md) and hand derivations in the comments.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/import/convert.hpp"

using namespace ftmr;
using namespace ftmr::import;
namespace fs = std::filesystem;

namespace {

const std::string kX500 = std::string(FTMR_DATA_DIR) + "/vehicles/x500/";
const std::string kSdf = std::string(FTMR_TEST_DIR) + "/data/sdf/";

SdfOptions with_path(const std::string& dir) {
  SdfOptions o;
  o.model_path = {dir};
  return o;
}

std::string error_of(const std::string& file, const SdfOptions& o = with_path(kSdf + "models")) {
  try {
    (void)load_sdf_model(file, o);
  } catch (const ImportError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("sdf: the Gazebo x500 through its merged include", "[import][sdf]") {
  const SdfModel m = load_sdf_model(kX500 + "models/x500/model.sdf", with_path(kX500 + "models"));
  CHECK(m.format == "sdf");
  CHECK(m.model_name == "x500");
  REQUIRE(m.files.size() == 2);
  CHECK_THAT(m.files[1], Catch::EndsWith("x500_base/model.sdf"));
  CHECK(m.mass == 2.0);
  CHECK(m.inertia == Vec3(0.02166666666666667, 0.02166666666666667, 0.04000000000000001).asDiagonal().toDenseMatrix());
  REQUIRE(m.rotors.size() == 4);
  // rotor_k link poses (README table), relative to base_link (both under the same model pose
  // 0 0 .24, which cancels); ccw, ccw, cw, cw.
  const Vec3 p[4] = {{0.174, -0.174, 0.06}, {-0.174, 0.174, 0.06}, {0.174, 0.174, 0.06}, {-0.174, -0.174, 0.06}};
  const Spin s[4] = {Spin::kCCW, Spin::kCCW, Spin::kCW, Spin::kCW};
  for (int k = 0; k < 4; ++k) {
    const SdfRotor& r = m.rotors[static_cast<size_t>(k)];
    INFO("rotor " << k);
    CHECK(r.motor_number == k);
    CHECK(r.link == "rotor_" + std::to_string(k));
    CHECK((r.position_B - p[k]).norm() < 1e-15);
    CHECK(r.axis_B == Vec3::UnitZ());
    CHECK(r.spin == s[k]);
    CHECK(r.moment_ratio == 0.016);
    // motorConstant * maxRotVelocity^2 = 8.54858e-6 * 1000^2 = 8.54858 N.
    CHECK(r.max_thrust() == Approx(8.54858).epsilon(1e-14));
  }
  const Airframe a = airframe_from_sdf(m, {"x500_gz", "src", ""});
  CHECK(a.rotors[0].command_max == Approx(8.54858).epsilon(1e-14));
  CHECK(check_plausibility(a).warnings.empty());
}

TEST_CASE("sdf: include depth is bounded", "[import][sdf][errors]") {
  SdfOptions o = with_path(kX500 + "models");
  o.max_include_depth = 1;
  CHECK_NOTHROW(load_sdf_model(kX500 + "models/x500/model.sdf", o));  // one level: x500 -> x500_base
  o.max_include_depth = 0;
  CHECK_THAT(error_of(kX500 + "models/x500/model.sdf", o), Catch::Contains("x500/model.sdf:6: include model://x500_base: include depth exceeds 0 levels"));
  o.max_include_depth = -1;
  CHECK_THROWS_AS(load_sdf_model(kX500 + "models/x500/model.sdf", o), std::invalid_argument);
}

TEST_CASE("sdf: poses, tilted rotors, base_link and centre-of-mass offsets", "[import][sdf]") {
  const SdfModel m = load_sdf_model(kSdf + "tilted.sdf");
  // base_link at (1, 2, 3), centre of mass (0.01, 0, -0.02) in it: B's origin at (1.01, 2, 2.98).
  CHECK(m.mass == 1.5);
  Mat3 I;
  I << 0.03, 0.001, 0, 0.001, 0.03, 0, 0, 0, 0.05;
  CHECK(m.inertia == I);
  REQUIRE(m.rotors.size() == 4);
  // r0 at (1.2, 1.8, 3.05) pitched 0.3 rad: p = (0.19, -0.2, 0.07), axis Ry(0.3) z = (sin 0.3, 0, cos 0.3).
  CHECK((m.rotors[0].position_B - Vec3(0.19, -0.2, 0.07)).norm() < 1e-14);
  CHECK((m.rotors[0].axis_B - Vec3(std::sin(0.3), 0, std::cos(0.3))).norm() < 1e-15);
  CHECK((m.rotors[1].position_B - Vec3(-0.21, 0.2, 0.07)).norm() < 1e-14);
  // r2 rolled -20 degrees (degrees="true"): Rx(phi) z = (0, -sin phi, cos phi) = (0, sin 20deg, cos 20deg).
  const double phi = 20.0 * M_PI / 180.0;
  CHECK((m.rotors[2].axis_B - Vec3(0, std::sin(phi), std::cos(phi))).norm() < 1e-15);
  CHECK((m.rotors[3].position_B - Vec3(-0.21, -0.2, 0.07)).norm() < 1e-14);
}

TEST_CASE("sdf: an expanded URDF of the x500 gives the SDF's rotors", "[import][sdf][urdf]") {
  const SdfModel u = load_sdf_model(kSdf + "x500.urdf");
  const SdfModel s = load_sdf_model(kX500 + "models/x500/model.sdf", with_path(kX500 + "models"));
  CHECK(u.format == "urdf");
  CHECK(u.model_name == "x500_urdf");
  CHECK(u.mass == s.mass);
  CHECK(u.inertia == s.inertia);
  REQUIRE(u.rotors.size() == 4);
  for (size_t k = 0; k < 4; ++k) {
    // rotor_k joint origin (x, y, 0.03) on arm at (0, 0, 0.03): the SDF's (x, y, 0.06).
    CHECK((u.rotors[k].position_B - s.rotors[k].position_B).norm() < 1e-15);
    CHECK(u.rotors[k].axis_B == s.rotors[k].axis_B);
    CHECK(u.rotors[k].spin == s.rotors[k].spin);
    CHECK(u.rotors[k].max_thrust() == s.rotors[k].max_thrust());
  }
}

TEST_CASE("sdf: bad models name the file, line, element and condition", "[import][sdf][errors]") {
  struct Case {
    std::string file, message;
  };
  const std::vector<Case> cases = {
      {"malformed.sdf", "malformed.sdf:5: XML: malformed: XML_ERROR_MISMATCHED_ELEMENT"},
      // An include that cannot be found is skipped; the error the model then has lists it.
      {"unresolved_include.sdf", "unresolved_include.sdf: base_link: no link named base_link"},
      {"unresolved_include.sdf", "unresolved_include.sdf:5: include/uri: skipped: cannot resolve \"model://no_such_model\" (searched: "},
      {"plugin_without_link.sdf", "plugin_without_link.sdf:39: plugin/linkName: plugin without its link: no link named \"rotor_3\""},
      {"duplicate_motor.sdf", "duplicate_motor.sdf:44: plugin/motorNumber: 1 used twice (also at "},
      {"duplicate_motor.sdf", "duplicate_motor.sdf:28)"},
      {"missing_motor.sdf", "missing_motor.sdf: plugin/motorNumber: motor numbers must be 0..3 for 4 motor plugins; 3 is missing"},
      {"no_base_link.sdf", "no_base_link.sdf: base_link: no link named base_link"},
      {"bad_direction.sdf", "bad_direction.sdf:32: plugin/turningDirection: expected cw or ccw, got \"clockwise\""},
      {"negative_motor_constant.sdf", "negative_motor_constant.sdf:18: plugin/motorConstant: must be > 0"},
      {"no_plugin.sdf", "no_plugin.sdf: plugin: no MulticopterMotorModel plugin"},
      {"relative_to.sdf", "relative_to.sdf:12: link r2/pose: relative_to=\"r0\" is not supported"},
      {"not_merged_include.sdf", "not_merged_include.sdf:4: include: only <include merge=\"true\"> is supported for a model with motor plugins"},
      {"cycle.sdf", "include model://cycle_a: include cycle: "},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    const std::string e = error_of(kSdf + c.file);
    CHECK_THAT(e, Catch::Contains(c.message));
    CHECK_THAT(e, Catch::StartsWith(kSdf) || Catch::StartsWith(kSdf + "models/"));
  }
  CHECK_THAT(error_of(kSdf + "no_such.sdf"), Catch::Contains("no_such.sdf: cannot open for reading"));
  // Without --model-path the include cannot be found, and the message says where to look.
  CHECK_THAT(error_of(kX500 + "models/x500/model.sdf", SdfOptions{}),
             Catch::Contains("cannot resolve \"model://x500_base\" (searched: nothing; give --model-path DIR)"));
}

TEST_CASE("sdf: a model including itself is a cycle", "[import][sdf][errors]") {
  const fs::path d = fs::temp_directory_path() / ("ftmr_sdf_self_" + std::to_string(::getpid())) / "self";
  fs::create_directories(d);
  {
    std::ofstream f(d / "model.sdf");
    f << "<sdf version='1.9'><model name='self'>\n<include merge='true'><uri>model://self</uri></include>\n</model></sdf>\n";
  }
  SdfOptions o;
  o.model_path = {d.parent_path().string()};
  CHECK_THAT(error_of((d / "model.sdf").string(), o), Catch::Contains(":2: include model://self: include cycle: "));
  fs::remove_all(d.parent_path());
}

namespace {

/// A copy of the Gazebo x500 (model x500 including x500_base) under <tmp>/<tag>/, with `extra`
/// merged includes of model://leaf (a model without links or plugins, `leaf_bytes` long with a
/// comment as padding) added to x500/model.sdf. Returns the x500 model file.
fs::path x500_with_includes(const std::string& tag, int extra, size_t leaf_bytes = 0) {
  const fs::path root = fs::temp_directory_path() / ("ftmr_sdf_limits_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "leaf");
  fs::copy(kX500 + "models/x500", root / "x500", fs::copy_options::recursive);
  fs::copy(kX500 + "models/x500_base", root / "x500_base", fs::copy_options::recursive);
  std::string leaf = "<sdf version='1.9'><model name='leaf'></model></sdf>\n";
  if (leaf_bytes > leaf.size() + 10) leaf += "<!--" + std::string(leaf_bytes - leaf.size() - 8, 'x') + "-->\n";
  std::ofstream(root / "leaf" / "model.sdf", std::ios::binary) << leaf;
  std::ifstream in(root / "x500" / "model.sdf");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string inc;
  for (int i = 0; i < extra; ++i) inc += "<include merge='true'><uri>model://leaf</uri></include>\n";
  const size_t at = text.rfind("</model>");
  REQUIRE(at != std::string::npos);
  text.insert(at, inc);
  std::ofstream(root / "x500" / "model.sdf", std::ios::binary) << text;
  return root / "x500" / "model.sdf";
}

}  // namespace

TEST_CASE("sdf: the files and bytes read for one model are bounded, at and past the bound", "[import][sdf][limits]") {
  // kMaxSdfFiles = 256: the x500 reads 2 files (x500, x500_base), so 254 leaf includes reach the
  // bound exactly and 255 pass it.
  {
    const fs::path f = x500_with_includes("files", 254);
    const SdfModel m = load_sdf_model(f.string(), with_path(f.parent_path().parent_path().string()));
    CHECK(m.files.size() == 256);
    CHECK(m.rotors.size() == 4);
  }
  {
    const fs::path f = x500_with_includes("files", 255);
    CHECK_THAT(error_of(f.string(), with_path(f.parent_path().parent_path().string())),
               Catch::Contains("more than 256 files read for one model"));
  }
  // The x500 include tree of the hardening report (8 files x 20 includes each) would read 20^7
  // files: it stops at the file limit, after 256 reads.
  {
    const fs::path root = fs::temp_directory_path() / ("ftmr_sdf_limits_tree_" + std::to_string(::getpid()));
    fs::remove_all(root);
    for (int level = 0; level < 8; ++level) {
      fs::create_directories(root / ("t" + std::to_string(level)));
      std::string t = "<sdf version='1.9'><model name='t" + std::to_string(level) + "'>\n";
      if (level < 7)
        for (int i = 0; i < 20; ++i) t += "<include merge='true'><uri>model://t" + std::to_string(level + 1) + "</uri></include>\n";
      t += "</model></sdf>\n";
      std::ofstream(root / ("t" + std::to_string(level)) / "model.sdf") << t;
    }
    CHECK_THAT(error_of((root / "t0" / "model.sdf").string(), with_path(root.string())),
               Catch::Contains("more than 256 files read for one model"));
    fs::remove_all(root);
  }
  // kMaxSdfBytes = 16 MiB: leaves of 1 MiB each (the per-file limit); with the x500's 7 kB, 15
  // leaves stay below 16 MiB and 16 pass it.
  {
    const fs::path f = x500_with_includes("bytes", 15, 1u << 20);
    CHECK(load_sdf_model(f.string(), with_path(f.parent_path().parent_path().string())).files.size() == 17);
  }
  {
    const fs::path f = x500_with_includes("bytes", 16, 1u << 20);
    CHECK_THAT(error_of(f.string(), with_path(f.parent_path().parent_path().string())),
               Catch::Contains("more than 16 MiB read for one model"));
  }
}

TEST_CASE("urdf: links and joints are bounded, at and past the bound", "[import][sdf][urdf][limits]") {
  // kMaxSdfElements = 2000 counted as links + joints: the x500 URDF plus a chain of dummy links,
  // each hung on the previous one by a fixed joint (the quadratic case of the hardening report).
  std::ifstream in(kSdf + "x500.urdf");
  const std::string base((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t links0 = 6, joints0 = 5;  // the <link> and <joint> children of <robot> in x500.urdf
  auto with_chain = [&](size_t n) {
    std::string t = base, chain;
    for (size_t i = 0; i < n; ++i) {
      chain += "<link name='d" + std::to_string(i) + "'/>\n<joint name='j" + std::to_string(i) + "' type='fixed'><parent link='" +
               (i ? "d" + std::to_string(i - 1) : std::string("base_link")) + "'/><child link='d" + std::to_string(i) +
               "'/><origin xyz='0 0 0.001'/></joint>\n";
    }
    t.insert(t.rfind("</robot>"), chain);
    const fs::path p = fs::temp_directory_path() / ("ftmr_urdf_chain_" + std::to_string(n) + "_" + std::to_string(::getpid()) + ".urdf");
    std::ofstream(p) << t;
    return p;
  };
  const size_t at_bound = (2000 - links0 - joints0) / 2;  // 994 pairs: 6 + 5 + 2 x 994 = 1999 <= 2000
  const fs::path ok = with_chain(at_bound);
  CHECK(load_sdf_model(ok.string()).rotors.size() == 4);
  const fs::path over = with_chain(at_bound + 1);  // 2001
  CHECK_THAT(error_of(over.string()), Catch::Contains("more than 2000 links and joints"));
  fs::remove(ok);
  fs::remove(over);
}
