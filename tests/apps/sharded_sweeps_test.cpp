// End-to-end tests of the sharded scenario sweeps and the --timings files (docs/sharding.md;
// apps/simulate-scenario.cpp, apps/ftmr-merge.cpp), and of the parameter
// uncertainty of verify-envelope (docs/envelope.md). The claim under test: a shard's cases do not
// depend on the shard, so the unsharded run is the reference every merge must reproduce byte for
// byte; and a draw of the uncertainty is seeded from the cell index, so sharding changes nothing
// there either.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using ftmr::test::concat;
using ftmr::test::joined;
using ftmr::test::slurp;
using ftmr::test::words;
using Args = std::vector<std::string>;
using Run = ftmr::test::RunResult;

fs::path scratch(const std::string& name) { return ftmr::test::scratch_dir("sharded", name); }

Run scenario(const Args& a) { return ftmr::test::run_process(FTMR_SIMULATE_SCENARIO_EXE, a); }
Run envelope(const Args& a) { return ftmr::test::run_process(FTMR_VERIFY_ENVELOPE_EXE, a); }
Run merge(const Args& a) { return ftmr::test::run_process(FTMR_MERGE_EXE, a); }

std::string paper() { return std::string(FTMR_SOURCE_DIR) + "/data/airframes/quadrotor_paper.toml"; }

/// I-2 at 40 deg steps (3 x 3 cells), 1 s runs, PD only: 9 x (1 + 4 candidates) runs.
Args small_grid() { return words("--scenario I-2 --grid-step 40 --duration 1 --controller PD"); }
/// Scenario I, 7 draws, 0.5 s runs, every controller.
/// (--replan: a flag recorded in the shard header as "--replan=true" and parsed back by the merge.)
Args small_mc() { return words("--scenario I --runs 7 --duration 0.5 --seed 3 --replan"); }

/// A small envelope: phi0 in {-30, -10, 10, 30} x theta0 in {-20, 0, 20} deg, 3 s runs.
Args small_envelope() {
  return concat({{"--airframe", paper()},
                 words("--failed-rotor 4 --phi0-range -30 30 --theta0-range -20 20 --step 20 --duration 3")});
}

void write_text(const fs::path& p, const std::string& s) {
  std::FILE* f = std::fopen(p.c_str(), "wb");
  REQUIRE(f);
  std::fwrite(s.data(), 1, s.size(), f);
  std::fclose(f);
}

/// A --timings file: one JSON object naming the tool, a wall time >= 0 and the cases run.
void check_timings(const fs::path& file, const std::string& tool, long cases) {
  INFO(file.string());
  REQUIRE(fs::exists(file));
  const json t = json::parse(slurp(file));
  CHECK(t.at("tool") == tool);
  CHECK(t.at("wall_s").is_number());
  CHECK(t.at("wall_s").get<double>() >= 0);
  CHECK(t.at("cases") == cases);
  CHECK(t.at("threads").is_number_integer());
}

}  // namespace

TEST_CASE("simulate-scenario I-2: 2 shards merged by ftmr-merge are byte-identical to the unsharded run",
          "[apps][simulate-scenario][ftmr-merge]") {
  const fs::path whole = scratch("grid_whole"), shards = scratch("grid_shards"), merged = scratch("grid_merged");
  const Run u = scenario(concat({small_grid(), {"--json", "--out", whole.string(), "--timings",
                                                (whole / "timings.json").string()}}));
  INFO(u.err);
  REQUIRE(u.code == 0);
  check_timings(whole / "timings.json", "simulate-scenario", 9);
  for (const char* k : {"0/2", "1/2"}) {
    const Run s = scenario(concat({small_grid(), {"--json", "--shard", k, "--out", shards.string()}}));
    INFO(s.err);
    REQUIRE(s.code == 0);
  }
  CHECK(fs::exists(shards / "scenario_shard_0_of_2.jsonl"));
  CHECK_FALSE(fs::exists(shards / "scenario_I-2_summary.json"));  // a shard writes only its shard file
  const Run m = merge({shards.string(), "--json", "--out", merged.string()});
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(m.out == u.out);
  for (const char* f : {"scenario_I-2_summary.json", "scenario_I-2_PD.csv", "scenario_shard_0_of_1.jsonl"}) {
    INFO(f);
    CHECK_FALSE(slurp(whole / f).empty());
    CHECK(slurp(merged / f) == slurp(whole / f));
  }
  // The text table too.
  const Run ut = scenario(small_grid());
  const Run mt = merge({shards.string()});
  REQUIRE(mt.code == 0);
  CHECK(mt.out == ut.out);
}

TEST_CASE("simulate-scenario I: 3 Monte Carlo shards merge byte-identically, missing, duplicate and changed input refused",
          "[apps][simulate-scenario][ftmr-merge]") {
  const Run u = scenario(concat({small_mc(), {"--json"}}));
  INFO(u.err);
  REQUIRE(u.code == 0);
  std::vector<fs::path> dirs;
  for (int k = 0; k < 3; ++k) {
    dirs.push_back(scratch("mc" + std::to_string(k)));
    const Run s = scenario(concat({small_mc(), {"--shard", std::to_string(k) + "/3", "--threads", "1", "--out",
                                                dirs.back().string(), "--timings",
                                                (dirs.back() / "t.json").string()}}));
    INFO(s.err);
    REQUIRE(s.code == 0);
    check_timings(dirs.back() / "t.json", "simulate-scenario", k == 0 ? 3 : 2);  // cases 0,3,6 | 1,4 | 2,5
  }
  const Run m = merge({dirs[2].string(), dirs[0].string(), dirs[1].string(), "--json"});
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(m.out == u.out);
  const Run missing = merge({dirs[0].string(), dirs[2].string()});
  CHECK(missing.code == 2);
  CHECK(missing.err.find("missing 2: 1, 4 (shards without a file: 1)") != std::string::npos);
  CHECK(missing.out.empty());
  const Run dup = merge({dirs[0].string(), dirs[1].string(), dirs[2].string(), dirs[2].string()});
  CHECK(dup.code == 2);
  CHECK(dup.err.find("duplicate 2: 2, 5") != std::string::npos);
  // An envelope shard and a scenario shard are not one sweep.
  const fs::path env = scratch("mc_env");
  REQUIRE(envelope(concat({small_envelope(), {"--controller", "PD", "--out", env.string()}})).code == 0);
  const Run mixed = merge({dirs[0].string(), env.string()});
  CHECK(mixed.code == 2);
  CHECK(mixed.err.find("one sweep per merge") != std::string::npos);
  // A scenario file changed after the shards ran is refused (the merge would replay other cases).
  const fs::path sc = scratch("mc_file"), a = scratch("mc_file_a");
  std::string text = slurp(fs::path(FTMR_SOURCE_DIR) / "data/scenarios/I.toml");
  const std::string rel = "\"../airframes/quadrotor_paper.toml\"";  // relative to the shipped file
  REQUIRE(text.find(rel) != std::string::npos);
  text.replace(text.find(rel), rel.size(), "\"" + paper() + "\"");
  write_text(sc / "I.toml", text);
  REQUIRE(scenario(concat({{"--scenario-file", (sc / "I.toml").string()}, words("--runs 2 --duration 0.2"),
                           {"--out", a.string()}}))
              .code == 0);
  CHECK(merge({a.string()}).code == 0);
  write_text(sc / "I.toml", text + "\n# edited\n");
  const Run changed = merge({a.string()});
  CHECK(changed.code == 2);
  CHECK(changed.err.find("inputs: expected the files the shards read, unchanged") != std::string::npos);
}

TEST_CASE("simulate-scenario III --compare-governor: 2 shards merged are byte-identical, the computation only in --timings",
          "[apps][simulate-scenario][ftmr-merge]") {
  // 3 runs (noise seeds 1, 2, 3 = seed + k) of both sides, 2 s each: shard 0 flies runs 0, 2.
  const Args iii = words("--scenario III --compare-governor --runs 3 --duration 2 --noise-seed 1");
  const fs::path whole = scratch("iii_whole"), shards = scratch("iii_shards"), merged = scratch("iii_merged");
  const Run u = scenario(concat({iii, {"--json", "--out", whole.string()}}));
  INFO(u.err);
  REQUIRE(u.code == 0);
  for (int k = 0; k < 2; ++k) {
    const fs::path t = shards / ("t" + std::to_string(k) + ".json");
    const Run s = scenario(concat({iii, {"--shard", std::to_string(k) + "/2", "--out", shards.string(), "--timings",
                                         t.string()}}));
    INFO(s.err);
    REQUIRE(s.code == 0);
    check_timings(t, "simulate-scenario", k == 0 ? 2 : 1);
    // The shard's own measured computation: every run it flew is timed, on both sides.
    const json c = json::parse(slurp(t)).at("computation").at("comparison");
    CHECK(c.at("planner").at("timed_runs") == (k == 0 ? 2 : 1));
    CHECK(c.at("governor").at("per_run").size() == (k == 0 ? 2u : 1u));
  }
  CHECK_FALSE(fs::exists(shards / "scenario_III_governor_comparison.json"));  // a shard writes only its shard file
  const Run m = merge({shards.string(), "--json", "--out", merged.string()});
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(m.out == u.out);
  CHECK(json::parse(m.out).at("comparison").at("planner").at("runs") == 3);
  for (const char* f : {"scenario_III_governor_comparison.json", "scenario_shard_0_of_1.jsonl"}) {
    INFO(f);
    CHECK_FALSE(slurp(whole / f).empty());
    CHECK(slurp(merged / f) == slurp(whole / f));
  }
  // A shard file never holds a measured time.
  CHECK(slurp(shards / "scenario_shard_0_of_2.jsonl").find("compute_mean") == std::string::npos);
  // The text table too.
  const Run ut = scenario(iii);
  const Run mt = merge({shards.string()});
  REQUIRE(mt.code == 0);
  CHECK(mt.out == ut.out);
}

TEST_CASE("simulate-scenario --shard: only the sweeps shard, a bad K/N names the flag", "[apps][simulate-scenario]") {
  const fs::path out = scratch("bad_shard");
  fs::remove_all(out);
  const Run ii = scenario(concat({words("--scenario II --shard 0/2 --duration 0.1"), {"--out", out.string()}}));
  CHECK(ii.code == 2);
  CHECK(ii.err.find("--shard: expected scenario I, I-2 or III --compare-governor") != std::string::npos);
  // The governor's horizon sweep is one invocation (not sharded).
  const Run hs = scenario(words("--scenario III --governor-horizon-sweep 0.2 --runs 2 --duration 0.1 --shard 1/2"));
  CHECK(hs.code == 2);
  CHECK(hs.err.find("--governor-horizon-sweep") != std::string::npos);
  const Run kn = scenario(concat({small_mc(), {"--shard", "3/3"}}));
  CHECK(kn.code == 2);
  CHECK(kn.err.find("--shard: expected K/N") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "scenario_shard_0_of_2.jsonl"));
}

TEST_CASE("verify-envelope --timings: the wall clock goes to its own file, --json stays byte-identical",
          "[apps][verify-envelope]") {
  const fs::path dir = scratch("timings");
  const Run a = envelope(concat({small_envelope(), {"--json", "--timings", (dir / "a.json").string()}}));
  const Run b = envelope(concat({small_envelope(), {"--json", "--timings", (dir / "b.json").string(), "--threads", "2"}}));
  INFO(a.err);
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  CHECK(a.out == b.out);
  CHECK(a.out.find("wall") == std::string::npos);
  check_timings(dir / "a.json", "verify-envelope", 12);
  check_timings(dir / "b.json", "verify-envelope", 12);
  CHECK(json::parse(slurp(dir / "b.json")).at("threads") == 2);
}

TEST_CASE("verify-envelope uncertainty: every-draw verdicts, worst draw reported, shard-independent draws",
          "[apps][verify-envelope][ftmr-merge]") {
  const Args unc = words("--controller PD --uncertainty-mass 0.1 --uncertainty-inertia 0.1 --uncertainty-thrust 0.05 "
                         "--draws 3 --seed 5");
  const Run nominal = envelope(concat({small_envelope(), words("--controller PD --json")}));
  const Run u = envelope(concat({small_envelope(), unc, {"--json"}}));
  INFO(u.err);
  REQUIRE(nominal.code == 0);
  REQUIRE(u.code == 0);
  const json jn = json::parse(nominal.out), ju = json::parse(u.out);
  CHECK(ju.at("settings").at("uncertainty").at("draws") == 3);
  REQUIRE(ju.at("cells").size() == jn.at("cells").size());
  for (size_t i = 0; i < ju.at("cells").size(); ++i) {
    const json& c = ju.at("cells")[i];
    INFO("cell " << i);
    // Certified only if certified for every draw, recovered only if every draw recovered.
    CHECK(c.at("certified") == (c.at("draws_certified") == 3));
    CHECK(c.at("simulated_recovered") == (c.at("draws_recovered") == 3));
    CHECK(c.at("worst_draw").get<int>() >= 0);
    CHECK(c.at("worst_draw").get<int>() < 3);
    // The draws are checked against the nominal plan: a draw can remove a certificate, never add one.
    if (c.at("certified").get<bool>()) CHECK(jn.at("cells")[i].at("certified").get<bool>());
  }
  // Draws with all fractions 0 are the nominal vehicle: the verdicts of the nominal run.
  const Run zero = envelope(concat({small_envelope(), words("--controller PD --draws 2 --json")}));
  REQUIRE(zero.code == 0);
  const json jz = json::parse(zero.out);
  for (const char* k : {"certified", "simulated_recovered", "certified_and_recovered"})
    CHECK(jz.at("summary").at("PD").at(k) == jn.at("summary").at("PD").at(k));
  // Sharded: the same draws (seeded from seed, cell and draw index), so the merge is the run.
  const fs::path s = scratch("unc_shards");
  for (const char* k : {"0/2", "1/2"}) REQUIRE(envelope(concat({small_envelope(), unc, {"--shard", k, "--out", s.string()}})).code == 0);
  const Run m = merge({s.string(), "--json"});
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(m.out == u.out);
  // Bad input names the flag.
  const Run big = envelope(concat({small_envelope(), words("--uncertainty-mass 0.7 --draws 2")}));
  CHECK(big.code == 2);
  CHECK(big.err.find("--uncertainty-mass: expected a fraction in [0, 0.5]") != std::string::npos);
  const Run nodraws = envelope(concat({small_envelope(), words("--uncertainty-inertia 0.1")}));
  CHECK(nodraws.code == 2);
  CHECK(nodraws.err.find("--draws: expected") != std::string::npos);
}

TEST_CASE("design-tilt-angle --airframes: 2 shards merged are byte-identical to the list run, a piece is the single run",
          "[apps][design-tilt-angle][ftmr-merge]") {
  const std::string a = std::string(FTMR_SOURCE_DIR) + "/data/airframes/";
  const Args list = {"--airframes", a + "hexacopter_paper.toml", a + "rotors_firefly.toml", a + "quadrotor_paper.toml",
                     "--step", "10"};
  auto tilt = [](const Args& x) { return ftmr::test::run_process(FTMR_DESIGN_TILT_ANGLE_EXE, x); };
  const fs::path whole = scratch("tilt_whole"), shards = scratch("tilt_shards");
  const Run u = tilt(concat({list, {"--json", "--out", whole.string(), "--timings", (whole / "t.json").string()}}));
  INFO(u.err);
  REQUIRE(u.code == 0);
  check_timings(whole / "t.json", "design-tilt-angle", 3);
  for (const char* k : {"0/2", "1/2"}) REQUIRE(tilt(concat({list, {"--shard", k, "--out", shards.string()}})).code == 0);
  const Run m = merge({shards.string(), "--json"});
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(m.out == u.out);
  CHECK(slurp(whole / "tilt_sweeps.json") == u.out);
  CHECK(merge({shards.string()}).out == tilt(list).out);  // the text too
  // Airframe 1 of the list is exactly the single-airframe study of that file.
  const Run one = tilt({"--airframe", a + "rotors_firefly.toml", "--step", "10", "--json"});
  REQUIRE(one.code == 0);
  CHECK(json::parse(u.out).at("airframes")[1] == json::parse(one.out));
  const Run bad = tilt({"--airframe", a + "rotors_firefly.toml", "--shard", "0/2"});
  CHECK(bad.code == 2);
  CHECK(bad.err.find("--shard: expected --airframes") != std::string::npos);
  const Run missing = merge({shards.string(), whole.string()});  // shard count 2 and 1 are not one sweep
  CHECK(missing.code == 2);
}
