// End-to-end tests of verify-envelope and ftmr-merge (apps/verify-envelope.cpp, apps/ftmr-merge.cpp,
// docs/envelope.md): the JSON contract, byte-identical output across threads and across shards merged by
// ftmr-merge (the claim under test: sharding and threads change nothing, so the unsharded run is
// the reference), a 2-shard sweep driven by GNU parallel (docs/sharding.md; FAILS if `parallel` is
// missing - scripts/setup.sh installs it), and bad input (exit 2, the flag named, nothing written).
#include <algorithm>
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

fs::path scratch(const std::string& name) { return ftmr::test::scratch_dir("envelope", name); }

Run envelope(const Args& a) { return ftmr::test::run_process(FTMR_VERIFY_ENVELOPE_EXE, a); }
Run merge(const Args& a) { return ftmr::test::run_process(FTMR_MERGE_EXE, a); }

std::string paper() { return std::string(FTMR_SOURCE_DIR) + "/data/airframes/quadrotor_paper.toml"; }

/// A small sweep: phi0 in {-30, -10, 10, 30} x theta0 in {-20, 0, 20} deg, 4 s runs, two phi_PE.
Args small() {
  return concat({{"--airframe", paper()},
                 words("--failed-rotor 4 --phi0-range -30 30 --theta0-range -20 20 --step 20 --duration 4 "
                       "--phi-pe 20 40")});
}

bool empty_dir(const fs::path& dir) { return !fs::exists(dir) || fs::directory_iterator(dir) == fs::directory_iterator(); }

bool has_nan_text(const std::string& s) { return s.find("nan") != std::string::npos || s.find("NaN") != std::string::npos; }

}  // namespace

TEST_CASE("verify-envelope --json: one record per (cell, controller) with the contract's keys",
          "[apps][verify-envelope]") {
  const Run r = envelope(concat({small(), {"--json"}}));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_FALSE(has_nan_text(r.out));
  const json j = json::parse(r.out);
  // 4 x 3 cells x 3 controllers (default --controller all).
  REQUIRE(j.at("cells").size() == 36);
  for (const json& c : j.at("cells")) {
    for (const char* k : {"phi0_deg", "theta0_deg", "controller", "certified", "simulated_recovered",
                          "max_attitude_error_deg", "saturation_time_s", "saturation_excess_N", "best_phi_pe_deg"})
      CHECK(c.contains(k));
    CHECK(c.at("certified").is_boolean());
    CHECK(c.at("candidates").size() == 2);  // --phi-pe 20 40
  }
  // Row-major cells, controllers inside a cell (case 0 = (-30, -20) deg; case 1 = (-30, 0) deg).
  CHECK(j.at("cells")[0].at("phi0_deg") == -30.0);
  CHECK(j.at("cells")[0].at("theta0_deg") == -20.0);
  CHECK(j.at("cells")[0].at("controller") == "PD");
  CHECK(j.at("cells")[1].at("controller") == "SMC");
  CHECK(j.at("cells")[3].at("theta0_deg") == 0.0);
  for (const char* law : {"PD", "SMC", "BSC"}) {
    const json& s = j.at("summary").at(law);
    CHECK(s.at("cells") == 12);
    CHECK(s.contains("certified_share"));
    CHECK(s.contains("certified_but_failed"));
    // The four classes partition the cells (envelope.hpp), and the counts are those of the records.
    const json& k = s.at("class_counts");
    CHECK(k.at("certified").get<long>() + k.at("simulated_only").get<long>() + k.at("failed").get<long>() +
              k.at("certified_but_failed").get<long>() ==
          12);
    for (const char* cls : {"certified", "simulated_only", "failed", "certified_but_failed"}) {
      long n = 0;
      for (const json& c : j.at("cells")) n += c.at("controller") == law && c.at("class") == cls;
      CHECK(k.at(cls).get<long>() == n);
    }
    long certified = 0, recovered = 0;
    for (const json& c : j.at("cells"))
      if (c.at("controller") == law) {
        certified += c.at("certified").get<bool>();
        recovered += c.at("simulated_recovered").get<bool>();
      }
    CHECK(s.at("certified").get<long>() == certified);
    CHECK(s.at("simulated_recovered").get<long>() == recovered);
  }
  // Progress on stderr, no wall-clock figure in the result.
  CHECK(r.err.find("cases in") != std::string::npos);
  CHECK(r.out.find("elapsed") == std::string::npos);
}

TEST_CASE("verify-envelope: 1 and 2 threads give byte-identical output", "[apps][verify-envelope]") {
  const Run a = envelope(concat({small(), {"--json", "--threads", "1"}}));
  const Run b = envelope(concat({small(), {"--json", "--threads", "2"}}));
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  CHECK(a.out == b.out);
}

TEST_CASE("verify-envelope: 2 shards merged by ftmr-merge are byte-identical to the unsharded run",
          "[apps][verify-envelope][ftmr-merge]") {
  const fs::path whole = scratch("whole"), s0 = scratch("s0"), s1 = scratch("s1"), merged = scratch("merged");
  const Run u = envelope(concat({small(), {"--json", "--out", whole.string()}}));
  INFO(u.err);
  REQUIRE(u.code == 0);
  const Run a = envelope(concat({small(), {"--json", "--shard", "0/2", "--out", s0.string()}}));
  const Run b = envelope(concat({small(), {"--json", "--shard", "1/2", "--out", s1.string()}}));
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  CHECK(json::parse(a.out).at("cells").size() == 18);  // cases 0, 2, ..., 10 x 3 controllers
  CHECK(fs::exists(s0 / "envelope_shard_0_of_2.jsonl"));
  CHECK_FALSE(fs::exists(s0 / "envelope.json"));  // a shard writes only its shard file
  const Run m = merge({s0.string(), s1.string(), "--json", "--out", merged.string()});
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(m.out == u.out);
  for (const char* f : {"envelope.json", "envelope.csv", "envelope_shard_0_of_1.jsonl"}) {
    INFO(f);
    CHECK(slurp(merged / f) == slurp(whole / f));
    CHECK_FALSE(slurp(whole / f).empty());
  }
  CHECK(slurp(whole / "envelope.json") == u.out);
  // The text summary too.
  const Run ut = envelope(small());
  const Run mt = merge({s1.string(), s0.string()});
  REQUIRE(mt.code == 0);
  CHECK(mt.out == ut.out);
  // The unsharded run's own shard file merges into itself.
  CHECK(merge({whole.string(), "--json"}).out == u.out);
}

TEST_CASE("ftmr-merge: missing and duplicate cases are errors that list them", "[apps][ftmr-merge]") {
  const fs::path s0 = scratch("m0"), s1 = scratch("m1"), out = scratch("mout");
  REQUIRE(envelope(concat({small(), {"--shard", "0/2", "--out", s0.string()}})).code == 0);
  const Run missing = merge({s0.string(), "--out", out.string()});
  CHECK(missing.code == 2);
  CHECK(missing.err.find("missing 6: 1, 3, 5, 7, 9, 11") != std::string::npos);
  CHECK(missing.err.find("shards without a file: 1") != std::string::npos);
  CHECK(empty_dir(out));
  const Run dup = merge({s0.string(), s0.string()});
  CHECK(dup.code == 2);
  CHECK(dup.err.find("duplicate 6") != std::string::npos);
  // A different sweep (other --duration) is not merged with this one.
  Args shorter = small();
  *(std::find(shorter.begin(), shorter.end(), "--duration") + 1) = "3";
  REQUIRE(envelope(concat({shorter, {"--shard", "1/2", "--out", s1.string()}})).code == 0);
  const Run other = merge({s0.string(), s1.string()});
  CHECK(other.code == 2);
  CHECK(other.err.find("different header") != std::string::npos);
  // A truncated shard file is named.
  const std::string text = slurp(s0 / "envelope_shard_0_of_2.jsonl");
  const fs::path cut = scratch("cut");
  {
    std::FILE* f = std::fopen((cut / "envelope_shard_0_of_2.jsonl").c_str(), "wb");
    REQUIRE(f);
    const std::string part = text.substr(0, text.rfind('\n', text.size() - 2) + 1);  // last case dropped
    std::fwrite(part.data(), 1, part.size(), f);
    std::fclose(f);
  }
  const Run trunc = merge({cut.string()});
  CHECK(trunc.code == 2);
  CHECK(trunc.err.find("truncated") != std::string::npos);
  CHECK(merge({scratch("nothing").string()}).code == 2);
}

TEST_CASE("verify-envelope: bad input exits 2, names the flag and writes nothing", "[apps][verify-envelope]") {
  const fs::path out = scratch("bad");
  fs::remove_all(out);
  const std::string base = "--failed-rotor 4 --phi0-range -10 10 --theta0-range -10 10 --step 10";
  struct Bad {
    std::string args, needle;
  };
  const std::vector<Bad> bad{
      {"--failed-rotor 4 --phi0-range -10 10 --theta0-range -10 10 --step 0", "--step: expected > 0"},
      {"--failed-rotor 4 --phi0-range 10 -10 --theta0-range -10 10 --step 5", "--phi0-range: expected LO <= HI"},
      {"--failed-rotor 4 --phi0-range -10 10 --theta0-range -95 10 --step 5", "--theta0-range: expected"},
      {base + " --shard 2/2", "--shard: expected K/N"},
      {base + " --shard x", "--shard: expected K/N"},
      {base + " --controller LQR", "--controller: expected PD, SMC, BSC or all"},
      {base + " --phi-pe 85", "PE-feasible"},
      {base + " --phi-pe 20 20", "--phi-pe: expected distinct"},
      {"--failed-rotor 5 --phi0-range -10 10 --theta0-range -10 10 --step 10", "--failed-rotor"},
      {"--failed-rotor 4 --phi0-range -40 40 --theta0-range -40 40 --step 0.0001", "--step 0.0001 deg"},
      {base + " --dt 1e-7", "steps per run"},
      {base + " --threads 0", "--threads: expected"},
      {base + " --hold-periods -1", "--hold-periods: expected"},
      {base + " --hold-periods 2 --full-duration", "--hold-periods: expected no --full-duration"},
  };
  for (const Bad& b : bad) {
    const Args args = concat({{"--airframe", paper()}, words(b.args), {"--out", out.string(), "--json"}});
    const Run r = envelope(args);
    INFO(joined(args) << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(b.needle) != std::string::npos);
    CHECK(r.out.empty());
    CHECK(empty_dir(out));
  }
  const Run noframe = envelope(concat({{"--airframe", "/nonexistent.toml"}, words(base), {"--out", out.string()}}));
  CHECK(noframe.code == 2);
  CHECK(noframe.err.find("--airframe") != std::string::npos);
  CHECK(empty_dir(out));
  const Run missing = envelope(concat({{"--airframe", paper()}, words("--failed-rotor 4 --step 5")}));
  CHECK(missing.code == 2);
}

TEST_CASE("GNU parallel runs a 2-shard sweep and ftmr-merge combines it byte-identically",
          "[apps][verify-envelope][parallel]") {
  // docs/sharding.md. Not a skip: CI must have GNU parallel (scripts/setup.sh installs `parallel`).
  const std::string parallel = ftmr::test::find_on_path("parallel");
  INFO("GNU parallel is not on PATH: install the Debian package `parallel` (scripts/setup.sh does)");
  REQUIRE_FALSE(parallel.empty());
  const fs::path dir = scratch("parallel"), whole = scratch("parallel_whole");
  const fs::path joblog = dir / "joblog.tsv";
  const Args cmd = concat({{parallel, "--will-cite", "--halt", "now,fail=1", "--joblog", joblog.string(),
                            FTMR_VERIFY_ENVELOPE_EXE},
                           small(),
                           {"--shard", "{}/2", "--out", (dir / "out").string(), ":::", "0", "1"}});
  const Run p = ftmr::test::run_process(parallel, Args(cmd.begin() + 1, cmd.end()));
  INFO(joined(cmd) << "\n" << p.err);
  REQUIRE(p.code == 0);
  CHECK(fs::exists(dir / "out" / "envelope_shard_0_of_2.jsonl"));
  CHECK(fs::exists(dir / "out" / "envelope_shard_1_of_2.jsonl"));
  // The joblog has a header and one line per job (what --resume-failed reads).
  const std::string log = slurp(joblog);
  CHECK(std::count(log.begin(), log.end(), '\n') == 3);
  const Run m = merge({(dir / "out").string(), "--json"});
  INFO(m.err);
  REQUIRE(m.code == 0);
  const Run u = envelope(concat({small(), {"--json"}}));
  REQUIRE(u.code == 0);
  CHECK(m.out == u.out);
  // --resume-failed with every job done re-runs nothing and keeps the shards.
  const Args again = concat({{"--will-cite", "--resume-failed", "--joblog", joblog.string(), FTMR_VERIFY_ENVELOPE_EXE},
                             small(),
                             {"--shard", "{}/2", "--out", (dir / "out").string(), ":::", "0", "1"}});
  const Run r = ftmr::test::run_process(parallel, again);
  CHECK(r.code == 0);
  CHECK(merge({(dir / "out").string(), "--json"}).out == u.out);
}

TEST_CASE("verify-envelope: early end by default, --full-duration flies every run to the end, throughput on "
          "stderr and in --timings only",
          "[apps][verify-envelope][early_end]") {
  // The small sweep (4 s runs, phi_PE 20 and 40 deg): the contract of the two modes.
  const fs::path dir = scratch("early");
  fs::create_directories(dir);
  const fs::path timings = dir / "timings.json";
  const Run e = envelope(concat({small(), {"--json", "--timings", timings.string()}}));
  const Run f = envelope(concat({small(), {"--json", "--full-duration"}}));
  INFO(e.err << f.err);
  REQUIRE(e.code == 0);
  REQUIRE(f.code == 0);
  const json je = json::parse(e.out), jf = json::parse(f.out);
  CHECK(je.at("settings").at("early_end").at("enabled") == true);
  CHECK(jf.at("settings").at("early_end").at("enabled") == false);
  REQUIRE(je.at("cells").size() == jf.at("cells").size());
  long ended = 0;
  for (size_t i = 0; i < je.at("cells").size(); ++i) {
    const json &a = je.at("cells")[i], &b = jf.at("cells")[i];
    CHECK(a.at("class") == b.at("class"));  // docs/envelope.md: the early end changes no class
    CHECK(b.at("ended_early") == false);
    if (a.at("ended_early").get<bool>()) {
      ++ended;
      CHECK(a.at("t_end_s").get<double>() < 4.0);  // --duration 4
      CHECK(a.at("simulated_recovered") == true);
    } else if (b.at("crash_time_s").is_null()) {
      CHECK(b.at("t_end_s").get<double>() == Approx(4.0).margin(1e-9));
    }
  }
  CHECK(ended > 0);
  // Throughput: stderr and the timings file, never stdout.
  CHECK(e.err.find("steps/s per thread") != std::string::npos);
  CHECK(e.err.find("Simulator::step alone") != std::string::npos);
  CHECK(e.out.find("steps_per_s") == std::string::npos);
  const json t = json::parse(slurp(timings));
  const json& c = t.at("computation");
  CHECK(c.at("simulated_steps").get<long>() > 0);
  CHECK(c.at("simulator_step_s").get<double>() > 0);
  CHECK(c.at("floor_ratio").get<double>() ==
        Approx(c.at("simulated_steps_per_s_per_thread").get<double>() * c.at("simulator_step_s").get<double>()));
}
