// A table-driven corpus of hostile and careless inputs against the built CLIs, by class of the
// second hardening round (docs/hardening.md): shard integrity, bounded work, file modes, terminal
// output, empty results, silently altered input, outputs checked before the work, warnings. Each
// entry states what must happen (exit code and a substring of the message, or a property of the
// output); the test prints the counts per class (tried / handled) and fails on any entry that is
// not handled. The expected behaviour of each entry is the rule it names in docs/cli.md,
// docs/sharding.md or docs/limits.md, not a recorded output.
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "run_process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using ftmr::test::concat;
using ftmr::test::RunResult;
using ftmr::test::slurp;
using ftmr::test::words;

namespace {

const std::string kAf = std::string(FTMR_DATA_DIR) + "/airframes/";
fs::path scratch(const std::string& name) { return ftmr::test::scratch_dir("hostile", name); }

void write(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

RunResult run(const std::string& exe, const std::vector<std::string>& args) {
  return ftmr::test::run_process(exe, args);
}

/// FNV-1a 64 (an independent implementation of the shard digest of docs/sharding.md: offset basis
/// 0xcbf29ce484222325, prime 0x100000001b3), as lowercase hex.
std::string fnv(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char out[20];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

/// The shard text with the header's digest recomputed (a careful forger, or a buggy writer): what
/// the value checks behind the digest must still catch.
std::string redigest(json header, const std::vector<std::string>& cases) {
  header.erase("digest");
  std::string joined;
  for (const std::string& c : cases) joined += c + "\n";
  header["digest"] = {{"algorithm", "fnv1a64"}, {"header", fnv(header.dump())}, {"cases", fnv(joined)}};
  return header.dump() + "\n" + joined;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  size_t a = 0;
  while (a < text.size()) {
    const size_t b = text.find('\n', a);
    v.push_back(text.substr(a, b - a));
    a = b == std::string::npos ? text.size() : b + 1;
  }
  return v;
}

struct Entry {
  std::string klass, what;
  std::function<bool(std::string*)> handled;  ///< true if handled; else *why says what happened
};

/// Exit `code` and `needle` on stderr.
bool expect(const RunResult& r, int code, const std::string& needle, std::string* why) {
  if (r.code == code && r.err.find(needle) != std::string::npos) return true;
  *why = "exit " + std::to_string(r.code) + " (want " + std::to_string(code) + "), stderr: " + r.err.substr(0, 400);
  return false;
}

}  // namespace

TEST_CASE("hostile inputs: every entry of the corpus is handled, counted by class", "[apps][hardening]") {
  const std::string env = FTMR_VERIFY_ENVELOPE_EXE, merge = FTMR_MERGE_EXE, scen = FTMR_SIMULATE_SCENARIO_EXE;
  const std::string hover = FTMR_HOVER_AFTER_FAILURE_EXE, tilt = FTMR_DESIGN_TILT_ANGLE_EXE;
  const std::string html = FTMR_HTML_REPORT_EXE, report = FTMR_REPORT_EXE;
  const std::vector<std::string> grid =
      concat({{"--airframe", kAf + "quadrotor_paper.toml"},
              words("--failed-rotor 4 --phi0-range -10 10 --theta0-range -10 10 --step 10 --duration 2")});

  // Shared material: an envelope sweep in two shards, a scenario I sweep of 2 runs in two shards.
  const fs::path e0 = scratch("e0"), e1 = scratch("e1"), s0 = scratch("s0"), s1 = scratch("s1");
  REQUIRE(run(env, concat({grid, {"--shard", "0/2", "--out", e0.string()}})).code == 0);
  REQUIRE(run(env, concat({grid, {"--shard", "1/2", "--out", e1.string()}})).code == 0);
  const std::vector<std::string> mc = words("--scenario I --runs 2 --duration 1");
  REQUIRE(run(scen, concat({mc, {"--shard", "0/2", "--out", s0.string()}})).code == 0);
  REQUIRE(run(scen, concat({mc, {"--shard", "1/2", "--out", s1.string()}})).code == 0);
  const std::string env_text = slurp(e0 / "envelope_shard_0_of_2.jsonl");
  const std::string scen_text = slurp(s0 / "scenario_shard_0_of_2.jsonl");
  REQUIRE(!env_text.empty());
  REQUIRE(!scen_text.empty());
  // A shard edited by `edit` (on the parsed header and case lines), re-digested or not, into a
  // fresh folder; returns that folder.
  auto edited = [&](const std::string& name, const std::string& text, const std::string& file, bool digest,
                    const std::function<void(json&, std::vector<json>&)>& edit) {
    std::vector<std::string> ls = lines_of(text);
    json h = json::parse(ls.at(0));
    std::vector<json> cs;
    for (size_t i = 1; i < ls.size(); ++i) cs.push_back(json::parse(ls[i]));
    const json original = h;
    edit(h, cs);
    std::vector<std::string> out;
    for (const json& c : cs) out.push_back(c.dump());
    const fs::path d = scratch(name);
    if (digest) {
      write(d / file, redigest(h, out));
    } else {
      h["digest"] = original["digest"];  // the digest as written: it no longer matches
      std::string t = h.dump() + "\n";
      for (const std::string& c : out) t += c + "\n";
      write(d / file, t);
    }
    return d;
  };
  const std::string ef = "envelope_shard_0_of_2.jsonl", sf = "scenario_shard_0_of_2.jsonl";
  const fs::path bad_af = scratch("af");
  {
    std::string t = slurp(kAf + "quadrotor_paper.toml");
    t.replace(t.find("name = \"quadrotor_paper\""), 24, "name = \"q\\u001b]0;PWNED\\u0007\"");
    write(bad_af / "evil.toml", t);
    std::string w = slurp(kAf + "quadrotor_paper.toml");
    w.replace(w.find("moment_ratio = 6.6e-3"), 21, "moment_ratio = 1.5");
    fs::create_directories(bad_af / "warn");
    write(bad_af / "warn" / "odd.toml", w);
  }
  const fs::path out = scratch("out");

  std::vector<Entry> corpus = {
      // 1. shards
      {"shards", "one flipped cell of an envelope shard",
       [&](std::string* why) {
         const fs::path d = edited("flip", env_text, ef, false, [](json&, std::vector<json>& c) {
           c.at(0)["certificates"][0]["certified"] = !c.at(0)["certificates"][0]["certified"].get<bool>();
         });
         return expect(run(merge, {d.string(), e1.string()}), 2, "digest.cases", why);
       }},
      {"shards", "an edited envelope header (another duration)",
       [&](std::string* why) {
         const fs::path d = edited("head", env_text, ef, false, [](json& h, std::vector<json>&) {
           h["options"]["duration_s"] = 3.0;
         });
         return expect(run(merge, {d.string(), e1.string()}), 2, "digest.header", why);
       }},
      {"shards", "a negative saturation time, re-digested",
       [&](std::string* why) {
         const fs::path d = edited("negsat", env_text, ef, true, [](json&, std::vector<json>& c) {
           c.at(0)["runs"][0][0]["sat_time_s"] = -1.0;
         });
         return expect(run(merge, {d.string(), e1.string()}), 2, "sat_time_s: expected a number >= 0", why);
       }},
      {"shards", "a crash after the end of the run, re-digested",
       [&](std::string* why) {
         const fs::path d = edited("latecrash", env_text, ef, true, [](json&, std::vector<json>& c) {
           json& r = c.at(0)["runs"][0][0];
           r["crashed"] = true;
           r["crash_time_s"] = r["t_end_s"].get<double>() + 5;
         });
         return expect(run(merge, {d.string(), e1.string()}), 2, "crash_time_s: expected at most t_end_s", why);
       }},
      {"shards", "more recovered draws than draws, re-digested",
       [&](std::string* why) {
         const fs::path d = edited("draws", env_text, ef, true, [](json&, std::vector<json>& c) {
           c.at(0)["runs"][0][0]["draws_recovered"] = 7;
         });
         return expect(run(merge, {d.string(), e1.string()}), 2, "draws_recovered: expected an integer in 0 .. 1", why);
       }},
      {"shards", "an envelope header with a 1e-9 deg grid, re-digested",
       [&](std::string* why) {
         const fs::path d = edited("finegrid", env_text, ef, true, [](json& h, std::vector<json>&) {
           h["options"]["step_rad"] = 1e-11;
         });
         return expect(run(merge, {d.string(), e1.string()}), 2, "a grid of at most 10000000 cells", why);
       }},
      {"shards", "\"total_cases\": 1e12 in a scenario shard, re-digested",
       [&](std::string* why) {
         const fs::path d = edited("total", scen_text, sf, true, [](json& h, std::vector<json>&) {
           h["total_cases"] = 1000000000000LL;
         });
         return expect(run(merge, {d.string(), s1.string()}), 2, "total_cases: expected 0 .. 10000000", why);
       }},
      {"shards", "\"cases\": 1e12 in a header, re-digested",
       [&](std::string* why) {
         const fs::path d = edited("cases", scen_text, sf, true, [](json& h, std::vector<json>&) {
           h["cases"] = 1000000000000LL;
         });
         return expect(run(merge, {d.string(), s1.string()}), 2, "cases: expected 0 .. 10000000", why);
       }},
      {"shards", "a shard without a digest (older format)",
       [&](std::string* why) {
         std::vector<std::string> ls = lines_of(env_text);
         json h = json::parse(ls.at(0));
         h.erase("digest");
         std::string t = h.dump() + "\n";
         for (size_t i = 1; i < ls.size(); ++i) t += ls[i] + "\n";
         const fs::path d = scratch("nodigest");
         write(d / ef, t);
         return expect(run(merge, {d.string(), e1.string()}), 2, "re-run the shard", why);
       }},
      {"shards", "--shard 0/999999999 on the writer",
       [&](std::string* why) {
         return expect(run(env, concat({grid, {"--shard", "0/999999999", "--out", out.string()}})), 2,
                       "--shard: expected at most 1000000 shards", why);
       }},
      // 2. bounded work
      {"limits", "1001 obstacles in a scenario file",
       [&](std::string* why) {
         std::string f = slurp(std::string(FTMR_DATA_DIR) + "/scenarios/III.toml");
         const size_t at = f.find("obstacles_m = [") + 15;
         std::string many;
         for (int i = 0; i < 1001; ++i) many += "[" + std::to_string(100 + 3 * i) + ", 90.0, 1.0, 1.0], ";
         f.insert(at, many);
         const fs::path d = scratch("obst");
         // The file keeps its relative airframe path: put it beside the shipped scenarios' data.
         const std::string rel = "airframe = \"";
         const size_t a = f.find(rel);
         REQUIRE(a != std::string::npos);
         const size_t e = f.find('"', a + rel.size());
         f.replace(a, e - a + 1, rel + kAf + "quadrotor_paper.toml\"");
         write(d / "many.toml", f);
         return expect(run(scen, {"--scenario-file", (d / "many.toml").string()}), 2, "at most 1000 obstacles", why);
       }},
      // 3. file modes
      {"modes", "umask 077: the JSON written is 0600",
       [&](std::string* why) {
         const mode_t old = ::umask(077);
         const RunResult r = run(hover, {"--airframe", kAf + "quadrotor_paper.toml", "--out", (out / "m").string()});
         ::umask(old);
         struct stat st {};
         if (r.code != 0 || ::stat((out / "m" / "hover.json").c_str(), &st) != 0) {
           *why = "run failed: " + r.err;
           return false;
         }
         *why = "mode " + std::to_string(st.st_mode & 0777);
         return (st.st_mode & 0777) == 0600;
       }},
      // 4. terminal output
      {"terminal", "an airframe name with an OSC title sequence",
       [&](std::string* why) {
         const RunResult r = run(hover, {"--airframe", (bad_af / "evil.toml").string()});
         *why = "exit " + std::to_string(r.code);
         return r.code == 0 && r.out.find('\x1b') == std::string::npos && r.err.find('\x1b') == std::string::npos &&
                r.out.find('\x07') == std::string::npos && r.err.find('\x07') == std::string::npos;
       }},
      {"terminal", "a flag value with an escape sequence is shown escaped",
       [&](std::string* why) {
         const RunResult r = run(hover, {"--airframe", kAf + "quadrotor_paper.toml", "--max-rate", "1\x1b[2J"});
         if (!expect(r, 2, "\\u001b[2J", why)) return false;
         return r.err.find('\x1b') == std::string::npos;
       }},
      // 5. empty results
      {"empty", "scenario I --shard 5/6 of 2 runs says empty",
       [&](std::string* why) {
         const RunResult r = run(scen, concat({mc, {"--shard", "5/6", "--json"}}));
         if (r.code != 0) return expect(r, 0, "", why);
         const json j = json::parse(r.out);
         *why = "status " + j.value("status", std::string("?"));
         return j["status"] == "empty" && !j.contains("controllers");
       }},
      {"empty", "verify-envelope --shard 15/16 of 9 cells says empty",
       [&](std::string* why) {
         const RunResult r = run(env, concat({grid, {"--shard", "15/16", "--json"}}));
         if (r.code != 0) return expect(r, 0, "", why);
         const json j = json::parse(r.out);
         *why = "status " + j.value("status", std::string("?"));
         bool no_mean = true;
         for (const auto& [law, s] : j["summary"].items()) no_mean = no_mean && s["mean_max_attitude_error_deg"].is_null();
         return j["status"] == "empty" && no_mean;
       }},
      {"empty", "ftmr-html-report on an empty folder",
       [&](std::string* why) {
         const fs::path d = scratch("emptyhtml");
         const RunResult r = run(html, {"--in", d.string()});
         return expect(r, 2, "nothing to report", why) && !fs::exists(d / "report.html");
       }},
      // 6. silently altered input
      {"altered", "design-tilt-angle --failed 2,5",
       [&](std::string* why) {
         return expect(run(tilt, {"--airframe", kAf + "hexacopter_paper.toml", "--failed", "2,5"}), 2,
                       "--failed: expected 'all' or one rotor number", why);
       }},
      {"altered", "--window-end 100 on a 10 s scenario I",
       [&](std::string* why) {
         return expect(run(scen, {"--scenario", "I", "--runs", "1", "--window-end", "100"}), 2,
                       "--window-end: expected <= the run's duration 10 s", why);
       }},
      {"altered", "import-airframe --gravity nan (was: silently 9.81)",
       [&](std::string* why) {
         const std::string v = std::string(FTMR_DATA_DIR) + "/vehicles/x500/";
         return expect(run(FTMR_IMPORT_AIRFRAME_EXE, {"--px4", v + "4001_gz_x500", "--overlay", v + "px4_overlay.toml",
                                                      "--gravity", "nan", "--out", (out / "g.toml").string()}),
                       2, "--gravity: expected a finite number > 0 m/s^2, got nan", why) &&
                !fs::exists(out / "g.toml");
       }},
      {"altered", "import-airframe --mass nan (was: silently the overlay's mass)",
       [&](std::string* why) {
         const std::string v = std::string(FTMR_DATA_DIR) + "/vehicles/x500/";
         return expect(run(FTMR_IMPORT_AIRFRAME_EXE, {"--px4", v + "4001_gz_x500", "--overlay", v + "px4_overlay.toml",
                                                      "--mass", "nan", "--out", (out / "m.toml").string()}),
                       2, "--mass", why) &&
                !fs::exists(out / "m.toml");
       }},
      // 7. outputs checked before the work
      {"late", "--timings in a place no file can be created",
       [&](std::string* why) {
         const RunResult r = run(env, concat({grid, {"--timings", "/proc/ftmr_timings.json"}}));
         if (!expect(r, 1, "--timings: /proc/ftmr_timings.json: cannot create a file", why)) return false;
         *why = "the sweep ran first";
         return r.err.find("cases in") == std::string::npos;
       }},
      {"late", "a non-UTF-8 airframe path",
       [&](std::string* why) {
         return expect(run(hover, {"--airframe", "/tmp/q\xff.toml"}), 2, "expected UTF-8 text", why);
       }},
      // 8. warnings
      {"warnings", "ftmr-report warns about an implausible airframe as the other CLIs do",
       [&](std::string* why) {
         const RunResult r = run(report, {"--airframes", (bad_af / "warn").string()});
         if (!expect(r, 0, "moment_ratio: 1.5 m is unusually large", why)) return false;
         const RunResult h = run(hover, {"--airframe", (bad_af / "warn" / "odd.toml").string()});
         return expect(h, 0, "moment_ratio: 1.5 m is unusually large", why);
       }},
  };

  std::map<std::string, std::pair<int, int>> counts;  // class -> (tried, handled)
  for (const Entry& e : corpus) {
    std::string why;
    const bool ok = e.handled(&why);
    ++counts[e.klass].first;
    counts[e.klass].second += ok;
    INFO(e.klass << ": " << e.what << ": " << why);
    CHECK(ok);
  }
  std::string table = "hostile-input corpus (class: tried / handled):";
  for (const auto& [k, v] : counts) table += " " + k + " " + std::to_string(v.first) + "/" + std::to_string(v.second);
  WARN(table);
}
