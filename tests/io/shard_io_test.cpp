// The shard-file layer (io/shard_io.hpp): digests that refuse an edited shard, bounds checked
// before anything is allocated from a header, and the sweep check.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "../support/fuzz_inputs.hpp"
#include "ftmr/io/envelope_io.hpp"
#include "ftmr/io/shard_io.hpp"
#include "ftmr/io/tilt_design_io.hpp"

namespace fs = std::filesystem;
using namespace ftmr::io;
using nlohmann::json;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ftmr_shard_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A two-case shard 0/2 of a four-case sweep, as the writers build it.
std::string sample_shard() {
  json h;
  h["format"] = "ftmr-test-shard";
  h["version"] = 1;
  h["total_cases"] = 4;
  h["shard"] = {{"index", 0}, {"count", 2}};
  h["cases"] = 2;
  return shard_jsonl(h, {R"({"case":0,"sat_time_s":0.5})", R"({"case":2,"sat_time_s":1.25})"});
}

std::string message_of(const fs::path& f) {
  try {
    (void)read_shard_file(f);
  } catch (const BadInput& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("file_digest is FNV-1a 64 (published test vectors)", "[io][shard]") {
  // FNV-1a 64-bit of "" is the offset basis 0xcbf29ce484222325 and of "a" 0xaf63dc4c8601ec8c
  // (the test vectors of the FNV reference, isthe.com/chongo/tech/comp/fnv).
  const fs::path d = fresh_dir("fnv");
  write(d / "empty", "");
  write(d / "a", "a");
  CHECK(file_digest(d / "empty") == "fnv1a64:cbf29ce484222325");
  CHECK(file_digest(d / "a") == "fnv1a64:af63dc4c8601ec8c");
  fs::remove_all(d);
}

TEST_CASE("a shard as written reads back, and any edit of a case or the header is refused", "[io][shard]") {
  const fs::path d = fresh_dir("digest");
  const std::string text = sample_shard();
  write(d / "ok_shard_0_of_2.jsonl", text);
  const ShardFile s = read_shard_file(d / "ok_shard_0_of_2.jsonl");
  CHECK(s.indices == std::vector<long>{0, 2});
  CHECK(s.case_lines.size() == 2);
  CHECK(s.header_key.find("digest") == std::string::npos);  // shards of one sweep differ in their digests

  // One flipped value in a case line (the same length, still valid JSON): the cases digest differs.
  std::string flipped = text;
  flipped.replace(flipped.find("1.25"), 4, "1.26");
  write(d / "flip_shard_0_of_2.jsonl", flipped);
  CHECK_THAT(message_of(d / "flip_shard_0_of_2.jsonl"), Catch::Contains("digest.cases"));

  // An edited header (another total): the header digest differs.
  std::string header = text;
  header.replace(header.find("\"total_cases\":4"), 15, "\"total_cases\":6");
  write(d / "head_shard_0_of_2.jsonl", header);
  CHECK_THAT(message_of(d / "head_shard_0_of_2.jsonl"), Catch::Contains("digest.header"));

  // A shard without a digest (an older format or a hand-made file) is refused with the way out.
  json h = json::parse(text.substr(0, text.find('\n')));
  h.erase("digest");
  write(d / "old_shard_0_of_2.jsonl", h.dump() + "\n" + text.substr(text.find('\n') + 1));
  CHECK_THAT(message_of(d / "old_shard_0_of_2.jsonl"), Catch::Contains("digest: expected") && Catch::Contains("re-run"));
  fs::remove_all(d);
}

TEST_CASE("header bounds are checked before anything is allocated from them", "[io][shard]") {
  const fs::path d = fresh_dir("bounds");
  // "cases" of 10^12 (the hardening report's example): refused at the header, not after reading.
  json h;
  h["format"] = "ftmr-test-shard";
  h["shard"] = {{"index", 0}, {"count", 1}};
  h["cases"] = 1000000000000LL;
  write(d / "a_shard_0_of_1.jsonl", shard_jsonl(h, {}));
  CHECK_THAT(message_of(d / "a_shard_0_of_1.jsonl"), Catch::Contains("cases: expected 0 .. 10000000"));
  // A shard count above kMaxShardCount, in a file or on the command line.
  h["cases"] = 0;
  h["shard"] = {{"index", 0}, {"count", 999999999}};
  write(d / "b_shard_0_of_999999999.jsonl", shard_jsonl(h, {}));
  CHECK_THAT(message_of(d / "b_shard_0_of_999999999.jsonl"), Catch::Contains("shard: expected 0 <= index < count"));
  int k = 0, n = 0;
  CHECK_THROWS_WITH(parse_shard_arg("0/999999999", "--shard", &k, &n), Catch::Contains("at most 1000000 shards"));
  CHECK_NOTHROW(parse_shard_arg("999999/1000000", "--shard", &k, &n));
  CHECK((k == 999999 && n == 1000000));
  // A sweep total above kMaxSweepCases is refused by check_one_sweep before its case table.
  write(d / "c_shard_0_of_1.jsonl", shard_jsonl(json{{"format", "ftmr-test-shard"},
                                                     {"shard", {{"index", 0}, {"count", 1}}},
                                                     {"cases", 0}},
                                                {}));
  const ShardFile c = read_shard_file(d / "c_shard_0_of_1.jsonl");
  CHECK_THROWS_WITH(check_one_sweep({c}, 1000000000000L), Catch::Contains("total_cases: expected 0 .. 10000000"));
  CHECK_NOTHROW(check_one_sweep({c}, 0));
  fs::remove_all(d);
}

TEST_CASE("a sweep of many absent shards lists the first ones only", "[io][shard]") {
  // One shard 0/1000000 of a two-case sweep: case 1 is missing and 999 999 shards have no file;
  // the message names the first 20 and the count, without a list of a million entries.
  const fs::path d = fresh_dir("absent");
  json h{{"format", "ftmr-test-shard"}, {"shard", {{"index", 0}, {"count", 1000000}}}, {"cases", 1}};
  write(d / "x_shard_0_of_1000000.jsonl", shard_jsonl(h, {R"({"case":0})"}));
  const ShardFile s = read_shard_file(d / "x_shard_0_of_1000000.jsonl");
  try {
    check_one_sweep({s}, 2);
    FAIL("expected BadInput");
  } catch (const BadInput& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("missing 1: 1"));
    CHECK_THAT(m, Catch::Contains("shards without a file: 1, 2, 3"));
    CHECK_THAT(m, Catch::Contains("(999999 in all)"));
    CHECK(m.size() < 600);
  }
  CHECK(slurp(d / "x_shard_0_of_1000000.jsonl").find("\"digest\"") != std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("fuzz corpus and regressions: a shard file gives a shard or BadInput", "[io][shard][fuzz]") {
  // The seeds are shards written by verify-envelope, design-tilt-angle and simulate-scenario at
  // the current shard versions: each must read back whole (a stale seed after a format change
  // fails here and is regenerated); every input must end in a shard or BadInput.
  const auto seeds = ftmr::test::fuzz_inputs({"corpus/shard"});
  for (const ftmr::test::FuzzInput& in : seeds) {
    INFO(in.path);
    std::istringstream text(in.text);
    const ShardFile f = read_shard_stream(text, in.path);
    if (f.format == "ftmr-envelope-shard") CHECK_NOTHROW(envelope_shard_from(f));
    if (f.format == "ftmr-tilt-shard") CHECK_NOTHROW(merge_tilt_shards({f}));
  }
  CHECK(seeds.size() >= 3);
  for (const ftmr::test::FuzzInput& in : ftmr::test::fuzz_inputs({"corpus/shard", "regressions/shard"})) {
    INFO(in.path);
    std::istringstream text(in.text);
    try {
      const ShardFile f = read_shard_stream(text, "fuzz_shard_0_of_1.jsonl");
      try {
        (void)envelope_shard_from(f);
      } catch (const BadInput&) {
      }
    } catch (const BadInput&) {
    }
  }
}
