// Tests of the vehicle values of a scenario (scenario/vehicle_values.hpp): which keys of a
// scenario file are given or derived, what resolve_vehicle_values sets, and the progress estimate
// (docs/vehicle-defaults.md).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ftmr/core/airframe_io.hpp"
#include "ftmr/optim/phi_pe_optimiser.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"
#include "ftmr/planner/quad_fault_model.hpp"
#include "ftmr/scenario/scenario_file.hpp"
#include "ftmr/scenario/vehicle_values.hpp"

using namespace ftmr;

namespace {

constexpr double kDeg = kScenarioDeg;

std::string vehicle_path(const std::string& name) {
  return std::string(FTMR_TEST_DIR) + "/data/vehicles/" + name + ".toml";
}

/// A waypoint scenario on `airframe` with `planner` as its [planner] table (may be empty).
std::string waypoint_file(const std::string& airframe, const std::string& planner, const std::string& top = "") {
  return "name = \"own\"\nsource = \"test\"\nkind = \"waypoint\"\nairframe = \"" + airframe +
         "\"\nfailed_rotor = 4\ncontrollers = [\"PD\", \"BSC\"]\n" + top +
         "[simulation]\nstep_s = 0.001\nduration_s = 60\n[start]\nposition_m = [0, 0, 3]\n" +
         (planner.empty() ? "" : "[planner]\n" + planner + "\n") +
         "[route]\nwaypoints_m = [[20, 0]]\nsafe_zone_radius_m = 2\nswitching_radius_m = 1.5\n";
}

QuadFaultModel model_of(const Airframe& a) {
  const QuadFaultModelResult r = quad_fault_model(a, 3);
  REQUIRE(r);
  return r.model;
}

}  // namespace

TEST_CASE("Shipped paper scenario II: the paper's values, unchanged by the resolution", "[scenario][vehicle]") {
  ScenarioSpec s = load_scenario_file(std::string(FTMR_DATA_DIR) + "/scenarios/II.toml");
  // Source: data/scenarios/II.toml gives phi_pe_deg = 40, psmp_amplitude = "bound35",
  // asmp_horizon_s = "minimal_certified", bsc_filter_bandwidth_rad_s = 100.
  CHECK(s.vehicle.phi_pe == ValueSource::kGiven);
  CHECK(s.vehicle.amplitude == ValueSource::kPaper);
  CHECK(s.vehicle.horizon_given);
  CHECK(s.vehicle.bsc_filter == ValueSource::kGiven);
  const Airframe a = load_airframe(s.airframe);
  const VehicleValuesReport r = resolve_vehicle_values(s, a);
  CHECK(s.planner.phi_pe == 40 * kDeg);
  CHECK_FALSE(s.planner.asmp_horizon);
  CHECK(std::isinf(s.planner.max_amplitude));
  REQUIRE(s.bsc_filter_bandwidth);
  CHECK(*s.bsc_filter_bandwidth == 100.0);
  CHECK(r.phi_pe_source == ValueSource::kGiven);
  CHECK_FALSE(r.amplitude_cap);
  CHECK(r.lines.size() >= 4);  // phi_PE, horizon, amplitude, BSC filter, progress
  REQUIRE(r.progress);
  // Source: the route (0, 0) -> (25, -10) of II.toml: sqrt(725) m.
  CHECK(r.progress->route_length_m == Approx(std::sqrt(725.0)).epsilon(1e-12));
}

TEST_CASE("A file without vehicle keys: every value derived for the airframe flown", "[scenario][vehicle]") {
  const std::string path = vehicle_path("mid_800g");
  ScenarioSpec s = parse_scenario(waypoint_file(path, ""), "/tmp/own.toml");
  CHECK(s.vehicle.phi_pe == ValueSource::kDerived);
  CHECK(s.vehicle.amplitude == ValueSource::kDerived);
  CHECK_FALSE(s.vehicle.horizon_given);
  CHECK(s.vehicle.bsc_filter == ValueSource::kDerived);
  const Airframe a = load_airframe(path);
  const QuadFaultModel q = model_of(a);
  const VehicleValuesReport r = resolve_vehicle_values(s, a);
  // Source: the Remark 4 optimum of the same vehicle from optimise_phi_pe (both solvers).
  const PhiPeOptimum opt = optimise_phi_pe(q);
  REQUIRE(opt);
  CHECK(s.planner.phi_pe == Approx(opt.phi_opt).margin(1e-4));
  CHECK_FALSE(s.planner.asmp_horizon);
  CHECK(std::isfinite(s.planner.max_amplitude));
  CHECK(s.planner.max_amplitude == r.defaults.psmp.a_margin);
  // Source: the default margin 10 % of F_max = 4.5 N (mid_800g.toml).
  CHECK(r.margin_N == Approx(0.45).epsilon(1e-12));
  // Source: kBscFilterSpinRatio x |psi_dot_PE| at the flown phi_PE (periodic_equilibrium).
  const PeriodicEquilibrium pe = periodic_equilibrium(q, s.planner.phi_pe);
  REQUIRE(s.bsc_filter_bandwidth);
  CHECK(*s.bsc_filter_bandwidth == Approx(10.0 * std::abs(pe.psi_dot)).epsilon(1e-12));
  REQUIRE(r.progress);
  CHECK(r.progress->route_length_m == Approx(20.0).epsilon(1e-12));
  // Hand derivation of the single-leg estimate (vehicle_values.cpp final_leg_time): the planner
  // flies the final leg at v(d) = min(v_max, d / T_f), T_f = m / k_t = 0.8 / 0.25 = 3.2 s, from
  // d0 = 20 m to the 2 m safe zone.
  const double v = r.progress->mean_speed_m_s, T = 3.2, ds = v * T;
  const double leg = ds >= 20.0 ? T * std::log(20.0 / 2.0)
                                : (20.0 - std::max(ds, 2.0)) / v + (ds > 2.0 ? T * std::log(ds / 2.0) : 0.0);
  REQUIRE(r.progress->expected_arrival_s);
  CHECK(*r.progress->expected_arrival_s == Approx(r.progress->start_delay_s + leg).epsilon(1e-9));
  CHECK(r.progress->expected_to_arrive == (*r.progress->expected_arrival_s <= 60.0));
}

TEST_CASE("Scenario-file vehicle keys: paper, optimal, margins, errors", "[scenario][vehicle]") {
  const std::string path = vehicle_path("micro_30g");
  ScenarioSpec p = parse_scenario(waypoint_file(path, "phi_pe_deg = \"paper\"\npsmp_margin = \"0.01N\""), "a.toml");
  CHECK(p.vehicle.phi_pe == ValueSource::kPaper);
  CHECK(p.vehicle.margin.unit == ThrustMargin::Unit::kNewton);
  CHECK(p.vehicle.margin.value == 0.01);
  const VehicleValuesReport r = resolve_vehicle_values(p, load_airframe(path));
  CHECK(p.planner.phi_pe == Approx(40 * kDeg).margin(1e-15));
  CHECK(r.margin_N == 0.01);
  ScenarioSpec o = parse_scenario(waypoint_file(path, "phi_pe_deg = \"optimal\"\npsmp_max_amplitude_deg = 1.5",
                                                "bsc_filter_bandwidth_rad_s = 300\n"),
                                  "b.toml");
  CHECK(o.vehicle.phi_pe == ValueSource::kDerived);
  CHECK(o.vehicle.amplitude == ValueSource::kGiven);
  CHECK(o.planner.max_amplitude == Approx(1.5 * kDeg).margin(1e-15));
  CHECK(o.vehicle.bsc_filter == ValueSource::kGiven);
  CHECK(*o.bsc_filter_bandwidth == 300.0);
  auto error = [&](const std::string& planner, const std::string& top = "") {
    try {
      (void)parse_scenario(waypoint_file(path, planner, top), "c.toml");
    } catch (const ScenarioFileError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(error("psmp_margin = \"ten\""), Catch::Contains("planner.psmp_margin: expected newtons"));
  CHECK_THAT(error("psmp_margin = \"150%\""), Catch::Contains("planner.psmp_margin: expected a percentage"));
  CHECK_THAT(error("phi_pe_deg = \"best\""), Catch::Contains("planner.phi_pe_deg: expected one of"));
  CHECK_THAT(error("psmp_amplitude = \"fast\""), Catch::Contains("planner.psmp_amplitude: expected one of"));
  CHECK_THAT(error("psmp_amplitude = \"margin\"\npsmp_max_amplitude_deg = 1"),
             Catch::Contains("not allowed together with psmp_amplitude"));
  CHECK_THAT(error("", "bsc_filter_bandwidth_rad_s = 0\n"), Catch::Contains("bsc_filter_bandwidth_rad_s: must be > 0"));
}

TEST_CASE("resolve_vehicle_values: an airframe that cannot hold a PE is named", "[scenario][vehicle]") {
  // tests/optim/data/weak_quadrotor.toml: cannot hover on three rotors.
  const std::string weak = std::string(FTMR_TEST_DIR) + "/../optim/data/weak_quadrotor.toml";
  ScenarioSpec s = parse_scenario(waypoint_file(weak, ""), "d.toml");
  const Airframe a = load_airframe(weak);
  CHECK_THROWS_WITH(resolve_vehicle_values(s, a), Catch::Contains("planner.phi_pe: no phi_PE can be derived"));
}
