// End-to-end tests of the design-tilt-angle CLI (apps/design-tilt-angle.cpp): runs the built
// executable on the paper's hexacopter preset and checks its JSON against Giribet et al.
// (Example 2, Figs. 5-6, Sec. III-A) and docs/papers.md (H items); bad input must exit non-zero with a message
// naming the flag/file and leave no partial output.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "run_process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

using ftmr::test::slurp;

fs::path scratch(const std::string& name) { return ftmr::test::scratch_dir("dta", name); }

using ftmr::test::concat;
using ftmr::test::joined;
using ftmr::test::words;
using Run = ftmr::test::RunResult;
using Args = std::vector<std::string>;

/// Runs the CLI with the argument vector `args` (no shell), `env` = "VAR=value" entries replacing
/// the inherited ones.
Run run_with_env(const Args& env, const Args& args) {
  return ftmr::test::run_process(FTMR_DESIGN_TILT_ANGLE_EXE, args, {ftmr::test::Stdout::kCapture, env});
}
Run run(const Args& args) { return run_with_env({}, args); }


const Args kHexa = {"--airframe", std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml"};

/// No NaN / inf token anywhere (JSON must use null + reason).
bool has_nonfinite_token(const std::string& s) {
  static const std::regex re("\\b(nan|inf|infinity)\\b", std::regex::icase);
  return std::regex_search(s, re);
}

bool no_files_left(const fs::path& dir) {
  if (!fs::exists(dir)) return true;
  return fs::directory_iterator(dir) == fs::directory_iterator();
}

}  // namespace

TEST_CASE("design-tilt-angle: paper hexacopter, default sweep", "[apps][design-tilt-angle]") {
  const Run r = run(concat({kHexa, {"--json"}}));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_FALSE(has_nonfinite_token(r.out));
  const json j = json::parse(r.out);  // exactly one JSON object
  REQUIRE(j.is_object());

  // Example 2: the failure-case minimum thrust is smallest at theta_m = 1.27 rad = 73 deg
  // (Fig. 5, read to about a degree), on the branch between the singular angle and 90 deg.
  REQUIRE(j["theta_min_thrust_deg"].is_number());
  const double tm = j["theta_min_thrust_deg"].get<double>();
  CHECK(tm > 72.0);
  CHECK(tm < 74.5);
  CHECK(j["min_thrust_branch"].get<std::string>().find("between the singular angle and vertical") != std::string::npos);
  // Fig. 6 / docs/papers.md H8: loss = 1 - sin(theta) = 4.4 % at 73 deg (paper: "5 %").
  const double loss = j["thrust_loss_at_theta_min_thrust"].get<double>();
  CHECK(loss == Approx(1.0 - std::sin(tm * kPi / 180.0)).epsilon(1e-9));
  CHECK(loss > 0.04);
  CHECK(loss < 0.05);
  CHECK(j["v_min_at_theta_min_thrust"].get<double>() > 0.0);
  CHECK(j["v_min_at_theta_min_thrust"].get<double>() < j["airframe"]["weight_N"].get<double>());

  // Sec. III-A: vertical rotors are not fault tolerant (N(A~_2) forces w_4 = 0).
  CHECK(j["fault_tolerant_vertical"] == false);

  // Singular angle, closed form of Lemma 1 (alpha = 1): tan(theta_s) = k_t / (sqrt(3) l k_f) with
  // Table I values (k_t = 0.0346, k_f = 0.0667, l = 0.275) -> 47.44 deg.
  const double ts = std::atan(0.0346 / (std::sqrt(3.0) * 0.275 * 0.0667)) * 180.0 / kPi;
  CHECK(j["theta_singular_deg"].get<double>() == Approx(ts).epsilon(1e-6));

  // Design angle: exists, lies between theta_min_thrust and 90 deg (v_min grows toward 90 deg,
  // Fig. 5), and v_min there is <= m g.
  REQUIRE(j["theta_design_deg"].is_number());
  const double td = j["theta_design_deg"].get<double>();
  CHECK(td > tm);
  CHECK(td < 90.0);
  CHECK(j["v_min_at_design"].get<double>() <= j["airframe"]["weight_N"].get<double>() * (1 + 1e-9));
  CHECK(j["tilt_from_vertical_at_design_deg"].get<double>() == Approx(90.0 - td).epsilon(1e-12));

  // per_rotor: one entry per rotor 1..6; tolerant at the design angle, not at 90 deg.
  REQUIRE(j["per_rotor"].size() == 6);
  for (int k = 0; k < 6; ++k) {
    const json& e = j["per_rotor"][static_cast<size_t>(k)];
    CHECK(e["rotor"] == k + 1);
    CHECK(e["fault_tolerant"] == true);
    CHECK(e["kernel_margin"].get<double>() > 0.0);
    CHECK(e["fault_tolerant_vertical"] == false);
  }

  // Curves: 60:0.5:120 -> 121 angles; 90 deg is on the grid: v_min and f undefined there (null +
  // status), attainable radius 0 (standard hexagon, tau = 0 on the boundary).
  const json& c = j["curves"];
  REQUIRE(c["theta_deg"].size() == 121);
  for (const char* key : {"v_min", "v_min_nominal", "f", "thrust_loss", "kernel_margin", "attainable_radius"})
    CHECK(c[key].size() == 121);
  const size_t k90 = 60;
  CHECK(c["theta_deg"][k90].get<double>() == Approx(90.0));
  CHECK(c["v_min"][k90].is_null());
  CHECK(c["v_min_status"][k90] == "unbounded");
  CHECK(c["f"][k90].is_null());
  CHECK(c["attainable_radius"][k90].get<double>() == 0.0);
  CHECK(c["thrust_loss"][k90].get<double>() == Approx(0.0).margin(1e-15));
  for (const char* key : {"thrust", "f", "torque"}) CHECK(j["units"].contains(key));
  CHECK(j["airframe"]["name"] == "hexacopter_paper");
  CHECK(j["qmax"].get<double>() == 0.01);
}

TEST_CASE("design-tilt-angle: --out writes curves.csv atomically (and plots)", "[apps][design-tilt-angle]") {
  const fs::path dir = scratch("out") / "nested";
  const Run r = run(concat({kHexa, words("--theta-min 70 --theta-max 76 --step 1 --plot"), {"--out", dir.string()}}));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_FALSE(has_nonfinite_token(r.out));
  const std::string text = slurp(dir / "curves.csv");
  CHECK(text.find("theta_deg,tilt_from_vertical_deg,v_min_N") != std::string::npos);  // header with units
  CHECK_FALSE(has_nonfinite_token(text));
  int lines = 0;
  for (char ch : text) lines += ch == '\n';
  CHECK(lines == 2 + 7);  // comment + header + 70..76 step 1
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string()[0] != '.');  // no temporary files left
  if (ftmr::test::on_path("gnuplot")) {
    for (const char* f : {"f_theta.svg", "min_thrust.svg", "thrust_loss.svg"}) {
      INFO(f);
      CHECK(fs::exists(dir / f));
      CHECK(slurp(dir / f).find("<svg") != std::string::npos);
    }
  } else {
    CHECK(r.err.find("gnuplot") != std::string::npos);
  }
}

TEST_CASE("design-tilt-angle: ranges through 90 deg and the singular angle stay finite", "[apps][design-tilt-angle]") {
  // theta_min exactly at the closed-form singular angle (Lemma 1, Table I), theta_max exactly 90.
  const double ts = std::atan(0.0346 / (std::sqrt(3.0) * 0.275 * 0.0667)) * 180.0 / kPi;
  std::ostringstream a;
  a.precision(17);
  a << ts;
  const Run r = run(concat({kHexa, {"--json", "--theta-min", a.str()}, words("--theta-max 90 --step 0.5")}));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_FALSE(has_nonfinite_token(r.out));
  const json j = json::parse(r.out);
  // The paper's optimum is still found on the branch (theta_s, 90 deg) (Example 2).
  REQUIRE(j["theta_min_thrust_deg"].is_number());
  CHECK(j["theta_min_thrust_deg"].get<double>() == Approx(73.0).margin(1.5));
  const json& v = j["curves"]["v_min"];
  CHECK(v.front().is_null());  // v_min -> infinity at theta_s (Example 2): null, not a number
  CHECK(v.back().is_null());   // and at 90 deg
  CHECK(j["curves"]["v_min_status"].front() == "unbounded");

  SECTION("a single failed rotor") {
    const Run r1 = run(concat({kHexa, words("--json --failed 2 --theta-min 72 --theta-max 74 --step 1")}));
    REQUIRE(r1.code == 0);
    const json j1 = json::parse(r1.out);
    REQUIRE(j1["per_rotor"].size() == 1);
    CHECK(j1["per_rotor"][0]["rotor"] == 2);
    CHECK(j1["sweep"]["failed"] == 2);
  }
  SECTION("table output") {
    const Run r2 = run(concat({kHexa, words("--theta-min 72 --theta-max 74 --step 1 --torque-plus-thrust")}));
    REQUIRE(r2.code == 0);
    CHECK(r2.out.find("DESIGN ANGLE") != std::string::npos);
    CHECK_FALSE(has_nonfinite_token(r2.out));
  }
}

TEST_CASE("design-tilt-angle: bad input exits non-zero, names the flag, leaves no output", "[apps][design-tilt-angle]") {
  struct Case {
    Args args;
    std::string must_contain;
  };
  const fs::path bad_toml = scratch("bad") / "negative_mass.toml";
  {
    std::ofstream f(bad_toml);
    f << slurp(std::string(FTMR_DATA_DIR) + "/airframes/hexacopter_paper.toml");
  }
  {  // corrupt the mass: the loader must reject it and name the key
    std::string t = slurp(bad_toml);
    const std::string key = "mass = 1.4";
    REQUIRE(t.find(key) != std::string::npos);
    t.replace(t.find(key), key.size(), "mass = -1.4");
    std::ofstream f(bad_toml, std::ios::trunc);
    f << t;
  }
  const std::vector<Case> cases{
      {concat({kHexa, words("--qmax 0")}), "--qmax"},
      {concat({kHexa, words("--qmax -1")}), "--qmax"},
      {concat({kHexa, words("--theta-min 100 --theta-max 80")}), "--theta-min"},
      {concat({kHexa, words("--theta-min 80 --theta-max 80")}), "--theta-min"},
      {concat({kHexa, words("--step 0")}), "--step"},
      {concat({kHexa, words("--step -0.5")}), "--step"},
      {concat({kHexa, words("--failed 7")}), "unknown rotor"},
      {concat({kHexa, words("--failed 0")}), "--failed"},
      {concat({kHexa, words("--failed two")}), "--failed"},
      {{"--airframe", "/nonexistent/x.toml"}, "/nonexistent/x.toml"},
      {{"--airframe", bad_toml.string()}, "mass"},
      {concat({kHexa, words("--qmax abc")}), "--qmax"},
  };
  for (const Case& c : cases) {
    const fs::path dir = scratch("badout");
    const Run r = run(concat({c.args, {"--json", "--out", dir.string()}}));
    INFO(joined(c.args) << "\nstderr: " << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(c.must_contain) != std::string::npos);
    CHECK(r.out.empty());
    CHECK(no_files_left(dir));
  }
}

TEST_CASE("design-tilt-angle: a quadrotor gets a labelled 'no angle works', not a crash", "[apps][design-tilt-angle]") {
  // Nam et al. Table 1 quadrotor: after one failure 3 rotors remain, rank(B~) = 3 < 4 at every
  // tilt (hand: 3 columns), and the 3 x 3 torque map has no kernel, so no angle is fault tolerant.
  const Run r = run({"--airframe", std::string(FTMR_DATA_DIR) + "/airframes/quadrotor_paper.toml", "--json", "--step", "2"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_FALSE(has_nonfinite_token(r.out));
  const json j = json::parse(r.out);
  CHECK(j["status"] == "no_angle_works");
  CHECK(j["theta_design_deg"].is_null());
  CHECK(j["theta_design_reason"].get<std::string>().find("rank") != std::string::npos);
  CHECK(j["theta_min_thrust_deg"].is_null());
  CHECK(j["theta_singular_deg"].is_null());  // the sweep edges are not singular angles
  CHECK(j["theta_singular_source"].get<std::string>().find("not fault tolerant") != std::string::npos);
  CHECK(j["fault_tolerant_vertical"] == false);
  for (const json& s : j["curves"]["v_min_status"]) CHECK(s == "rank_deficient");
  for (const json& s : j["curves"]["f_status"]) CHECK(s == "unbounded");
  REQUIRE(j["per_rotor"].size() == 4);
  for (const json& e : j["per_rotor"]) {
    CHECK(e["fault_tolerant"] == false);
    CHECK(e["kernel_margin"].is_null());
  }
}

TEST_CASE("design-tilt-angle: realistic torque/thrust ratio says that no swept angle works", "[apps][design-tilt-angle]") {
  // RotorS firefly preset: k_t/k_f = 0.016 m (docs/papers.md H12). Over the default 60..120 deg
  // the failure-case v_min exceeds m g everywhere; the least-bad angle lies at the range edge.
  const Run r = run({"--airframe", std::string(FTMR_DATA_DIR) + "/airframes/rotors_firefly.toml", "--json", "--step", "2"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const json j = json::parse(r.out);
  CHECK(j["status"] == "no_angle_works");
  CHECK(j["theta_design_deg"].is_null());
  const std::string why = j["theta_design_reason"].get<std::string>();
  CHECK(why.find("m g") != std::string::npos);
  CHECK(why.find("edge of the swept range") != std::string::npos);
  for (const json& v : j["curves"]["v_min"])
    if (v.is_number()) CHECK(v.get<double>() > j["airframe"]["weight_N"].get<double>());
}

TEST_CASE("design-tilt-angle: plots have labelled axes with units, without gnuplot CSV only", "[apps][design-tilt-angle]") {
  const Args args = concat({kHexa, words("--theta-min 85 --theta-max 95 --step 1 --json")});
  // Progress goes to stderr, the JSON alone to stdout.
  {
    const fs::path dir = scratch("plots");
    const Run r = run(concat({args, {"--out", dir.string(), "--plot"}}));
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("sweeping") != std::string::npos);
    CHECK(json::parse(r.out).is_object());
    // gnuplot-nox is one of the packages scripts/setup.sh installs: without it the plot checks
    // below could not run, so its absence is a failure here (the no-gnuplot path is the next block).
    INFO("gnuplot on PATH (package gnuplot-nox, scripts/setup.sh)");
    REQUIRE(ftmr::test::on_path("gnuplot"));
    const std::string v = slurp(dir / "min_thrust.svg"), f = slurp(dir / "f_theta.svg"),
                      l = slurp(dir / "thrust_loss.svg");
    for (const std::string* s : {&v, &f, &l}) CHECK(s->find("theta [deg]") != std::string::npos);
    CHECK(v.find("[N]") != std::string::npos);
    CHECK(f.find("[command units]") != std::string::npos);
    CHECK(l.find("thrust loss [%]") != std::string::npos);
    CHECK(v.find("hexacopter_paper") != std::string::npos);  // '_' escaped, not a subscript
  }
  {  // PATH without gnuplot: a message on stderr, exit 0, curves.csv but no SVG.
    const fs::path dir = scratch("noplot");
    const Run r = run_with_env({"PATH=/nonexistent"}, concat({args, {"--out", dir.string(), "--plot"}}));
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("gnuplot not found") != std::string::npos);
    CHECK(fs::exists(dir / "curves.csv"));
    CHECK_FALSE(fs::exists(dir / "min_thrust.svg"));
    CHECK(json::parse(r.out).is_object());
  }
}
