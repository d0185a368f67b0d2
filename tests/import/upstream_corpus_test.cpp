// Real upstream vehicles (tests/import/data/upstream/README.md: repository, path, commit of each
// file). Every expected number is read off the file by hand and converted in the comment
// (FRD -> FLU: (x, y, z) -> (x, -y, -z); arm = hypot(PX, PY); max thrust = motorConstant *
// maxRotVelocity^2); none comes from running the importer.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <string>

#include "ftmr/import/consistency.hpp"
#include "ftmr/import/convert.hpp"

using namespace ftmr;
using namespace ftmr::import;
using Catch::Matchers::Contains;

namespace {

const std::string kUp = std::string(FTMR_TEST_DIR) + "/data/upstream/";

std::string px4_error(const std::string& file) {
  try {
    (void)load_px4_params(kUp + "px4/" + file);
  } catch (const ImportError& e) {
    return e.what();
  }
  return "no error";
}

std::string sdf_error(const std::string& file) {
  try {
    (void)load_sdf_model(kUp + file);
  } catch (const ImportError& e) {
    return e.what();
  }
  return "no error";
}

/// 1-based line of the first line of `file` containing `text` (read here, independently of the importer).
int line_of(const std::string& file, const std::string& text) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(text) != std::string::npos) return n;
  return -1;
}

void check_vec(const Vec3& v, double x, double y, double z, double tol = 1e-12) {
  CHECK(v.x() == Approx(x).margin(tol));
  CHECK(v.y() == Approx(y).margin(tol));
  CHECK(v.z() == Approx(z).margin(tol));
}

VehicleOverlay overlay(double mass, double inertia, double max_thrust) {
  VehicleOverlay o;
  o.mass = mass;
  o.inertia = Mat3(Vec3::Constant(inertia).asDiagonal());
  o.max_thrust_per_rotor = max_thrust;
  return o;
}

}  // namespace

TEST_CASE("upstream px4: normalised geometries are detected, and say why", "[import][upstream][px4]") {
  // 10044_sihsim_hex: rotors at (0.866, 0.5), (0, 1), ... : hypot(0.866, 0.5) = 0.99998, hypot(0, 1) = 1;
  // all within 1e-3 of 1 -> the unit-circle rule; arm = max hypot = 1 (rotor 1 at (0, 1)).
  const Px4Geometry hex = load_px4_params(kUp + "px4/10044_sihsim_hex");
  REQUIRE(hex.rotors.size() == 6);
  const Px4GeometryScale hs = px4_geometry_scale(hex);
  CHECK(hs.normalised);
  CHECK(hs.arm_length_m == Approx(1.0).epsilon(1e-12));
  CHECK_THAT(hs.why, Contains("every rotor is at hypot(PX, PY) = 1"));
  // 6011_gazebo-classic_typhoon_h480: (0, +-1), (+-0.866025, +-0.5): hypot = 1 and 0.9999997.
  const Px4GeometryScale ts = px4_geometry_scale(load_px4_params(kUp + "px4/6011_gazebo-classic_typhoon_h480"));
  CHECK(ts.normalised);
  CHECK(ts.arm_length_m == Approx(1.0).epsilon(1e-12));
  // 4016_holybro_px4vision and 10040_sihsim_quadx: (+-1, +-1): hypot = sqrt(2) = 1.41421356 each,
  // largest |PX|, |PY| exactly 1 -> the unit-coordinate rule.
  for (const char* f : {"4016_holybro_px4vision", "10040_sihsim_quadx"}) {
    INFO(f);
    const Px4GeometryScale s = px4_geometry_scale(load_px4_params(kUp + "px4/" + f));
    CHECK(s.normalised);
    CHECK(s.arm_length_m == Approx(std::sqrt(2.0)).epsilon(1e-12));
    CHECK_THAT(s.why, Contains("largest |PX|, |PY| is exactly 1"));
  }
  // Real geometries: 12001_octo_cox hypot(0.35, 0.35) = 0.494975; omnicopter hypot(0.14435, 0.14435)
  // = 0.204141; 1042 tiltrotor (refused later, but its positions are metres).
  const Px4GeometryScale octo = px4_geometry_scale(load_px4_params(kUp + "px4/12001_octo_cox"));
  CHECK_FALSE(octo.normalised);
  CHECK(octo.arm_length_m == Approx(std::hypot(0.35, 0.35)).epsilon(1e-12));
  const Px4GeometryScale omni = px4_geometry_scale(load_px4_params(kUp + "px4/10019_gazebo-classic_omnicopter"));
  CHECK_FALSE(omni.normalised);
  CHECK(omni.arm_length_m == Approx(std::hypot(0.14435, 0.14435)).epsilon(1e-12));
  // The shipped x500 script: hypot(0.13, 0.22) = 0.255539.
  CHECK_FALSE(px4_geometry_scale(load_px4_params(std::string(FTMR_DATA_DIR) + "/vehicles/x500/4001_gz_x500")).normalised);

  // Scaling the hexacopter to a 0.25 m arm: k = 0.25 / 1; rotor 0 FRD (0.866, 0.5, 0) -> FLU
  // 0.25 (0.866, -0.5, 0) = (0.2165, -0.125, 0); rotor 1 (0, 1) -> (0, -0.25, 0), KM -0.05 -> cw;
  // rotor 0 KM not given -> PX4's 0.05 -> ccw.
  const std::vector<ImportedRotor> r = rotors_from_px4(scaled(hex, 0.25 / hs.arm_length_m));
  check_vec(r[0].position_B, 0.2165, -0.125, 0.0);
  check_vec(r[1].position_B, 0.0, -0.25, 0.0);
  CHECK(r[0].spin == Spin::kCCW);
  CHECK(r[1].spin == Spin::kCW);
  CHECK_THROWS_WITH(scaled(hex, 0.0), Contains("geometry scale: expected a finite number > 0"));
}

TEST_CASE("upstream px4: the PX4 Vision script with its 'param set-default -s' line", "[import][upstream][px4]") {
  // Line "param set-default -s SER_TEL4_PROTO 34" (not a CA_ parameter) is read past; the
  // geometry: CA_ROTOR0 (1, 1) FRD -> (1, -1, 0) FLU, ccw (KM default 0.05); CA_ROTOR2 (1, -1)
  // -> (1, 1, 0), KM -0.05 -> cw.
  REQUIRE(line_of(kUp + "px4/4016_holybro_px4vision", "param set-default -s SER_TEL4_PROTO 34") > 0);
  const std::vector<ImportedRotor> r = rotors_from_px4(load_px4_params(kUp + "px4/4016_holybro_px4vision"));
  REQUIRE(r.size() == 4);
  check_vec(r[0].position_B, 1, -1, 0);
  check_vec(r[2].position_B, 1, 1, 0);
  CHECK(r[0].spin == Spin::kCCW);
  CHECK(r[2].spin == Spin::kCW);
}

TEST_CASE("upstream px4: coaxial octocopter 12001_octo_cox", "[import][upstream][px4]") {
  const std::vector<ImportedRotor> r = rotors_from_px4(load_px4_params(kUp + "px4/12001_octo_cox"));
  REQUIRE(r.size() == 8);
  // CA_ROTOR0 (0.35, 0.35, -0.05) FRD -> (0.35, -0.35, 0.05) FLU (the upper rotor), KM default -> ccw;
  // CA_ROTOR5 (0.35, 0.35, 0.05) -> (0.35, -0.35, -0.05) (the lower one, same axis), KM -0.05 -> cw.
  check_vec(r[0].position_B, 0.35, -0.35, 0.05);
  check_vec(r[5].position_B, 0.35, -0.35, -0.05);
  CHECK(r[0].spin == Spin::kCCW);
  CHECK(r[5].spin == Spin::kCW);
  // CA_ROTOR1 (0.35, -0.35, -0.05) -> (0.35, 0.35, 0.05), KM -0.05 -> cw; CA_ROTOR4 below it, ccw.
  check_vec(r[1].position_B, 0.35, 0.35, 0.05);
  check_vec(r[4].position_B, 0.35, 0.35, -0.05);
  CHECK(r[1].spin == Spin::kCW);
  CHECK(r[4].spin == Spin::kCCW);
  for (const ImportedRotor& x : r) {
    check_vec(x.axis_B, 0, 0, 1);  // AX/AY/AZ default (0, 0, -1) FRD -> up
    CHECK(x.moment_ratio == 0.05);
    CHECK_FALSE(x.reversible);
  }
}

TEST_CASE("upstream px4: the omnicopter's CA_R_REV = 255 makes all eight rotors reversible", "[import][upstream][px4]") {
  const Px4Geometry g = load_px4_params(kUp + "px4/10019_gazebo-classic_omnicopter");
  REQUIRE(g.rotors.size() == 8);
  CHECK(g.reversible_mask == 255);  // 0b11111111: bits 0..7
  // CA_ROTOR0: P (0.14435, -0.14435, -0.14435) FRD -> (0.14435, 0.14435, 0.14435) FLU;
  // A (-0.788675, -0.211325, -0.57735) -> (-0.788675, 0.211325, 0.57735), |A|^2 = 0.622008 +
  // 0.044658 + 0.333333 = 0.999999 (unit to 1e-6).
  const std::vector<ImportedRotor> r = rotors_from_px4(g);
  check_vec(r[0].position_B, 0.14435, 0.14435, 0.14435);
  check_vec(r[0].axis_B, -0.788675, 0.211325, 0.57735, 1e-6);
  // The airframe with the classic model's numbers (mass 1.5 kg, I = 0.085225 kg m^2,
  // 2.50972e-05 * 1100^2 = 30.367612 N): command range [-30.367612, 30.367612] N for every rotor.
  AirframeLabel label;
  label.name = "omnicopter";
  const Airframe a = airframe_from_px4(g, overlay(1.5, 0.085225, 30.367612), label);
  for (const Rotor& rot : a.rotors) {
    CHECK(rot.command_max == Approx(30.367612).epsilon(1e-12));
    CHECK(rot.command_min == Approx(-30.367612).epsilon(1e-12));
  }
  // The plausibility gate warns of no downward axis: the thrust-weighted sum of the eight unit
  // axes is ~0 (omnidirectional), and every rotor is reversible.
  CHECK(check_plausibility(a).warnings.empty());
}

TEST_CASE("upstream px4: refusals name the parameter and the fix", "[import][upstream][px4][errors]") {
  // 1042_gazebo-classic_tiltrotor: CA_ROTOR0_TILT 1 with CA_SV_TL_COUNT 2 (a defined tilt servo).
  const int tilt_line = line_of(kUp + "px4/1042_gazebo-classic_tiltrotor", "CA_ROTOR0_TILT");
  REQUIRE(tilt_line > 0);
  CHECK_THAT(px4_error("1042_gazebo-classic_tiltrotor"),
             Contains("1042_gazebo-classic_tiltrotor:" + std::to_string(tilt_line) +
                      ": CA_ROTOR0_TILT: tilt servo 1: tilting rotors are not supported"));
  // 10030_gazebo-classic_px4vision only sources 4016_holybro_px4vision (line of ". ${R}etc/...").
  const int src_line = line_of(kUp + "px4/10030_gazebo-classic_px4vision", "4016_holybro_px4vision");
  const std::string e = px4_error("10030_gazebo-classic_px4vision");
  CHECK_THAT(e, Contains("CA_ROTOR_COUNT: required parameter is missing"));
  CHECK_THAT(e, Contains("line " + std::to_string(src_line) +
                         ": sources ${R}etc/init.d/airframes/4016_holybro_px4vision: import that file"));
}

TEST_CASE("upstream sdf: gz-sim and Gazebo-classic models", "[import][upstream][sdf]") {
  SECTION("gz omnicopter: eight tilted rotors, not reversible in the file") {
    const SdfModel m = load_sdf_model(kUp + "gz/omnicopter/model.sdf");
    REQUIRE(m.rotors.size() == 8);
    CHECK(m.mass == 1.5);
    CHECK(m.inertia(0, 0) == 0.085225);
    // rotor_0 pose 0.1 0.1 0.1 -0.350879 -0.908651 0.172719: position (0.1, 0.1, 0.1); its
    // joint axis is written (expressed in the model frame) as (-0.788675, 0.211325, 0.57735):
    // the link's +z must be that direction (to the 6 digits of the rpy).
    check_vec(m.rotors[0].position_B, 0.1, 0.1, 0.1);
    check_vec(m.rotors[0].axis_B, -0.788675, 0.211325, 0.57735, 2e-6);
    CHECK(m.rotors[0].max_thrust() == Approx(2.50972e-05 * 1100.0 * 1100.0).epsilon(1e-12));  // 30.367612 N
    for (const SdfRotor& r : m.rotors) CHECK_FALSE(r.reversible);
  }
  SECTION("classic omnicopter: <reversible>true</reversible> gives command_min = -max thrust") {
    const SdfModel m = load_sdf_model(kUp + "classic/omnicopter/omnicopter.sdf");
    REQUIRE(m.rotors.size() == 8);
    AirframeLabel label;
    label.name = "omnicopter";
    const Airframe a = airframe_from_sdf(m, label);
    for (const Rotor& r : a.rotors) {
      CHECK(r.command_max == Approx(30.367612).epsilon(1e-12));  // 2.50972e-05 * 1100^2
      CHECK(r.command_min == Approx(-30.367612).epsilon(1e-12));
    }
    CHECK(check_plausibility(a).warnings.empty());  // no "axis points down" on an omnidirectional vehicle
  }
  SECTION("classic px4vision: the model://gps include is skipped with a warning") {
    const SdfModel m = load_sdf_model(kUp + "classic/px4vision/px4vision.sdf");
    REQUIRE(m.rotors.size() == 4);
    REQUIRE(m.warnings.size() == 1);
    CHECK_THAT(m.warnings[0], Contains("px4vision.sdf:" + std::to_string(line_of(kUp + "classic/px4vision/px4vision.sdf",
                                                                                  "<uri>model://gps</uri>")) +
                                       ": include/uri: skipped: cannot resolve \"model://gps\""));
    // rotor_0 pose (0.0935, -0.107, 0.03); 8.54858e-06 * 1100^2 = 10.3437818 N.
    check_vec(m.rotors[0].position_B, 0.0935, -0.107, 0.03);
    CHECK(m.rotors[0].max_thrust() == Approx(10.3437818).epsilon(1e-9));
  }
  SECTION("classic iris_hitl: the nested <model name='gps0'> is skipped") {
    const SdfModel m = load_sdf_model(kUp + "classic/iris_hitl/iris_hitl.sdf");
    REQUIRE(m.rotors.size() == 4);
    REQUIRE(m.warnings.size() == 1);
    CHECK_THAT(m.warnings[0], Contains("model gps0: skipped: a nested model without motor plugins"));
    // rotor_0 (0.13, -0.22, 0.023), ccw; 5.84e-06 * 1100^2 = 7.0664 N.
    check_vec(m.rotors[0].position_B, 0.13, -0.22, 0.023);
    CHECK(m.rotors[0].spin == Spin::kCCW);
    CHECK(m.rotors[0].max_thrust() == Approx(7.0664).epsilon(1e-12));
  }
  SECTION("classic typhoon_h480 (rendered): a hexacopter with model://sonar and model://gps skipped") {
    const SdfModel m = load_sdf_model(kUp + "classic/typhoon_h480/typhoon_h480.sdf");
    REQUIRE(m.rotors.size() == 6);
    CHECK(m.warnings.size() == 2);
    CHECK(m.mass == 2.02);
    // base_link's centre of mass at (0.001005, 0, -0.0090035); rotor_0 link at (-0.00187896,
    // -0.242705, 0.0822169): in B, (-0.00187896 - 0.001005, -0.242705, 0.0822169 + 0.0090035).
    check_vec(m.rotors[0].position_B, -0.00288396, -0.242705, 0.0912204);
    check_vec(m.rotors[0].axis_B, 0, 0, 1);  // yaw -2.094 only: +z stays up
    CHECK(m.rotors[0].spin == Spin::kCW);
    CHECK(m.rotors[0].max_thrust() == Approx(8.54858e-06 * 1500.0 * 1500.0).epsilon(1e-12));  // 19.234305 N
  }
}

TEST_CASE("upstream sdf: tilting rotors and templates are refused with the fix", "[import][upstream][sdf][errors]") {
  // gz tiltrotor: rotor_0 hangs on rotor_0_joint from motor_0, which hangs on the revolute
  // motor_0_joint from base_link (a tilt servo).
  const std::string tilt = sdf_error("gz/tiltrotor/model.sdf");
  CHECK_THAT(tilt, Contains("model.sdf:" + std::to_string(line_of(kUp + "gz/tiltrotor/model.sdf", "<joint name='motor_0_joint'")) +
                            ": joint motor_0_joint: tilting rotor: the link rotor_0 of motorNumber 0"));
  CHECK_THAT(tilt, Contains("make this joint type=\"fixed\""));
  CHECK_THAT(tilt, Contains("include/uri: skipped: cannot resolve \"model://airspeed\""));  // listed with the error
  // gz omniquad: rotors on tilt_arm_i_joint of omniquad_base (found through the merged include).
  SdfOptions o;
  o.model_path = {kUp + "gz"};
  std::string omniquad = "no error";
  try {
    (void)load_sdf_model(kUp + "gz/omniquad/model.sdf", o);
  } catch (const ImportError& e) {
    omniquad = e.what();
  }
  CHECK_THAT(omniquad, Contains("tilting rotor: the link rotor_1 of motorNumber 0"));
  CHECK_THAT(omniquad, Contains("tilt_arm_1_joint"));
  // classic iris.sdf.jinja: a template.
  const std::string jinja = sdf_error("classic/iris/iris.sdf.jinja");
  CHECK_THAT(jinja, Contains("iris.sdf.jinja: file: a Jinja template"));
  CHECK_THAT(jinja, Contains("python3 scripts/jinja_gen.py"));
}

TEST_CASE("upstream --check: a normalised PX4 geometry is the model's up to one factor", "[import][upstream][check]") {
  // 4016_holybro_px4vision against gz px4vision: PX4 (1, -1, 0) FLU vs (0.0935, -0.107, 0.03) for
  // rotor 1 (the others by symmetry). Perpendicular to the vertical axes: (1, -1) vs (0.0935,
  // -0.107); k = sum q_a.q_b / sum |q_a|^2 = 4 (0.0935 + 0.107) / (4 * 2) = 0.10025; residual
  // |(0.10025 - 0.0935, -0.10025 + 0.107)| = 0.00675 sqrt(2) = 0.0095459 m < 0.01 m.
  const ConsistencyReport r = compare_rotors(rotors_from_px4(load_px4_params(kUp + "px4/4016_holybro_px4vision")),
                                             rotors_from_sdf(load_sdf_model(kUp + "gz/px4vision/model.sdf")));
  REQUIRE(r.uniform_scale);
  CHECK(*r.uniform_scale == Approx(0.10025).epsilon(1e-12));
  for (const RotorComparison& c : r.rotors) {
    REQUIRE(c.scaled_position_difference_m);
    CHECK(*c.scaled_position_difference_m == Approx(0.00675 * std::sqrt(2.0)).epsilon(1e-9));
    for (const std::string& d : c.differences) CHECK_THAT(d, !Contains("position"));
    // KM 0.05 vs momentConstant 0.06: 0.01 m > 0.002 m, still a difference.
    CHECK_THAT(c.differences.front(), Contains("moment ratio: 0.05 m vs 0.06 m"));
  }
  CHECK_FALSE(r.consistent());

  // 6011 typhoon script against the rendered classic model: per-rotor ratios of the horizontal
  // distances from the centre of mass, e.g. rotor 1 hypot(-0.00288396, -0.242705) / 1 = 0.24272,
  // rotor 3 (0.210391, 0.119762) -> 0.24209, rotor 6 (-0.210401, 0.122762) -> 0.24360: k lies in
  // [0.2420, 0.2436]; the rotors' 0.091 m height above the centre of mass is along their axes.
  const ConsistencyReport t = compare_rotors(
      rotors_from_px4(load_px4_params(kUp + "px4/6011_gazebo-classic_typhoon_h480")),
      rotors_from_sdf(load_sdf_model(kUp + "classic/typhoon_h480/typhoon_h480.sdf")));
  REQUIRE(t.uniform_scale);
  CHECK(*t.uniform_scale > 0.2420);
  CHECK(*t.uniform_scale < 0.2436);
  for (const RotorComparison& c : t.rotors) CHECK(c.spin_a == c.spin_b);

  // Omnicopter script against the classic model: (0.14435, 0.14435, 0.14435) vs (0.1, 0.1, 0.1)
  // (parallel): k = 0.1 / 0.14435 = 0.692761; both reversible; the gz model is not (no element).
  const std::vector<ImportedRotor> omni = rotors_from_px4(load_px4_params(kUp + "px4/10019_gazebo-classic_omnicopter"));
  const ConsistencyReport oc = compare_rotors(omni, rotors_from_sdf(load_sdf_model(kUp + "classic/omnicopter/omnicopter.sdf")));
  REQUIRE(oc.uniform_scale);
  CHECK(*oc.uniform_scale == Approx(0.1 / 0.14435).epsilon(1e-9));
  for (const RotorComparison& c : oc.rotors) CHECK(c.reversible_a == c.reversible_b);
  const ConsistencyReport og = compare_rotors(omni, rotors_from_sdf(load_sdf_model(kUp + "gz/omnicopter/model.sdf")));
  for (const RotorComparison& c : og.rotors) {
    bool rev = false;
    for (const std::string& d : c.differences) rev = rev || d == "reversible: yes vs no";
    CHECK(rev);
  }
}

TEST_CASE("upstream merge: PX4 numbering and spins, the model's geometry and numbers", "[import][upstream][merge]") {
  const Px4Geometry g = load_px4_params(kUp + "px4/4016_holybro_px4vision");
  const SdfModel m = load_sdf_model(kUp + "gz/px4vision/model.sdf");
  AirframeLabel label;
  label.name = "px4vision";
  const MergeResult r = merge_px4_with_sdf(g, m, label);
  REQUIRE(r.airframe.num_rotors() == 4);
  // Rotor 1: the model's rotor_0 (0.0935, -0.107, 0.03), 8.54858e-06 * 1000^2 = 8.54858 N, moment
  // ratio 0.06 (not PX4's 0.05); PX4's spin ccw (KM default 0.05) = the model's.
  check_vec(r.airframe.rotors[0].position_B, 0.0935, -0.107, 0.03);
  CHECK(r.airframe.rotors[0].command_max == Approx(8.54858).epsilon(1e-12));
  CHECK(r.airframe.rotors[0].moment_ratio == 0.06);
  CHECK(r.airframe.rotors[0].spin == Spin::kCCW);
  CHECK(r.airframe.rotors[2].spin == Spin::kCW);  // CA_ROTOR2_KM -0.05
  CHECK(r.airframe.body.mass == 1.5);
  // Disagreements: the factor 0.10025 and the four moment ratios.
  REQUIRE(r.disagreements.size() == 5);
  CHECK_THAT(r.disagreements[0], Contains("divided by k = 0.10025"));
  CHECK_THAT(r.disagreements[1], Contains("rotor 1 (CA_ROTOR0 / motorNumber 0 (rotor_0)): moment ratio"));
  CHECK_THAT(r.disagreements[1], Contains("the model's used"));
  // Different rotor counts are refused.
  const Px4Geometry hex = load_px4_params(kUp + "px4/10044_sihsim_hex");
  CHECK_THROWS_WITH(merge_px4_with_sdf(hex, m, label), Contains("cannot merge: 6 PX4 rotors (CA_ROTOR_COUNT) vs 4 motor plugins"));
}
