// The contract every CLI keeps (docs/cli.md): bad input -> exit 2 with a message naming the
// flag or file/key/condition; run-time failure (lost stdout, unwritable target) -> exit 1; no
// output file left behind; JSON parses. The CLIs are started without a shell (tests/support/
// run_process.hpp: posix_spawn with an argument vector), stdout/stderr captured, or stdout sent to
// /dev/full or closed.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tinyxml2.h>
#include <unistd.h>
#include <vector>

#include "run_process.hpp"

namespace fs = std::filesystem;

namespace {

using ftmr::test::Stdout;
using Result = ftmr::test::RunResult;

using ftmr::test::slurp;

fs::path scratch(const std::string& name) { return ftmr::test::scratch_dir("cli_contract", name); }

Result run(const std::string& exe, const std::vector<std::string>& args, Stdout mode = Stdout::kCapture) {
  return ftmr::test::run_process(exe, args, {mode, {}});
}

const std::string kAf = std::string(FTMR_DATA_DIR) + "/airframes/";
const std::string kBad = std::string(FTMR_SOURCE_DIR) + "/tests/core/bad_airframes/";

struct Case {
  std::string exe;
  std::vector<std::string> args;
  int code;
  std::string message;  ///< substring expected on stderr
};

}  // namespace

TEST_CASE("every CLI: bad input exits 2 naming the flag or file, nothing left in --out", "[apps][contract]") {
  const std::string tilt = FTMR_DESIGN_TILT_ANGLE_EXE, phipe = FTMR_OPTIMISE_PHIPE_EXE, rep = FTMR_REPORT_EXE;
  const std::string hover = FTMR_HOVER_AFTER_FAILURE_EXE;
  const fs::path out = scratch("out_should_stay_empty");
  const std::string o = (out / "x").string();
  const std::vector<Case> cases = {
      // parse errors (CLI11's own exit codes 104-114 are not used)
      {rep, {"--no-such-flag"}, 2, "no-such-flag"},
      {tilt, {"--airframe"}, 2, "--airframe"},
      {tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--qmax", "abc"}, 2, "--qmax"},
      {phipe, {"--airframe", kAf + "quadrotor_paper.toml", "--failed-rotor", "x"}, 2, "--failed-rotor"},
      // files
      {rep, {"--airframes", kBad}, 2, "bad_airframes"},
      {rep, {"--airframes", (out / "none").string()}, 2, "not a readable directory"},
      {rep, {"--survival-margin-percent", "60"}, 2, "--survival-margin-percent: expected a number in [0, 50] %"},
      {rep, {"--position-error-mm", "-2"}, 2, "--position-error-mm: expected"},
      {rep, {"--axis-error-deg", "inf"}, 2, "--axis-error-deg: expected"},
      {tilt, {"--airframe", kBad + "negative_mass.toml", "--out", o}, 2, "--airframe: "},
      {tilt, {"--airframe", FTMR_DATA_DIR, "--out", o}, 2, "--airframe: "},
      {phipe, {"--airframe", kAf + "no_such_file.toml", "--out", o}, 2, "--airframe: "},
      // flag values
      {tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--qmax", "-1", "--out", o}, 2, "--qmax: expected"},
      {tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--qmax", "nan", "--out", o}, 2, "--qmax"},
      {tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--step", "0", "--out", o}, 2, "--step"},
      {tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--step", "0.0001", "--out", o}, 2, "at most 1e5 grid points"},
      {tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--theta-min", "100", "--theta-max", "90", "--out", o}, 2, "--theta-min"},
      {tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--failed", "7", "--out", o}, 2, "--failed: unknown rotor 7"},
      {tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--plot"}, 2, "--plot"},
      {phipe, {"--airframe", kAf + "quadrotor_paper.toml", "--failed-rotor", "0", "--out", o}, 2, "--failed-rotor: unknown rotor 0"},
      {phipe, {"--airframe", kAf + "quadrotor_paper.toml", "--phi0", "95", "--out", o}, 2, "--phi0"},
      {phipe, {"--airframe", kAf + "quadrotor_paper.toml", "--margin", "-1", "--out", o}, 2, "--margin"},
      {phipe, {"--airframe", kAf + "quadrotor_paper.toml", "--travel-time", "0", "--out", o}, 2, "--travel-time"},
      {phipe, {"--airframe", kAf + "quadrotor_paper.toml", "--solver", "cplex", "--out", o}, 2, "--solver"},
      {phipe, {"--airframe", kAf + "hexacopter_paper.toml", "--out", o}, 2, "not a symmetric quadrotor"},
      {phipe, {"--airframe", kAf + "quadrotor_paper.toml", "--phi-pe", "70", "--out", o}, 2, "--phi-pe: expected within"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--no-such-flag"}, 2, "no-such-flag"},
      {hover, {"--airframe", kAf + "no_such_file.toml", "--out", o}, 2, "--airframe: "},
      {hover, {"--airframe", kBad + "negative_mass.toml", "--out", o}, 2, "--airframe: "},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--failed", "5", "--out", o}, 2, "--failed: unknown rotor 5"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--failed", "2,x", "--out", o}, 2, "--failed: expected"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--failed", "1,2,3,4", "--out", o}, 2, "--failed: at least one"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--max-failures", "4", "--out", o}, 2, "--max-failures: expected 1..3"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--max-failures", "0", "--out", o}, 2, "--max-failures"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--max-rate", "-1", "--out", o}, 2, "--max-rate: expected"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--max-orbit-radius", "nan", "--out", o}, 2, "--max-orbit-radius"},
      {hover, {"--airframe", kAf + "hexacopter_paper.toml", "--position-error-mm", "-1", "--out", o}, 2,
       "--position-error-mm: expected a number in [0, 100] mm"},
      {hover, {"--airframe", kAf + "hexacopter_paper.toml", "--axis-error-deg", "20", "--out", o}, 2,
       "--axis-error-deg: expected a number in [0, 10] deg"},
      {hover, {"--airframe", kAf + "hexacopter_paper.toml", "--axis-error-deg", "nan", "--out", o}, 2, "--axis-error-deg"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--yaw-damping-points", "2", "--out", o}, 2, "--yaw-damping-points: expected"},
      {hover, {"--airframe", kAf + "quadrotor_paper.toml", "--yaw-damping-range", "0", "--out", o}, 2, "--yaw-damping-range: expected"},
  };
  for (const Case& c : cases) {
    std::string line = fs::path(c.exe).filename().string();
    for (const auto& a : c.args) line += " " + a;
    INFO(line);
    const Result r = run(c.exe, c.args);
    INFO("stderr: " << r.err);
    CHECK(r.code == c.code);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(r.err.find("terminate called") == std::string::npos);
    CHECK(fs::is_empty(out));  // --out was never created or stays empty: no partial output
    if (fs::exists(out / "x")) CHECK(fs::is_empty(out / "x"));
  }
}

TEST_CASE("every CLI: lost standard output is exit 1 with a message", "[apps][contract]") {
  // ftmr-report on a folder of one preset (the whole data/airframes takes ~40 s under ASan).
  const fs::path one = scratch("report_one_preset");
  fs::copy_file(kAf + "quadrotor_paper.toml", one / "quadrotor_paper.toml", fs::copy_options::overwrite_existing);
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
      {FTMR_REPORT_EXE, {"--airframes", one.string()}},
      {FTMR_DESIGN_TILT_ANGLE_EXE, {"--airframe", kAf + "hexacopter_paper.toml", "--step", "10", "--json"}},
      {FTMR_OPTIMISE_PHIPE_EXE, {"--airframe", kAf + "quadrotor_paper.toml", "--solver", "nlopt", "--json"}},
      {FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", kAf + "quadrotor_paper.toml", "--failed", "4"}},
  };
  for (const auto& [exe, args] : runs) {
    for (Stdout mode : {Stdout::kDevFull, Stdout::kClosed}) {
      INFO(exe << (mode == Stdout::kDevFull ? " > /dev/full" : " >&-"));
      const Result r = run(exe, args, mode);
      INFO("stderr: " << r.err);
      CHECK(r.code == 1);
      CHECK(r.err.find("standard output: write failed") != std::string::npos);
    }
    const Result ok = run(exe, args);  // the same run with a working stdout succeeds
    CHECK(ok.code == 0);
  }
}

TEST_CASE("ftmr-report --out never replaces what is not a regular file", "[apps][contract]") {
  const Result dev = run(FTMR_REPORT_EXE, {"--out", "/dev/full"});
  CHECK(dev.code == 2);
  CHECK(dev.err.find("/dev/full: exists and is not a regular file") != std::string::npos);
  CHECK(fs::is_character_file("/dev/full"));
  const fs::path d = scratch("report_dir_target");
  const Result dir = run(FTMR_REPORT_EXE, {"--out", d.string()});
  CHECK(dir.code == 2);
  CHECK(fs::is_directory(d));
  const Result missing = run(FTMR_REPORT_EXE, {"--out", (d / "no" / "r.json").string()});
  CHECK(missing.code == 1);
  CHECK(missing.err.find((d / "no" / "r.json").string()) != std::string::npos);
}

TEST_CASE("ftmr-report JSON parses and carries every preset", "[apps][contract]") {
  const Result r = run(FTMR_REPORT_EXE, {});
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j.at("airframes").is_array());
  // One entry per *.toml of data/airframes/ (counted here from the folder; docs/layout.md), each
  // with a 6-row effectiveness matrix.
  size_t presets = 0;
  for (const auto& e : fs::directory_iterator(std::string(FTMR_DATA_DIR) + "/airframes"))
    presets += e.path().extension() == ".toml";
  CHECK(presets >= 11);  // the ten presets of before and PX4's coaxial octocopter
  CHECK(j["airframes"].size() == presets);
  for (const auto& a : j["airframes"]) {
    CHECK(a.at("effectiveness").size() == 6);
    CHECK(a.at("single_failures").size() == a.at("num_rotors").get<size_t>());
    // The single-failure table carries the hover-after-failure verdict (equilibrium module).
    int rotor = 1;
    for (const auto& f : a["single_failures"]) {
      CHECK(f.at("failed_rotor").get<int>() == rotor++);  // 1-based, as at the CLI
      const std::string v = f.at("verdict").get<std::string>();
      CHECK((v == "controllable" || v == "still" || v == "spinning" || v == "none"));
      CHECK(f.contains("still_hover_margin_N"));
      CHECK(f.contains("spinning_hover_margin_N"));
      CHECK(f.contains("hover"));  // existing keys kept
    }
  }
}

TEST_CASE("optimise-phiPE JSON parses and the optimum matches the Table 1 figure", "[apps][contract]") {
  const fs::path d = scratch("phipe_json");
  const Result r = run(FTMR_OPTIMISE_PHIPE_EXE,
                       {"--airframe", kAf + "quadrotor_paper.toml", "--json", "--plot", "--out", d.string()});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  // Independent computation: the margin optimum of Table 1 with R4 lost is 56.7247 deg, 2.2309 N
  // (tests/optim/phi_pe_optimiser_test.cpp finds it by a dense grid search over pe_sweep).
  CHECK(j.at("phi_pe_opt_deg").get<double>() == Approx(56.7247).margin(1e-3));
  CHECK(j.at("saturation_margin_N").get<double>() == Approx(2.2309).margin(1e-3));
  CHECK(j.at("failed_rotor").get<int>() == 4);
  CHECK(j.at("solvers_agree").get<bool>());
  CHECK(j.at("files").at("csv").get<std::string>() == (d / "phi_pe_sweep.csv").string());
  CHECK(fs::exists(d / "phi_pe_sweep.csv"));
  CHECK(fs::exists(d / "phi_pe_sweep.svg"));
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(d)) n += e.is_regular_file();
  CHECK(n == 2);  // no temporaries, no script left behind
}

TEST_CASE("plots with a hostile airframe name and --out path run nothing and write valid SVG", "[apps][contract]") {
  const fs::path d = scratch("hostile");
  const fs::path marker = d / "pwned";
  // The preset with its name replaced by shell and gnuplot metacharacters.
  std::string toml = slurp(kAf + "hexacopter_paper.toml");
  const size_t a = toml.find("name = \""), b = toml.find('\n', a);
  REQUIRE(a != std::string::npos);
  const std::string hostile = "hexa\\\"'; system('touch " + marker.string() + "'); `touch " + marker.string() + "` $(id) <b>&";
  toml.replace(a, b - a, "name = \"" + hostile + "\"");
  const fs::path af = d / "hostile.toml";
  std::ofstream(af) << toml;
  const fs::path out = d / ("o'; touch " + marker.string() + "; '\"");
  const Result t = run(FTMR_DESIGN_TILT_ANGLE_EXE, {"--airframe", af.string(), "--step", "5", "--plot", "--out", out.string(), "--json"});
  INFO(t.err);
  REQUIRE(t.code == 0);
  CHECK(nlohmann::json::parse(t.out).at("airframe").at("name").get<std::string>().find("system(") != std::string::npos);
  for (const char* f : {"f_theta.svg", "min_thrust.svg", "thrust_loss.svg", "attainable_radius.svg"}) {
    INFO(f);
    const std::string svg = slurp(out / f);
    tinyxml2::XMLDocument doc;
    REQUIRE(doc.Parse(svg.c_str(), svg.size()) == tinyxml2::XML_SUCCESS);
  }
  const fs::path out2 = d / "phipe'; touch x; '";
  const Result p = run(FTMR_OPTIMISE_PHIPE_EXE, {"--airframe", kAf + "quadrotor_paper.toml", "--solver", "nlopt", "--plot",
                                                  "--out", out2.string(), "--json"});
  INFO(p.err);
  REQUIRE(p.code == 0);
  const std::string svg = slurp(out2 / "phi_pe_sweep.svg");
  tinyxml2::XMLDocument doc;
  CHECK(doc.Parse(svg.c_str(), svg.size()) == tinyxml2::XML_SUCCESS);
  CHECK_FALSE(fs::exists(marker));
  CHECK_FALSE(fs::exists("x"));
}

namespace {

/// Every null in the object has a sibling "<key>_reason" string (docs/cli.md: null with a reason).
void check_nulls_have_reasons(const nlohmann::json& j, const std::string& where) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it->is_null()) {
        INFO(where << "." << it.key());
        CHECK(j.contains(it.key() + "_reason"));
      } else {
        check_nulls_have_reasons(*it, where + "." + it.key());
      }
    }
  } else if (j.is_array()) {
    for (const auto& e : j) check_nulls_have_reasons(e, where + "[]");
  }
}

}  // namespace

TEST_CASE("hover-after-failure JSON: Nam et al.'s quadrotor reproduces optimise-phiPE's optimum", "[apps][hover]") {
  // Reference: optimise-phiPE on the same preset (test above): 56.7247 deg, 2.2309 N.
  const Result r = run(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", kAf + "quadrotor_paper.toml", "--failed", "4", "--json"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("nan") == std::string::npos);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j.at("cases").size() == 1);
  const auto& c = j["cases"][0];
  CHECK(c.at("failed") == nlohmann::json::array({4}));
  CHECK(c.at("verdict") == "spinning");
  const auto& s = c.at("spinning_hover");
  CHECK(s.at("exists").get<bool>());
  CHECK(s.at("margin_N").get<double>() == Approx(2.2309).margin(1e-3));
  CHECK(s.at("tilt_deg").get<double>() == Approx(56.7247).margin(1e-2));
  CHECK(s.at("body_rate_rad_s").size() == 3);
  CHECK(s.at("thrusts_N").size() == 4);
  CHECK(s.at("sense") == "ccw");
  CHECK(s.at("solvers").at("agree").get<bool>());
  CHECK(s.at("solvers").contains("ipopt"));
  CHECK(s.at("solvers").contains("nlopt"));
  CHECK(s.at("theta_pe_zero").at("margin_N").get<double>() == Approx(s.at("margin_N").get<double>()).margin(1e-6));
  CHECK_FALSE(s.at("beats_theta_pe_zero").get<bool>());
  CHECK(c.at("still_hover").at("exists") == false);
  CHECK(c.at("still_hover").at("margin_N").is_null());
  CHECK(c.at("still_hover").contains("margin_N_reason"));
  CHECK(c.at("controllable").at("fault_tolerant") == false);
  check_nulls_have_reasons(j, "");
}

TEST_CASE("hover-after-failure: text and JSON agree on what decides a spinning margin, yaw-damping study", "[apps][hover]") {
  // px4_iris, rotor 1 lost (docs/results.md): no hover, the best point on the rate cap (its margin
  // tends to F_max - m g / 2 < 0 as the rate grows, tests/equilibrium). No yaw damping in the
  // airframe: the study runs and, by the JSON's own sweep, the least damping lies above the last
  // sweep point without a hover below it and at or below the first with one.
  const Result r = run(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", kAf + "px4_iris.toml", "--failed", "1", "--json"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto& s = j.at("cases").at(0).at("spinning_hover");
  CHECK(j["cases"][0].at("verdict") == "none");
  CHECK(s.at("rate_at_cap").get<bool>());
  CHECK(s.at("decided_by") == "rate_cap");
  REQUIRE(s.at("yaw_damping_sweep").is_array());
  CHECK(s.at("yaw_damping_sweep").size() == static_cast<size_t>(j.at("options").at("yaw_damping_points").get<int>()));
  REQUIRE(s.at("min_yaw_damping_N_m_s").is_number());
  const double kmin = s["min_yaw_damping_N_m_s"].get<double>();
  double first_hover = -1;
  for (const auto& p : s["yaw_damping_sweep"])
    if (p.at("hover").get<bool>() && first_hover < 0) first_hover = p.at("yaw_damping_N_m_s").get<double>();
  REQUIRE(first_hover > 0);
  CHECK(kmin <= first_hover);
  CHECK(kmin > 0);
  CHECK(s.at("yaw_damping_study").at("bracket_below_N_m_s").get<double>() < kmin);
  check_nulls_have_reasons(j, "");
  // The text table says the same in its "spin set by" column, and the reason names the flag.
  const Result t = run(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", kAf + "px4_iris.toml", "--failed", "1"});
  REQUIRE(t.code == 0);
  CHECK(t.out.find("spin set by") != std::string::npos);
  CHECK(t.out.find("rate cap") != std::string::npos);
  CHECK(t.out.find("--max-rate") != std::string::npos);
  CHECK(t.out.find("least body yaw damping k_r with a spinning hover") != std::string::npos);
  // Nam et al.'s quadrotor has yaw damping: decided by the vehicle, no study (null with the reason).
  const Result q = run(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", kAf + "quadrotor_paper.toml", "--failed", "4", "--json"});
  REQUIRE(q.code == 0);
  const auto qj = nlohmann::json::parse(q.out);
  const auto& qs = qj.at("cases").at(0).at("spinning_hover");
  CHECK(qs.at("decided_by") == "vehicle");
  CHECK_FALSE(qs.at("rate_at_cap").get<bool>());
  CHECK(qs.at("min_yaw_damping_N_m_s").is_null());
  CHECK(qs.at("min_yaw_damping_N_m_s_reason").get<std::string>().find("drag_yaw") != std::string::npos);
  // The reverse sense has no hover (tests/equilibrium: hand proof): null with a reason, or < 0.
  const auto& cw = qs.at("margin_by_sense_N").at("cw");
  if (cw.is_number()) CHECK(cw.get<double>() < 0);
  else CHECK(qs.at("margin_by_sense_N").contains("cw_reason"));
}

TEST_CASE("hover-after-failure JSON: hexacopter singles and pairs, --out writes hover.json only", "[apps][hover]") {
  const fs::path d = scratch("hover_out");
  const Result r = run(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", kAf + "hexacopter_paper.toml", "--max-failures", "2",
                                                     "--json", "--out", (d / "o").string()});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j.at("cases").size() == 6 + 15);
  CHECK(nlohmann::json::parse(slurp(d / "o" / "hover.json")) == j);
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(d / "o")) files += e.is_regular_file();
  CHECK(files == 1);
  for (const auto& c : j["cases"]) {
    const std::string v = c.at("verdict").get<std::string>();
    CHECK((v == "controllable" || v == "still" || v == "spinning" || v == "none"));
    for (const char* k : {"controllable", "still_hover", "spinning_hover"}) CHECK(c.contains(k));
  }
  // Rotors 1 and 4 lost: the rectangle of tests/equilibrium, still hover with F_max - m g / 4.
  const auto& rect = j["cases"][6 + 2];
  REQUIRE(rect.at("failed") == nlohmann::json::array({1, 4}));
  CHECK(rect.at("verdict") == "still");
  CHECK(rect.at("still_hover").at("margin_N").get<double>() == Approx(6.67 - 1.4 * 9.8 / 4).margin(1e-9));
  // A single failure: still hover with margin exactly 0 (the positive-kernel boundary).
  CHECK(j["cases"][0].at("still_hover").at("margin_N").get<double>() == 0.0);
  check_nulls_have_reasons(j, "");
  // Text mode prints the table.
  const Result t = run(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", kAf + "hexacopter_paper.toml", "--failed", "1,4"});
  REQUIRE(t.code == 0);
  CHECK(t.out.find("verdict") != std::string::npos);
  CHECK(t.out.find("still") != std::string::npos);
  // Robustness (docs/verdict-robustness.md): the single failure's still hover with margin 0 is
  // fragile (moving rotor 2 by 1 mm backward loses it), and so is the opposite pair's 3.24 N: it
  // exists only on the exact rectangle (any offset of rotor 2 along x forces F3 = F6 = 6.86 N >
  // 6.67 N; tests/equilibrium/verdict_robustness_test.cpp). The box of the options is echoed in SI.
  const auto& single = j["cases"][0].at("robustness");
  CHECK(single.at("analysed") == true);
  CHECK(single.at("fragile") == true);
  CHECK(single.at("position_error_m").get<double>() == Approx(0.005));
  CHECK(single.at("axis_error_rad").get<double>() == Approx(3.14159265358979 / 180));
  CHECK(rect.at("robustness").at("fragile") == true);
  CHECK(rect.at("robustness").at("worst_case_margin_N").is_null());
  CHECK(rect.at("robustness").contains("worst_case_margin_N_reason"));
  CHECK(t.out.find("FRAGILE") != std::string::npos);
}

TEST_CASE("hover-after-failure: the Typhoon-like vehicle is labelled fragile in text and JSON, flags in mm and deg",
          "[apps][hover]") {
  // tests/equilibrium/data/typhoon_like.toml (README.md there): controllable with 0.04-0.13 N only
  // because of <= 2.9 mm CAD offsets of the Typhoon H480 model; inside the default box (5 mm, 1 deg) the verdict
  // is not guaranteed and a geometry that loses it is found.
  const std::string ty = std::string(FTMR_TEST_DIR) + "/../equilibrium/data/typhoon_like.toml";
  const Result r = run(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", ty, "--failed", "1", "--json"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto& c = j.at("cases").at(0);
  CHECK(c.at("verdict") == "controllable");
  CHECK(c.at("robustness").at("fragile") == true);
  CHECK(c.at("robustness").at("lost_at_found") == true);
  check_nulls_have_reasons(j, "");
  const Result t = run(FTMR_HOVER_AFTER_FAILURE_EXE, {"--airframe", ty, "--failed", "1"});
  REQUIRE(t.code == 0);
  CHECK(t.out.find("FRAGILE") != std::string::npos);
  // A zero box: the worst case is the nominal margin, so the verdict is guaranteed (robust).
  const Result z = run(FTMR_HOVER_AFTER_FAILURE_EXE,
                       {"--airframe", ty, "--failed", "1", "--position-error-mm", "0", "--axis-error-deg", "0", "--json"});
  REQUIRE(z.code == 0);
  const auto zj = nlohmann::json::parse(z.out).at("cases").at(0).at("robustness");
  CHECK(zj.at("fragile") == false);
  CHECK(zj.at("position_error_m").get<double>() == 0.0);
}
