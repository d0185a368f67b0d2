// PX4 parameter files (import/px4_params.hpp). Expected values are the numbers written in the
// shipped files (data/vehicles/x500/, README there) or in the inline texts below.
#include <catch2/catch.hpp>
#include <string>

#include "ftmr/import/px4_params.hpp"

using namespace ftmr;
using namespace ftmr::import;

namespace {

const std::string kX500 = std::string(FTMR_DATA_DIR) + "/vehicles/x500/";

std::string error_of(const std::string& text) {
  try {
    (void)parse_px4_params(text, "t.params");
  } catch (const ImportError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("px4: the 4001_gz_x500 airframe script as published", "[import][px4]") {
  const Px4Geometry g = load_px4_params(kX500 + "4001_gz_x500");
  CHECK(g.format == "airframe_script");
  REQUIRE(g.rotors.size() == 4);
  // PX, PY, KM of the script (README table); PZ, AX/AY/AZ, CT at PX4's module.yaml defaults.
  const double px[4] = {0.13, -0.13, 0.13, -0.13}, py[4] = {0.22, -0.20, -0.22, 0.20}, km[4] = {0.05, 0.05, -0.05, -0.05};
  for (int i = 0; i < 4; ++i) {
    const Px4Rotor& r = g.rotors[static_cast<size_t>(i)];
    CHECK(r.position_FRD == Vec3(px[i], py[i], 0.0));
    CHECK(r.axis_FRD == Vec3(0.0, 0.0, -1.0));
    CHECK(r.thrust_coefficient == 6.5);
    CHECK(r.moment_ratio == km[i]);
  }
  // 4 rotors x (PZ, AX, AY, AZ, CT) defaulted; TILT is not listed (0 = none).
  CHECK(g.defaulted.size() == 20);
  CHECK(g.ignored_rotor_parameters == 0);
}

TEST_CASE("px4: QGC export and Mission Planner file give the same rotors as the script", "[import][px4]") {
  const Px4Geometry script = load_px4_params(kX500 + "4001_gz_x500");
  const Px4Geometry qgc = load_px4_params(kX500 + "x500.params");
  CHECK(qgc.format == "qgc");
  REQUIRE(qgc.rotors.size() == 4);
  CHECK(qgc.defaulted.empty());                 // the export lists every parameter
  CHECK(qgc.ignored_rotor_parameters == 8 * 9);  // rotors 4..11, 9 parameters each
  for (size_t i = 0; i < 4; ++i) {
    // REAL32: the export holds float(0.13) etc., within 1e-8 of the script's decimals.
    CHECK((qgc.rotors[i].position_FRD - script.rotors[i].position_FRD).norm() < 1e-7);
    CHECK(qgc.rotors[i].moment_ratio == Approx(script.rotors[i].moment_ratio).epsilon(1e-7));
  }
  const Px4Geometry mp = parse_px4_params(
      "# Mission Planner\nCA_ROTOR_COUNT,4\nCA_ROTOR0_PX,0.13\nCA_ROTOR0_PY,0.22\nCA_ROTOR0_KM,0.05\n"
      "CA_ROTOR1_PX,-0.13\nCA_ROTOR1_PY,-0.20\nCA_ROTOR1_KM,0.05\nCA_ROTOR2_PX,0.13\nCA_ROTOR2_PY,-0.22\n"
      "CA_ROTOR2_KM,-0.05\nCA_ROTOR3_PX,-0.13\nCA_ROTOR3_PY,0.20\nCA_ROTOR3_KM,-0.05\nMPC_THR_HOVER,0.6\n",
      "x500.param");
  CHECK(mp.format == "mission_planner");
  REQUIRE(mp.rotors.size() == 4);
  for (size_t i = 0; i < 4; ++i) {
    CHECK(mp.rotors[i].position_FRD == script.rotors[i].position_FRD);
    CHECK(mp.rotors[i].moment_ratio == script.rotors[i].moment_ratio);
  }
}

TEST_CASE("px4: the axis is normalised, CT and a tilted axis are read", "[import][px4]") {
  const Px4Geometry g = parse_px4_params(
      "CA_ROTOR_COUNT,1\nCA_ROTOR0_AX,3\nCA_ROTOR0_AY,0\nCA_ROTOR0_AZ,-4\nCA_ROTOR0_CT,5.5\nCA_ROTOR0_PZ,-0.05\n", "t");
  REQUIRE(g.rotors.size() == 1);
  CHECK(g.rotors[0].axis_FRD.isApprox(Vec3(0.6, 0.0, -0.8), 1e-15));  // (3, 0, -4) / 5
  CHECK(g.rotors[0].thrust_coefficient == 5.5);
  CHECK(g.rotors[0].position_FRD == Vec3(0.0, 0.0, -0.05));
}

TEST_CASE("px4: bad input names the file, line, parameter and condition", "[import][px4][errors]") {
  const std::string head = "CA_ROTOR_COUNT,2\nCA_ROTOR0_PX,0.1\n";
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"CA_ROTOR0_PX,0.1\n", "t.params: CA_ROTOR_COUNT: required parameter is missing"},
      {"CA_ROTOR_COUNT,13\nCA_ROTOR0_PX,1\n", "t.params:1: CA_ROTOR_COUNT: expected an integer 1..12, got 13"},
      {"CA_ROTOR_COUNT,2.5\n", "t.params:1: CA_ROTOR_COUNT: expected an integer 1..12"},
      {head + "CA_ROTOR1_PQ,0.1\n", "t.params:3: CA_ROTOR1_PQ: unknown parameter in the CA_ROTOR namespace (no key PQ"},
      {head + "CA_ROTOR12_PX,0.1\n", "t.params:3: CA_ROTOR12_PX: unknown parameter in the CA_ROTOR namespace (rotor index 12"},
      {head + "CA_ROTORX_PX,0.1\n", "t.params:3: CA_ROTORX_PX: unknown parameter"},
      {head + "CA_ROTOR01_PX,0.1\n", "t.params:3: CA_ROTOR01_PX: unknown parameter in the CA_ROTOR namespace (leading zero"},
      {head + "CA_ROTOR0_PX,0.2\n", "t.params:3: CA_ROTOR0_PX: given twice (first on line 2)"},
      {head, "t.params:1: CA_ROTOR1_*: no parameter of rotor 1 although CA_ROTOR_COUNT = 2"},
      {head + "CA_ROTOR1_PX,abc\n", "t.params:3: CA_ROTOR1_PX: expected a number, got \"abc\""},
      {head + "CA_ROTOR1_PX,nan\n", "t.params:3: CA_ROTOR1_PX: expected a finite number"},
      {head + "CA_ROTOR1_PX,1e999\n", "t.params:3: CA_ROTOR1_PX: expected a finite number"},
      {head + "CA_ROTOR1_AZ,0\n", "t.params:3: CA_ROTOR1_AX/AY/AZ: thrust axis must be non-zero, got (0, 0, 0)"},
      {head + "CA_ROTOR1_CT,0\n", "t.params:3: CA_ROTOR1_CT: must be > 0"},
      {head + "CA_ROTOR1_TILT,1\n", "t.params:3: CA_ROTOR1_TILT: refers to tilt servo 1, which the file does not define (CA_SV_TL_COUNT = not set)"},
      {head + "CA_SV_TL_COUNT,1\nCA_ROTOR1_TILT,2\n", "t.params:4: CA_ROTOR1_TILT: refers to tilt servo 2, which the file does not define (CA_SV_TL_COUNT = 1)"},
      // Fuzz regression: an integral tilt beyond INT_MAX (was UB in the int conversion; the fuzzer's input had 1e101).
      {head + "CA_ROTOR1_TILT,1e10\n", "t.params:3: CA_ROTOR1_TILT: refers to tilt servo 10000000000, which the file does not define (CA_SV_TL_COUNT = not set)"},
      {head + "CA_SV_TL_COUNT,2\nCA_ROTOR1_TILT,2\n", "t.params:4: CA_ROTOR1_TILT: tilt servo 2: tilting rotors are not supported"},
      {head + "CA_ROTOR1_TILT,-1\n", "t.params:3: CA_ROTOR1_TILT: expected 0 (no tilt)"},
      {head + "CA_ROTOR1_PX\n", "t.params:3: row: expected NAME,VALUE"},
      {"1\t1\tCA_ROTOR_COUNT\t4\t6\n1\t1\tCA_ROTOR0_PX\t0.1\n", "t.params:2: row: expected 5 tab-separated fields"},
      {"1\t1\tCA_ROTOR_COUNT\t4\t42\n", "t.params:1: CA_ROTOR_COUNT type: expected a MAVLink parameter type 1..10"},
      {"param set-default CA_ROTOR_COUNT\n", "t.params:1: param set-default: expected \"param set-default [-s] NAME VALUE\""},
      {"param set -s CA_ROTOR_COUNT 4 extra\n", "t.params:1: param set: expected \"param set [-s] NAME VALUE\""},
      {"param set-default CA_ROTOR_COUNT ${N}\n", "t.params:1: CA_ROTOR_COUNT: value \"${N}\" is a shell expression"},
      {"CA_ROTOR_COUNT,1\nCA_ROTOR0_PX,1\nCA_R_REV,2.5\n", "t.params:3: CA_R_REV: expected a bitmask 0..65535"},
      {[] {
         std::string t = "CA_ROTOR_COUNT,1\nCA_ROTOR0_PX,0@,1\n";
         t[t.find('@')] = '\0';
         return t;
       }(),
       "t.params:2: line: contains a NUL byte"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    CHECK_THAT(error_of(c.text), Catch::StartsWith(c.message));
  }
  // Not errors: other parameters, shell lines, trailing comments, blank lines.
  const Px4Geometry ok = parse_px4_params(
      "#!/bin/sh\n. ${R}etc/init.d/rc.mc_defaults\nparam set-default MPC_XY_VEL_MAX 12\n\n"
      "param set-default CA_ROTOR_COUNT 1  # one\nparam set CA_ROTOR0_PX 0.5\nif [ x ]; then\nfi\n",
      "t");
  REQUIRE(ok.rotors.size() == 1);
  CHECK(ok.rotors[0].position_FRD.x() == 0.5);
  // Every form of PX4's param command that sets a value (src/systems_cmd param: "param set
  // [-s] NAME VALUE [fail]", "param set-default [-s] NAME VALUE"), after shell keywords or ";";
  // malformed lines of parameters the importer does not read are ignored.
  const Px4Geometry forms = parse_px4_params(
      "param set-default -s SER_TEL4_PROTO 34\nparam set-default -s CA_ROTOR_COUNT 3\n"
      "param set CA_ROTOR0_PX 0.25 fail\nif true; then param set -s CA_ROTOR1_PX '0.5'; fi\n"
      "true && param set-default CA_ROTOR2_PX \"0.75\"  # quoted\nparam set-default MPC_THR_HOVER\n"
      "param set-default SYS_AUTOSTART ${X}\nparam set-default CA_R_REV 5\n",
      "t");
  REQUIRE(forms.rotors.size() == 3);
  CHECK(forms.rotors[0].position_FRD.x() == 0.25);
  CHECK(forms.rotors[1].position_FRD.x() == 0.5);
  CHECK(forms.rotors[2].position_FRD.x() == 0.75);
  // CA_R_REV = 5 = 0b101: rotors 0 and 2 reversible, rotor 1 not.
  CHECK(forms.reversible_mask == 5);
  CHECK(forms.rotors[0].reversible);
  CHECK_FALSE(forms.rotors[1].reversible);
  CHECK(forms.rotors[2].reversible);
  CHECK_THROWS_WITH(load_px4_params("/no/such/file.params"), Catch::Contains("/no/such/file.params: cannot open"));
  CHECK_THROWS_WITH(load_px4_params(FTMR_DATA_DIR), Catch::Contains("not a regular file"));
}
