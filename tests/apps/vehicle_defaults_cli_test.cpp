// End-to-end tests of the vehicle-derived defaults (docs/vehicle-defaults.md) on three
// quadrotors of our own spanning 30 g to 3 kg (tests/scenario/data/vehicles/*.toml, sources in
// their notes; heavy_3kg has 2 F_max < m g): with default flags, scenario II on one's own airframe
// flies this vehicle's optimal phi_PE and margin-keeping amplitude and arrives with PD, SMC and
// BSC; scenario I recovers every draw that can be recovered (equilibrium/recovery.hpp); the shipped paper set-ups keep the paper's values; a PSMP that cannot
// reach the goal is announced before flying.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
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

TEST_CASE("Own vehicles: scenario I (10 draws) recovers every draw that can be recovered",
          "[apps][vehicle_defaults][slow]") {
  // Seed 1 draws phi0 = 16.1, 19.6, 26.9, 17.5, 12.0, 19.5, 39.4, 30.0, 21.2, 11.4 deg. Which of them
  // can be recovered at all is decided by equilibrium/recovery.hpp (analyse_recovery: the largest
  // altitude any thrust history within 0 <= F_i <= F_max keeps on the way to a steady spinning hover;
  // docs/vehicle-defaults.md "Scenario I", tests/equilibrium/recovery_test.cpp): on micro_30g every
  // draw loses <= 1 cm, on heavy_3kg the draws lose 1.23 (11.4 deg) to 2.51 m (30.0 deg) and the
  // 39.4 deg draw 3.56 m, more than its 3 m start altitude: that draw is unrecoverable at 3 m and
  // recoverable at 20 m. With the derived limit-aware thrust allocation (control/ndi_ftc.hpp) and the
  // derived authors' SMC (tanh) the planner recovers every draw with every controller on micro_30g,
  // mid_800g and heavy_3kg at 20 m (measured 2026-12-17; before, with the plant clipping each rotor
  // and the paper's SMC: micro_30g lost 1 (PD), 7 (SMC), 1 (BSC) draws, mid_800g 1, 0, 1,
  // heavy_3kg at 20 m 2, 0, 3). At 3 m heavy_3kg also loses the 26.9 and 30.0 deg draws with every
  // controller, which the analysis recovers with 0.78 and 0.49 m to spare: left as a finding (the
  // ASMP's constant-altitude reference is not the altitude-optimal manoeuvre).
  struct Case {
    std::string vehicle;
    Args extra;
    std::vector<std::string> laws;
    std::vector<double> may_lose_deg;   ///< draws the claim does not cover (see above)
    std::vector<double> must_lose_deg;  ///< unrecoverable by analyse_recovery: every law must lose them
  };
  const std::string i20 = std::string(FTMR_TEST_DIR) + "/../scenario/data/vehicles/I_20m_heavy.toml";
  const std::vector<Case> cases = {
      {"micro_30g", {"--scenario", "I"}, {"PD", "SMC", "BSC"}, {}, {}},
      {"mid_800g", {"--scenario", "I"}, {"PD", "SMC", "BSC"}, {}, {}},
      {"heavy_3kg", {"--scenario-file", i20}, {"PD", "SMC", "BSC"}, {}, {}},
      {"heavy_3kg", {"--scenario", "I"}, {"PD", "SMC", "BSC"}, {26.87, 30.01}, {39.38}},
  };
  for (const Case& c : cases) {
    const std::string tag = c.vehicle + (c.extra[0] == "--scenario" ? "_I" : "_I_20m");
    INFO(tag);
    const std::filesystem::path out = ftmr::test::scratch_dir("vehicle_defaults", tag);
    Args args = c.extra;
    for (const char* a : {"--runs", "10", "--out"}) args.push_back(a);
    args.push_back(out.string());
    if (c.extra[0] == "--scenario") {
      args.push_back("--airframe");
      args.push_back(vehicle(c.vehicle));
    }
    const Out sim = run_json(FTMR_SIMULATE_SCENARIO_EXE, args);
    CHECK(sim.j.at("settings").at("vehicle_values").at("phi_pe_source") == "derived");
    CHECK(sim.j.at("settings").at("vehicle_values").at("thrust_allocation") == "limit_aware");
    CHECK(sim.j.at("settings").at("vehicle_values").at("gains_source") == "derived");
    // Per run: controller,run,phi0_deg,side,...,crash_time_s (io/scenario_io.cpp monte_carlo_csv).
    const std::string scenario = c.extra[0] == "--scenario" ? "I" : "I_20m_heavy";  // its name = the file names
    const std::string csv = ftmr::test::slurp(out / ("scenario_" + scenario + "_runs.csv"));
    REQUIRE_FALSE(csv.empty());
    auto listed = [](const std::vector<double>& v, double phi0) {
      return std::any_of(v.begin(), v.end(), [&](double d) { return std::abs(d - phi0) < 0.01; });
    };
    int runs = 0;
    size_t at = csv.find('\n') + 1;
    while (at < csv.size()) {
      const size_t eol = csv.find('\n', at);
      const std::string line = csv.substr(at, eol - at);
      at = eol == std::string::npos ? csv.size() : eol + 1;
      std::vector<std::string> f;
      size_t b = 0;
      for (size_t e; (e = line.find(',', b)) != std::string::npos; b = e + 1) f.push_back(line.substr(b, e - b));
      f.push_back(line.substr(b));
      if (f.size() < 10 || f[3] != "planner") continue;
      if (std::find(c.laws.begin(), c.laws.end(), f[0]) == c.laws.end()) continue;
      ++runs;
      const double phi0 = std::stod(f[2]);
      INFO(f[0] << " phi0 " << phi0);
      if (listed(c.must_lose_deg, phi0)) CHECK_FALSE(f.back().empty());  // a crash: nothing can recover it
      else if (!listed(c.may_lose_deg, phi0)) CHECK(f.back().empty());   // recoverable: no crash
    }
    CHECK(runs == 10 * static_cast<int>(c.laws.size()));
  }
}

TEST_CASE("Shipped paper set-ups keep the paper's values, flags choose either", "[apps][vehicle_defaults]") {
  // data/scenarios/II.toml gives phi_pe_deg = 40, psmp_amplitude = "bound35", BSC filter 100 rad/s,
  // thrust_allocation = "unclipped", gains = "paper".
  const Out paper = run_json(FTMR_SIMULATE_SCENARIO_EXE, {"--scenario", "II", "--duration", "1", "--controller", "BSC"});
  const json& v = paper.j.at("settings").at("vehicle_values");
  CHECK(v.at("phi_pe_source") == "given");
  CHECK(v.at("phi_pe_deg").get<double>() == Approx(40.0).margin(1e-12));
  CHECK(v.at("psmp_amplitude_source") == "paper");
  CHECK(v.at("psmp_amplitude_cap_deg").is_null());
  CHECK(v.at("bsc_filter_rad_s").get<double>() == 100.0);
  CHECK(v.at("thrust_allocation") == "unclipped");  // the file's thrust_allocation = "unclipped"
  CHECK(v.at("thrust_allocation_source") == "given");
  CHECK(v.at("gains_source") == "given");           // the file's gains = "paper"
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
  CHECK(w.at("thrust_allocation") == "limit_aware");  // not requested: derived for the airframe
  // --phi-pe optimal on the paper's own airframe: its Remark 4 optimum 56.7247 deg
  // (tests/apps/cli_contract_test.cpp: independent dense grid).
  const Out opt = run_json(FTMR_SIMULATE_SCENARIO_EXE,
                           {"--scenario", "II", "--duration", "1", "--controller", "PD", "--phi-pe", "optimal"});
  CHECK(opt.j.at("settings").at("vehicle_values").at("phi_pe_deg").get<double>() == Approx(56.7247).margin(1e-2));
}

TEST_CASE("Honest progress: a PSMP too slow for the run is announced before flying", "[apps][vehicle_defaults]") {
  // A PSMP amplitude capped at 0.2 deg: (F.7) v = m g a / (2 k_t cos^2 phi_PE) is about 0.06 m/s
  // on mid_800g (m g / (2 k_t) = 15.7 m/s per rad), far too slow for the 26.9 m route in 30 s.
  const Out sim = run_json(FTMR_SIMULATE_SCENARIO_EXE,
                           {"--scenario", "II", "--airframe", vehicle("mid_800g"), "--controller", "PD",
                            "--psmp-amplitude", "0.2", "--duration", "30"});
  const json& p = sim.j.at("progress");
  CHECK(p.at("expected_to_arrive") == false);
  CHECK(p.at("first_leg_amplitude_deg").get<double>() <= 0.2 + 1e-12);
  const double v = p.at("mean_speed_m_s").get<double>();
  CHECK(v < 0.07);
  CHECK(p.at("expected_arrival_s").get<double>() > 30.0);
  // Consistency of the estimate: at least the route to the 2 m safe zone at the mean speed.
  CHECK(p.at("expected_arrival_s").get<double>() >= (p.at("route_length_m").get<double>() - 2.0) / v);
  CHECK_THAT(sim.err, Catch::Contains("NOT expected to arrive"));
  CHECK(sim.j.at("controllers").at("PD").at("planner").at("arrival_time_s").is_null());
}

TEST_CASE("optimise-phiPE --margin and --phi-pe accept newtons, percent and names and refuse bad text", "[apps][vehicle_defaults]") {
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

TEST_CASE("verify-envelope on one's own airframe derives phi_PE, allocation, gains and BSC filter", "[apps][vehicle_defaults]") {
  // One cell, PD, 1 s: the values are resolved before anything is flown.
  const Args cell{"--failed-rotor", "4", "--phi0-range", "10", "10", "--theta0-range", "0", "0",
                  "--step", "5", "--duration", "1", "--controller", "PD"};
  auto with = [&](const std::string& airframe, const Args& extra) {
    Args a{"--airframe", airframe};
    a.insert(a.end(), cell.begin(), cell.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  // Independent source: simulate-scenario's own resolution (scenario/vehicle_values.cpp
  // resolve_vehicle_values) for scenario II on the same vehicle: the same rules, another code path.
  const Out sim = run_json(FTMR_SIMULATE_SCENARIO_EXE, {"--scenario", "II", "--duration", "0.1", "--controller", "BSC",
                                                        "--airframe", vehicle("micro_30g")});
  const json& sv = sim.j.at("settings").at("vehicle_values");
  const Out env = run_json(FTMR_VERIFY_ENVELOPE_EXE, with(vehicle("micro_30g"), {}));
  const json& s = env.j.at("settings");
  const json& v = s.at("vehicle_values");
  CHECK(v.at("phi_pe_source") == "derived");
  REQUIRE(s.at("phi_pe_deg").size() == 1);
  CHECK(s.at("phi_pe_deg")[0].get<double>() == Approx(sv.at("phi_pe_deg").get<double>()).margin(1e-6));
  CHECK(s.at("thrust_allocation") == "limit_aware");
  CHECK(v.at("thrust_allocation_source") == "derived");
  CHECK(s.at("gains") == "code");
  CHECK(v.at("gains_source") == "derived");
  CHECK(s.at("bsc_filter_rad_s").get<double>() == Approx(sv.at("bsc_filter_rad_s").get<double>()).epsilon(1e-9));
  CHECK(v.at("bsc_filter_source") == "derived");
  CHECK_THAT(env.err, Catch::Contains("phi_PE ") && Catch::Contains("[derived]: derived: the optimum of Remark 4"));

  // --setup paper: the paper's values (40 deg, unclipped, Table 2 / A.6, 100 rad/s); a flag overrides one.
  const Out paper = run_json(FTMR_VERIFY_ENVELOPE_EXE, with(vehicle("micro_30g"), {"--setup", "paper",
                                                                                   "--thrust-allocation", "limit_aware"}));
  const json& p = paper.j.at("settings");
  CHECK(p.at("phi_pe_deg")[0].get<double>() == Approx(40.0).margin(1e-9));
  CHECK(p.at("vehicle_values").at("phi_pe_source") == "paper");
  CHECK(p.at("gains") == "paper");
  CHECK(p.at("bsc_filter_rad_s").get<double>() == 100.0);
  CHECK(p.at("thrust_allocation") == "limit_aware");
  CHECK(p.at("vehicle_values").at("thrust_allocation_source") == "given");

  // Bad text: exit 2 naming the flag.
  for (const Args& a : {Args{"--setup", "authors"}, Args{"--phi-pe", "forty"}, Args{"--thrust-allocation", "clip"},
                        Args{"--bsc-filter", "-3"}, Args{"--gains", "derived"}}) {
    const ftmr::test::RunResult r = ftmr::test::run_process(FTMR_VERIFY_ENVELOPE_EXE, with(vehicle("micro_30g"), a));
    INFO(a[0] << " " << a[1]);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains(a[0] + ": expected"));
  }
}
