// Tests of the vehicle-derived planner values (optim/vehicle_defaults.hpp): the margin text, and
// that no default is a Table 1 number: the values follow the vehicle under scalings whose effect
// is known by hand (docs/vehicle-defaults.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/optim/vehicle_defaults.hpp"
#include "ftmr/planner/quad_fault_model.hpp"

using namespace ftmr;

namespace {

QuadFaultModel test_vehicle(const std::string& name) {
  const std::string path = std::string(FTMR_TEST_DIR) + "/../scenario/data/vehicles/" + name + ".toml";
  const QuadFaultModelResult r = quad_fault_model(load_airframe(path), 3);
  if (!r) throw std::runtime_error(name + ": " + r.message);
  return r.model;
}

/// The vehicle with mass, inertia, rotor limit and both drags multiplied by s (arm and b kept).
/// Hand derivation: (B.4) A r^2 + B r - C = 0 has A = 2 (I_z - I_y) tan(phi) / l, B = k_r / b and
/// C = m g / cos(phi) all multiplied by s, so r_PE(phi) is unchanged and every PE thrust, F_max
/// and the margin M(phi) scale by s: the optimum phi_PE is the same. Bound (35) is a ratio of
/// terms that all scale by s (l F_max - beta1 over I_x psi_dot^2; beta1 over beta2 + I_x psi_dot^2)
/// and the PSMP thrusts (inverse dynamics, psmp_amplitude.hpp) scale by s at the same amplitude,
/// so a margin that is a fraction of F_max admits the same amplitude; (F.7) m g a / (2 k_t cos^2)
/// is unchanged.
QuadFaultModel scaled(QuadFaultModel q, double s) {
  q.m *= s;
  q.Ix *= s;
  q.Iy *= s;
  q.Iz *= s;
  q.Fmax *= s;
  q.kt *= s;
  q.kr *= s;
  return q;
}

/// Independent computation of the Remark 4 optimum: the best of a dense pe_sweep grid.
double dense_optimum(const QuadFaultModel& q) {
  const auto rows = pe_sweep(q, 0.0, 1.5, 15001);  // step 1e-4 rad
  double best = -1e300, phi = 0;
  for (const auto& r : rows)
    if (r.feasible && r.margin > best) {
      best = r.margin;
      phi = r.phi;
    }
  return phi;
}

constexpr double kDeg = 3.141592653589793 / 180.0;

}  // namespace

TEST_CASE("parse_thrust_margin: newtons or a percentage of F_max, clear errors", "[optim][vehicle_defaults]") {
  // Source: the format of the --margin flag (optim/vehicle_defaults.hpp).
  const ThrustMargin n = parse_thrust_margin("0.5");
  CHECK(n.unit == ThrustMargin::Unit::kNewton);
  CHECK(n.value == 0.5);
  CHECK(n.newtons(12.0) == 0.5);
  CHECK(parse_thrust_margin("0.5N").value == 0.5);
  CHECK(parse_thrust_margin(" 0.25 N ").value == 0.25);
  const ThrustMargin p = parse_thrust_margin("10%");
  CHECK(p.unit == ThrustMargin::Unit::kFractionOfFmax);
  CHECK(p.value == Approx(0.10).margin(1e-15));
  CHECK(p.newtons(0.16554) == Approx(0.016554).margin(1e-12));  // 10 % of the micro vehicle's F_max
  CHECK(to_string(p) == "10 % of F_max");
  for (const char* bad : {"", "abc", "10%%", "%", "N", "-1", "-5%", "100%", "1e400", "0.5 kg", "nan"})
    CHECK_THROWS_WITH(parse_thrust_margin(bad), Catch::Contains("expected"));
  CHECK_THROWS_WITH(parse_thrust_margin("0.5 kg"), Catch::Contains("got '0.5 kg'"));
  // The default is a fraction (10 %), the same meaning on every vehicle.
  CHECK(ThrustMargin{}.unit == ThrustMargin::Unit::kFractionOfFmax);
  CHECK(ThrustMargin{}.value == 0.10);
}

TEST_CASE("vehicle_defaults: the chosen values follow the vehicle, not Table 1", "[optim][vehicle_defaults]") {
  for (const char* name : {"micro_30g", "mid_800g", "heavy_3kg"}) {
    INFO(name);
    const QuadFaultModel q = test_vehicle(name);
    const VehicleDefaults d = vehicle_defaults(q);
    REQUIRE(d.status == VehicleDefaultsStatus::kOk);
    CHECK(d.phi_pe_optimal);
    // Source: the dense-grid optimum (independent of the solvers), to the grid step.
    CHECK(d.phi_pe == Approx(dense_optimum(q)).margin(2e-4));
    // Source: the default margin is 10 % of this vehicle's F_max (the file's command_max).
    CHECK(d.margin_N == Approx(0.10 * q.Fmax).margin(1e-12));
    // The amplitude is min(0.8 x bound (35), a_margin) and keeps the margin along the PSMP.
    CHECK(d.amplitude == Approx(std::min(0.8 * d.psmp.a_bound, d.psmp.a_margin)).margin(1e-12));
    CHECK(d.psmp.margin_at_a_margin >= d.margin_N - 1e-9);
    CHECK(d.amplitude > 0);
  }
}

TEST_CASE("vehicle_defaults: scaling mass, inertia, thrust and drag keeps phi_PE and the amplitude",
          "[optim][vehicle_defaults]") {
  // Source: hand derivation at scaled() above. With the old absolute 1 N margin the amplitude of
  // the 30 g vehicle would instead be "unattainable" (its F_max is 0.166 N).
  const QuadFaultModel q = test_vehicle("micro_30g");
  const VehicleDefaults d1 = vehicle_defaults(q);
  for (double s : {10.0, 100.0}) {
    INFO("scale " << s);
    const VehicleDefaults ds = vehicle_defaults(scaled(q, s));
    REQUIRE(ds.status == VehicleDefaultsStatus::kOk);
    CHECK(ds.phi_pe == Approx(d1.phi_pe).margin(1e-6));
    CHECK(ds.margin_N == Approx(s * d1.margin_N).epsilon(1e-12));
    CHECK(ds.pe_margin_N == Approx(s * d1.pe_margin_N).epsilon(1e-6));
    CHECK(ds.psmp.a_bound == Approx(d1.psmp.a_bound).epsilon(1e-6));
    CHECK(ds.amplitude == Approx(d1.amplitude).epsilon(1e-4));
    CHECK(ds.mean_speed == Approx(d1.mean_speed).epsilon(1e-4));
  }
  VehicleDefaultsOptions absolute;
  absolute.margin = parse_thrust_margin("1N");
  CHECK(vehicle_defaults(q, absolute).status == VehicleDefaultsStatus::kNoAmplitude);
}

TEST_CASE("vehicle_defaults: a stronger rotor moves the optimum with the vehicle", "[optim][vehicle_defaults]") {
  // Raising only F_max changes the margin trade-off: the derived phi_PE is the new vehicle's own
  // dense-grid optimum (independent computation), and the margin is 10 % of the new F_max.
  QuadFaultModel q = test_vehicle("mid_800g");
  const VehicleDefaults d1 = vehicle_defaults(q);
  q.Fmax *= 1.5;
  const VehicleDefaults d2 = vehicle_defaults(q);
  REQUIRE(d2.status == VehicleDefaultsStatus::kOk);
  CHECK(d2.phi_pe == Approx(dense_optimum(q)).margin(2e-4));
  CHECK(std::abs(d2.phi_pe - d1.phi_pe) > 1 * kDeg);
  CHECK(d2.margin_N == Approx(0.10 * q.Fmax).margin(1e-12));
}

TEST_CASE("vehicle_defaults: a given phi_PE is kept or refused with the range", "[optim][vehicle_defaults]") {
  const QuadFaultModel q = test_vehicle("heavy_3kg");
  VehicleDefaultsOptions o;
  o.phi_pe = 1 * kDeg;  // below the range: 2 F_max < m g (tests/scenario/data/vehicles/heavy_3kg.toml notes)
  const VehicleDefaults d = vehicle_defaults(q, o);
  CHECK(d.status == VehicleDefaultsStatus::kPhiPeOutsideRange);
  CHECK_THAT(d.message, Catch::Contains("outside the allowable range"));
  CHECK(d.optimum.range.phi_min > 1 * kDeg);
  o.phi_pe = 20 * kDeg;  // inside (hand check in the vehicle's notes: F1 = 11.7 N <= 14 N)
  const VehicleDefaults g = vehicle_defaults(q, o);
  CHECK(g.phi_pe == 20 * kDeg);
  CHECK_FALSE(g.phi_pe_optimal);
  VehicleDefaultsOptions bad;
  bad.margin.value = 1.5;  // 150 % of F_max
  CHECK_THROWS_WITH(vehicle_defaults(q, bad), Catch::Contains("VehicleDefaultsOptions.margin.value"));
}
