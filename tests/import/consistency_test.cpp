// Consistency check between two descriptions (import/consistency.hpp). Expected differences: the
// published x500 numbers (data/vehicles/x500/README.md), worked out by hand in the comments.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "ftmr/import/consistency.hpp"

using namespace ftmr;
using namespace ftmr::import;

namespace {

const std::string kX500 = std::string(FTMR_DATA_DIR) + "/vehicles/x500/";

std::vector<ImportedRotor> px4() { return rotors_from_px4(load_px4_params(kX500 + "4001_gz_x500")); }
std::vector<ImportedRotor> gz() {
  SdfOptions o;
  o.model_path = {kX500 + "models"};
  return rotors_from_sdf(load_sdf_model(kX500 + "models/x500/model.sdf", o));
}

}  // namespace

TEST_CASE("consistency: PX4's x500 parameters and the Gazebo x500 disagree on every rotor", "[import][check]") {
  const ConsistencyReport r = compare_rotors(px4(), gz());
  CHECK_FALSE(r.consistent());
  CHECK(r.differences.empty());  // both have 4 rotors
  REQUIRE(r.rotors.size() == 4);
  CHECK(r.rotors_differing == 4);
  // Rotor 1: PX4 (0.13, -0.22, 0) vs Gazebo (0.174, -0.174, 0.06):
  // |dp| = sqrt(0.044^2 + 0.046^2 + 0.06^2) = sqrt(0.001936 + 0.002116 + 0.0036) = sqrt(0.007652).
  CHECK(r.rotors[0].position_difference_m == Approx(std::sqrt(0.007652)).epsilon(1e-12));
  // Rotor 2: (-0.13, 0.20, 0) vs (-0.174, 0.174, 0.06): sqrt(0.044^2 + 0.026^2 + 0.06^2) = sqrt(0.006212).
  CHECK(r.rotors[1].position_difference_m == Approx(std::sqrt(0.006212)).epsilon(1e-12));
  for (const RotorComparison& c : r.rotors) {
    CHECK(c.index_a == c.index_b);
    CHECK(c.nearest_b == c.index_b);  // numbering agrees: each PX4 rotor's nearest Gazebo rotor has its number
    CHECK(c.spin_a == c.spin_b);
    CHECK(c.axis_angle_rad == 0.0);
    CHECK(c.relative_thrust_a == 1.0);
    CHECK(c.relative_thrust_b == 1.0);
    CHECK(c.moment_ratio_a == 0.05);
    CHECK(c.moment_ratio_b == 0.016);
    REQUIRE(c.differences.size() == 2);  // position and moment ratio (0.034 m > 0.002 m)
    CHECK_THAT(c.differences[0], Catch::StartsWith("position: "));
    CHECK_THAT(c.differences[1], Catch::StartsWith("moment ratio: 0.05 m vs 0.016 m"));
  }
}

TEST_CASE("consistency: a description agrees with itself, and tolerances decide", "[import][check]") {
  const ConsistencyReport same = compare_rotors(gz(), gz());
  CHECK(same.consistent());
  CHECK(same.rotors_differing == 0);
  ConsistencyOptions loose;
  loose.position_tolerance_m = 0.1;   // above the largest x500 gap, sqrt(0.007652) = 0.0875 m
  loose.moment_ratio_tolerance_m = 0.04;  // above 0.034 m
  CHECK(compare_rotors(px4(), gz(), loose).consistent());
  ConsistencyOptions bad;
  bad.axis_tolerance_rad = 0;
  CHECK_THROWS_AS(compare_rotors(px4(), gz(), bad), std::invalid_argument);
}

TEST_CASE("consistency: swapped numbering, a flipped spin, a tilted axis and a missing rotor", "[import][check]") {
  std::vector<ImportedRotor> a = gz(), b = gz();
  std::swap(b[0], b[2]);          // motor 0 and motor 2 swapped
  b[1].spin = Spin::kCW;          // motor 1 flipped
  b[3].axis_B = Vec3(std::sin(0.1), 0, std::cos(0.1));  // 0.1 rad = 5.73 deg > 1 deg
  const ConsistencyReport by_number = compare_rotors(a, b);
  CHECK(by_number.rotors_differing == 4);
  CHECK(by_number.rotors[0].nearest_b == 2);
  CHECK_THAT(by_number.rotors[0].differences[0], Catch::Contains("nearest rotor of the other description: motorNumber 0"));
  ConsistencyOptions o;
  o.matching = RotorMatching::kByPosition;
  const ConsistencyReport by_position = compare_rotors(a, b, o);
  REQUIRE(by_position.rotors.size() == 4);
  CHECK(by_position.rotors[0].index_b == 2);  // found by position
  CHECK(by_position.rotors[2].index_b == 0);
  CHECK(by_position.rotors[0].differences.empty());
  CHECK(by_position.rotors[1].differences == std::vector<std::string>{"spin: ccw vs cw"});
  CHECK(by_position.rotors[3].axis_angle_rad == Approx(0.1).epsilon(1e-12));
  CHECK(by_position.rotors_differing == 2);
  b.pop_back();
  const ConsistencyReport fewer = compare_rotors(a, b, o);
  CHECK(fewer.differences == std::vector<std::string>{"rotor count: 4 vs 3"});
  CHECK(fewer.rotors.size() == 3);
  CHECK_FALSE(fewer.consistent());
}

TEST_CASE("consistency: positions one factor apart are reported as a uniform scale, not as differences", "[import][check][scale]") {
  // B = the x500 PX4 rotors with every position times 3 and 0.05 m added along the (vertical)
  // axis: perpendicular parts q_B = 3 q_A exactly, so k = 3 and every residual is 0; the axial
  // offset gives no moment and is not compared.
  const std::vector<ImportedRotor> a = px4();
  std::vector<ImportedRotor> b = a;
  for (ImportedRotor& r : b) r.position_B = 3.0 * r.position_B + 0.05 * r.axis_B;
  const ConsistencyReport r = compare_rotors(a, b);
  REQUIRE(r.uniform_scale);
  CHECK(*r.uniform_scale == Approx(3.0).epsilon(1e-12));
  CHECK(r.consistent());  // nothing else differs
  for (const RotorComparison& c : r.rotors) CHECK(*c.scaled_position_difference_m == Approx(0.0).margin(1e-12));
  // One rotor off the common factor by 2 cm (> 0.01 m): no uniform scale, positions differ.
  b[1].position_B.x() += 0.02;
  const ConsistencyReport off = compare_rotors(a, b);
  CHECK_FALSE(off.uniform_scale);
  CHECK_FALSE(off.consistent());
  // A factor within 1 % of 1 is no scale: the ordinary position comparison applies. (On a 25.6 m
  // arm, 100 x the x500's 0.2555 m, a factor 1.005 moves each rotor 0.128 m > 0.01 m.)
  std::vector<ImportedRotor> big = a, near = a;
  for (ImportedRotor& x : big) x.position_B *= 100.0;
  for (ImportedRotor& x : near) x.position_B *= 100.5;
  const ConsistencyReport nr = compare_rotors(big, near);
  CHECK_FALSE(nr.uniform_scale);
  CHECK(nr.rotors_differing == 4);
  // Reversibility is compared: one rotor reversible on one side only.
  std::vector<ImportedRotor> rev = a;
  rev[2].reversible = true;
  const ConsistencyReport rr = compare_rotors(a, rev);
  REQUIRE(rr.rotors[2].differences.size() == 1);
  CHECK(rr.rotors[2].differences[0] == "reversible: no vs yes");
}
