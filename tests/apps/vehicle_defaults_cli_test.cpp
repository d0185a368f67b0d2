// End-to-end tests of the vehicle-derived defaults (issue 13, docs/vehicle-defaults.md) on three
// quadrotors of our own spanning 30 g to 3 kg (tests/scenario/data/vehicles/*.toml, sources in
// their notes; heavy_3kg has 2 F_max < m g): with default flags, scenario II on one's own airframe
// flies this vehicle's optimal phi_PE and margin-keeping amplitude and arrives with PD, SMC and
// BSC; scenario I recovers; the shipped paper set-ups keep the paper's values; a PSMP that cannot
// reach the goal is announced before flying.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_process.hpp"

using nlohmann::json;

namespace {

using Args = std::vector<std::string>;

std::string vehicle(const std::string& name) {
  return std::string(FTMR_TEST_DIR) + "/../scenario/data/vehicles/" + name + ".toml";
}

struct Out {
  json j;
  std::string err;
};

Out run_json(const char* exe, const Args& args) {
  Args a = args;
  a.push_back("--json");
  const ftmr::test::RunResult r = ftmr::test::run_process(exe, a);
  INFO(r.err);
  REQUIRE(r.code == 0);
  return {json::parse(r.out), r.err};
}

/// F_max of the vehicle files (their command_max, thrust_coefficient 1).
double fmax_of(const std::string& name) {
  if (name == "micro_30g") return 0.16554;
  if (name == "mid_800g") return 4.5;
  return 14.0;  // heavy_3kg
}

}  // namespace

TEST_CASE("Own vehicles, 30 g to 3 kg: scenario II with default flags arrives with PD, SMC and BSC",
          "[apps][vehicle_defaults][slow]") {
  for (const std::string name : {"micro_30g", "mid_800g", "heavy_3kg"}) {
    INFO(name);
    // Independent: the optimum of optimise-phiPE (Ipopt and NLopt cross-checked).
    const Out opt = run_json(FTMR_OPTIMISE_PHIPE_EXE, {"--airframe", vehicle(name)});
    const double phi_opt = opt.j.at("phi_pe_opt_deg").get<double>();
    CHECK(opt.j.at("phi_pe_user_source") == "optimal");
    // Source: the default --margin is 10 % of the vehicle's F_max (its file).
    CHECK(opt.j.at("psmp").at("margin_N").get<double>() == Approx(0.1 * fmax_of(name)).epsilon(1e-9));
    CHECK_FALSE(opt.j.at("psmp_amplitude_opt_deg").is_null());  // attainable with a relative margin

    const Out sim = run_json(FTMR_SIMULATE_SCENARIO_EXE, {"--scenario", "II", "--airframe", vehicle(name)});
    const json& v = sim.j.at("settings").at("vehicle_values");
    CHECK(v.at("phi_pe_source") == "derived");
    CHECK(v.at("phi_pe_deg").get<double>() == Approx(phi_opt).margin(0.01));
    CHECK(v.at("psmp_amplitude_source") == "derived");
    CHECK(v.at("psmp_margin_N").get<double>() == Approx(0.1 * fmax_of(name)).epsilon(1e-9));
    CHECK(v.at("asmp_horizon") == "minimal_certified");
    CHECK(v.at("bsc_filter_source") == "derived");
    CHECK_FALSE(v.at("replaced_airframe").is_null());
    CHECK(sim.j.at("progress").at("expected_to_arrive") == true);
    CHECK_THAT(sim.err, Catch::Contains("phi_PE = ") && Catch::Contains("[derived]"));
    for (const char* law : {"PD", "SMC", "BSC"}) {
      INFO(law);
      const json& p = sim.j.at("controllers").at(law).at("planner");
      CHECK_FALSE(p.at("arrival_time_s").is_null());
      CHECK(p.at("inside_at_end") == true);
      CHECK(p.at("crash_time_s").is_null());
      CHECK(p.at("final_distance_m").get<double>() <= 2.0);  // the file's safe zone (data/scenarios/II.toml)
      UNSCOPED_INFO(name << " " << law << ": phi_PE " << v.at("phi_pe_deg") << " deg, amplitude "
                         << sim.j.at("progress").at("first_leg_amplitude_deg") << " deg, arrival "
                         << p.at("arrival_time_s") << " s, final distance " << p.at("final_distance_m") << " m");
    }
  }
}

TEST_CASE("Own vehicles: scenario I (10 runs) recovers with the planner", "[apps][vehicle_defaults][slow]") {
  for (const std::string name : {"micro_30g", "mid_800g", "heavy_3kg"}) {
    INFO(name);
    const Out sim = run_json(FTMR_SIMULATE_SCENARIO_EXE, {"--scenario", "I", "--airframe", vehicle(name), "--runs", "10"});
    CHECK(sim.j.at("settings").at("vehicle_values").at("phi_pe_source") == "derived");
    for (const char* law : {"PD", "SMC", "BSC"}) {
      INFO(law);
      const json& p = sim.j.at("controllers").at(law).at("planner");
      CHECK(p.at("crashed") == 0);
      // Converged to the designed PE: the RMSE against phi_PE over the window stays well below the
      // spread of the initial rolls (sd 10 deg, data/scenarios/I.toml).
      CHECK(p.at("rmse_target_deg").at("mean").get<double>() < 10.0);
    }
  }
}

TEST_CASE("Shipped paper set-ups keep the paper's values; flags choose either", "[apps][vehicle_defaults]") {
  // data/scenarios/II.toml gives phi_pe_deg = 40, psmp_amplitude = "bound35", BSC filter 100 rad/s.
  const Out paper = run_json(FTMR_SIMULATE_SCENARIO_EXE, {"--scenario", "II", "--duration", "1", "--controller", "BSC"});
  const json& v = paper.j.at("settings").at("vehicle_values");
  CHECK(v.at("phi_pe_source") == "given");
  CHECK(v.at("phi_pe_deg").get<double>() == Approx(40.0).margin(1e-12));
  CHECK(v.at("psmp_amplitude_source") == "paper");
  CHECK(v.at("psmp_amplitude_cap_deg").is_null());
  CHECK(v.at("bsc_filter_rad_s").get<double>() == 100.0);
  CHECK(v.at("replaced_airframe").is_null());
  // The paper's values on one's own airframe, on request.
  const Out mine = run_json(FTMR_SIMULATE_SCENARIO_EXE,
                            {"--scenario", "II", "--airframe", vehicle("mid_800g"), "--duration", "1", "--controller",
                             "PD", "--phi-pe", "paper", "--psmp-amplitude", "bound35", "--bsc-filter", "code"});
  const json& w = mine.j.at("settings").at("vehicle_values");
  CHECK(w.at("phi_pe_source") == "paper");
  CHECK(w.at("phi_pe_deg").get<double>() == Approx(40.0).margin(1e-12));
  CHECK(w.at("psmp_amplitude_source") == "paper");
  CHECK(w.at("bsc_filter_rad_s").get<double>() == 100.0);
  // --phi-pe optimal on the paper's own airframe: its Remark 4 optimum 56.7247 deg
  // (tests/apps/cli_contract_test.cpp: independent dense grid).
  const Out opt = run_json(FTMR_SIMULATE_SCENARIO_EXE,
                           {"--scenario", "II", "--duration", "1", "--controller", "PD", "--phi-pe", "optimal"});
  CHECK(opt.j.at("settings").at("vehicle_values").at("phi_pe_deg").get<double>() == Approx(56.7247).margin(1e-2));
}

TEST_CASE("Honest progress: a PSMP too slow for the run is announced before flying", "[apps][vehicle_defaults]") {
  // The case: the paper's 40 deg on a 30 g vehicle, where the PE margin is small and
  // bound (35) admits a tiny amplitude.
  const Out sim = run_json(FTMR_SIMULATE_SCENARIO_EXE,
                           {"--scenario", "II", "--airframe", vehicle("micro_30g"), "--controller", "PD",
                            "--phi-pe", "paper", "--psmp-amplitude", "bound35", "--duration", "20"});
  const json& p = sim.j.at("progress");
  CHECK(p.at("expected_to_arrive") == false);
  CHECK(p.at("expected_arrival_s").get<double>() > 20.0);
  CHECK_THAT(sim.err, Catch::Contains("NOT expected to arrive"));
  // Consistency of the estimate: route time >= route length / mean speed (F.7) - the safe zone.
  CHECK(p.at("expected_arrival_s").get<double>() >=
        (p.at("route_length_m").get<double>() - 2.0) / p.at("mean_speed_m_s").get<double>());
}

TEST_CASE("--margin and --phi-pe: newtons, percent, names; bad text is refused", "[apps][vehicle_defaults]") {
  const std::string paper = std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml";
  const Out n = run_json(FTMR_OPTIMISE_PHIPE_EXE, {"--airframe", paper, "--margin", "0.5N", "--phi-pe", "paper"});
  CHECK(n.j.at("psmp").at("margin_N").get<double>() == 0.5);
  CHECK(n.j.at("phi_pe_user_deg").get<double>() == Approx(40.0).margin(1e-9));
  const Out p = run_json(FTMR_OPTIMISE_PHIPE_EXE, {"--airframe", paper, "--margin", "10%"});
  CHECK(p.j.at("psmp").at("margin_N").get<double>() == Approx(1.257642).epsilon(1e-9));  // 10 % of 12.57642 N
  for (const Args& a : {Args{"--margin", "10%%"}, Args{"--margin", "abc"}, Args{"--margin", "1 kg"},
                        Args{"--phi-pe", "forty"}}) {
    Args args{"--airframe", paper};
    args.insert(args.end(), a.begin(), a.end());
    const ftmr::test::RunResult r = ftmr::test::run_process(FTMR_OPTIMISE_PHIPE_EXE, args);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains(a[0] + ": expected"));
  }
  const ftmr::test::RunResult s =
      ftmr::test::run_process(FTMR_SIMULATE_SCENARIO_EXE, {"--scenario", "II", "--margin", "ten percent"});
  CHECK(s.code == 2);
  CHECK_THAT(s.err, Catch::Contains("--margin: expected newtons"));
}
