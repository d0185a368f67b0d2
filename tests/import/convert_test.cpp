// FRD -> FLU conversion (import/convert.hpp). The reference is PX4's own effectiveness formula
// (ActuatorEffectivenessRotors::computeEffectivenessMatrix): column i = [CT (p x a) - CT KM a;
// CT a] in FRD, evaluated here independently of the importer and mapped to FLU by T = diag(1, -1, -1)
// on the moment and on the force (docs/importers.md "Frame conversion").
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cstdio>
#include <random>
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/core/effectiveness.hpp"
#include "ftmr/import/convert.hpp"

using namespace ftmr;
using namespace ftmr::import;

namespace {

const std::string kX500 = std::string(FTMR_DATA_DIR) + "/vehicles/x500/";

VehicleOverlay overlay(double max_thrust = 10.0) {
  VehicleOverlay o;
  o.mass = 1.0;
  o.inertia = Vec3(0.01, 0.012, 0.02).asDiagonal().toDenseMatrix();
  o.max_thrust_per_rotor = max_thrust;
  return o;
}

struct Frd {
  Vec3 p, a;
  double ct, km;
};

/// PX4's column in FRD (rows moment, force), per unit normalised command.
Vec6 px4_column(const Frd& r) {
  const Vec3 a = r.a.normalized();
  Vec6 c;
  c.head<3>() = r.ct * r.p.cross(a) - r.ct * r.km * a;
  c.tail<3>() = r.ct * a;
  return c;
}

std::string mission_planner(const std::vector<Frd>& rotors) {
  std::string s = "CA_ROTOR_COUNT," + std::to_string(rotors.size()) + "\n";
  char buf[64];
  for (size_t i = 0; i < rotors.size(); ++i) {
    const Frd& r = rotors[i];
    const std::pair<const char*, double> kv[] = {{"PX", r.p.x()}, {"PY", r.p.y()}, {"PZ", r.p.z()}, {"AX", r.a.x()},
                                                 {"AY", r.a.y()}, {"AZ", r.a.z()}, {"CT", r.ct},     {"KM", r.km}};
    for (const auto& [k, v] : kv) {
      std::snprintf(buf, sizeof buf, "%.17g", v);
      s += "CA_ROTOR" + std::to_string(i) + "_" + k + "," + buf + "\n";
    }
  }
  return s;
}

}  // namespace

TEST_CASE("convert: x500 rotor 0 by hand", "[import][convert]") {
  // CA_ROTOR0: p = (0.13, 0.22, 0) FRD, a = (0, 0, -1), KM = +0.05 (CCW).
  // PX4 moment per unit CT: p x a - KM a = (-0.22, 0.13, 0) + (0, 0, 0.05); FLU (T = diag(1,-1,-1)):
  // (-0.22, -0.13, -0.05). Physically: the front-right rotor pushing up rolls left (-x) and pitches
  // nose down (-y, FLU), and a CCW propeller turns the body clockwise seen from above (-z).
  const Airframe a = airframe_from_px4(load_px4_params(kX500 + "4001_gz_x500"), overlay(), {"x", "s", ""});
  const Rotor& r = a.rotors[0];
  CHECK(r.position_B == Vec3(0.13, -0.22, 0.0));
  CHECK(r.axis_B == Vec3(0.0, 0.0, 1.0));
  CHECK(r.spin == Spin::kCCW);
  CHECK(r.moment_ratio == 0.05);
  const WrenchMap W = effectiveness(a);
  CHECK((W.col(0).head<3>() - Vec3(-0.22, -0.13, -0.05)).norm() < 1e-15);
  CHECK(a.rotors[2].spin == Spin::kCW);  // KM = -0.05
  // Equal CT: every rotor gets the full 10 N.
  for (const Rotor& q : a.rotors) CHECK(q.command_max == 10.0);
}

TEST_CASE("convert: imported matrix equals PX4's formula in FRD mapped to FLU (random geometries)", "[import][convert]") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Eigen::DiagonalMatrix<double, 3> T(1.0, -1.0, -1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 4 + trial % 9;
    std::vector<Frd> rotors;
    for (int i = 0; i < n; ++i) {
      Frd r;
      const double ang = 2 * M_PI * i / n;
      r.p = Vec3(0.3 * std::cos(ang) + 0.05 * U(rng), 0.3 * std::sin(ang) + 0.05 * U(rng), 0.05 * U(rng));
      r.a = Vec3(0.5 * U(rng), 0.5 * U(rng), -1.0 + 0.3 * U(rng)) * (1.0 + 2.0 * (U(rng) + 1.0));  // not unit
      r.ct = 4.0 + 3.0 * (U(rng) + 1.0);
      r.km = (U(rng) < 0 ? -1.0 : 1.0) * (0.01 + 0.05 * (U(rng) + 1.0));
      rotors.push_back(r);
    }
    double ct_max = 0;
    for (const Frd& r : rotors) ct_max = std::max(ct_max, r.ct);
    const double f_max = 12.0;
    const Airframe a = airframe_from_px4(parse_px4_params(mission_planner(rotors), "rand"), overlay(f_max), {"r", "s", ""});
    const WrenchMap W = effectiveness(a);
    for (int i = 0; i < n; ++i) {
      const Frd& r = rotors[static_cast<size_t>(i)];
      const Vec6 c = px4_column(r);
      // Full-command wrench: ftmr column times command_max_i; PX4 column times newtons per CT
      // unit, f_max / ct_max (command_max_i = f_max CT_i / ct_max).
      Vec6 expected;
      expected.head<3>() = T * c.head<3>() * (f_max / ct_max);
      expected.tail<3>() = T * c.tail<3>() * (f_max / ct_max);
      const Vec6 got = W.col(i) * a.rotors[static_cast<size_t>(i)].command_max;
      INFO("trial " << trial << " rotor " << i);
      CHECK((got - expected).norm() < 1e-12 * expected.norm());
    }
  }
}

TEST_CASE("convert: max thrust scales with CT relative to the largest", "[import][convert]") {
  const Px4Geometry g = parse_px4_params(
      "CA_ROTOR_COUNT,4\nCA_ROTOR0_PX,0.2\nCA_ROTOR0_CT,8\nCA_ROTOR1_PY,0.2\nCA_ROTOR1_CT,4\n"
      "CA_ROTOR2_PX,-0.2\nCA_ROTOR2_CT,6\nCA_ROTOR3_PY,-0.2\nCA_ROTOR3_CT,8\n",
      "ct");
  const Airframe a = airframe_from_px4(g, overlay(10.0), {"ct", "s", ""});
  // 10 N * CT / 8.
  CHECK(a.rotors[0].command_max == 10.0);
  CHECK(a.rotors[1].command_max == 5.0);
  CHECK(a.rotors[2].command_max == 7.5);
  CHECK(a.rotors[3].command_max == 10.0);
  const auto rel = rotors_from_px4(g);
  CHECK(rel[1].relative_thrust == 0.5);
}

TEST_CASE("convert: missing mass, inertia or thrust is an error naming it", "[import][convert][errors]") {
  const Px4Geometry g = load_px4_params(kX500 + "4001_gz_x500");
  VehicleOverlay o = overlay();
  o.mass.reset();
  CHECK_THROWS_WITH(airframe_from_px4(g, o, {"x", "s", ""}), Catch::StartsWith("mass: required") && Catch::Contains("--mass"));
  o = overlay();
  o.inertia.reset();
  CHECK_THROWS_WITH(airframe_from_px4(g, o, {"x", "s", ""}), Catch::StartsWith("inertia: required") && Catch::Contains("--inertia"));
  o = overlay();
  o.max_thrust_per_rotor.reset();
  CHECK_THROWS_WITH(airframe_from_px4(g, o, {"x", "s", ""}),
                    Catch::StartsWith("max_thrust_per_rotor: required") && Catch::Contains("--max-thrust-per-rotor"));
  o = overlay();
  o.mass = -1.0;
  CHECK_THROWS_WITH(airframe_from_px4(g, o, {"x", "s", ""}), Catch::Contains("expected a finite value > 0 kg"));
  // Through the plausibility gate: 1e-7 N per rotor is below its 1e-5 N floor.
  o = overlay(1e-7);
  CHECK_THROWS_WITH(airframe_from_px4(g, o, {"x", "s", ""}), Catch::Contains("plausibility gate"));
  // Fewer than 4 rotors: ftmr's airframe model refuses it.
  const Px4Geometry two = parse_px4_params("CA_ROTOR_COUNT,2\nCA_ROTOR0_PX,1\nCA_ROTOR1_PX,-1\n", "two");
  CHECK_THROWS_WITH(airframe_from_px4(two, overlay(), {"x", "s", ""}), Catch::Contains("at least 4 rotors"));
}

TEST_CASE("convert: overlay file and inertia values", "[import][convert][overlay]") {
  const VehicleOverlay o = load_overlay(kX500 + "px4_overlay.toml");
  CHECK(*o.mass == 2.0);
  CHECK(*o.max_thrust_per_rotor == 8.54858);
  CHECK((*o.inertia).diagonal() == Vec3(0.02166666666666667, 0.02166666666666667, 0.04000000000000001));
  CHECK(!o.gravity);
  CHECK_THAT(o.source, Catch::Contains("x500"));
  const auto err = [](const std::string& text) {
    try {
      (void)parse_overlay(text, "o.toml");
    } catch (const ImportError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(err("mass = 0\n"), Catch::StartsWith("o.toml:1: mass: must be > 0 kg"));
  CHECK_THAT(err("\nmas = 1\n"), Catch::StartsWith("o.toml:2: mas: unknown key"));
  CHECK_THAT(err("inertia = [1, 2]\n"), Catch::StartsWith("o.toml:1: inertia: expected [Ixx, Iyy, Izz]"));
  CHECK_THAT(err("inertia = [1, 2, -3]\n"), Catch::StartsWith("o.toml:1: inertia: must be positive definite"));
  CHECK_THAT(err("inertia = [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]\n"), Catch::StartsWith("o.toml:1: inertia: must be symmetric"));
  CHECK_THAT(err("mass = \"2\"\n"), Catch::StartsWith("o.toml:1: mass: expected a number"));
  CHECK_THAT(err("mass = nan\n"), Catch::StartsWith("o.toml:1: mass: expected a finite number"));
  CHECK_THAT(err("mass = [\n"), Catch::StartsWith("o.toml:") && Catch::Contains("TOML syntax error"));
  CHECK(inertia_from_values({1, 0.1, 0, 0.1, 2, 0, 0, 0, 3}, "--inertia")(0, 1) == 0.1);
  CHECK_THROWS_WITH(inertia_from_values({1, 2}, "--inertia"), Catch::StartsWith("--inertia: expected 3 values"));
  // Flags over the file.
  VehicleOverlay flags;
  flags.mass = 3.0;
  const VehicleOverlay m = merged(o, flags);
  CHECK(*m.mass == 3.0);
  CHECK(*m.max_thrust_per_rotor == 8.54858);
}

TEST_CASE("convert: written airframe reads back through the ordinary loader", "[import][convert]") {
  const Airframe a = airframe_from_px4(load_px4_params(kX500 + "x500.params"), load_overlay(kX500 + "px4_overlay.toml"),
                                       {"x500_px4", "PX4 x500", "notes with \"quotes\" and a\nnew line"});
  const Airframe b = parse_airframe(format_airframe(a), "roundtrip.toml");
  CHECK(b.name == a.name);
  CHECK(b.notes == a.notes);
  CHECK(b.body.mass == a.body.mass);
  CHECK(b.body.inertia == a.body.inertia);
  REQUIRE(b.num_rotors() == a.num_rotors());
  for (int i = 0; i < a.num_rotors(); ++i) {
    const Rotor &ra = a.rotors[static_cast<size_t>(i)], &rb = b.rotors[static_cast<size_t>(i)];
    CHECK(rb.position_B == ra.position_B);
    CHECK((rb.axis_B - ra.axis_B).norm() < 1e-15);
    CHECK(rb.spin == ra.spin);
    CHECK(rb.moment_ratio == ra.moment_ratio);
    CHECK(rb.command_max == ra.command_max);
  }
}
