// The command line of simulate-scenario (io/scenario_cli.hpp): flags -> validated ScenarioSpec,
// bad values -> BadInput naming the flag; and the replay of the fuzz_scenario_cli corpus and of
// every crash input it ever found (tests/fuzz/{corpus,regressions}/scenario_cli/, one argument per
// line) through the same contract the fuzz target checks.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "ftmr/io/scenario_cli.hpp"
#include "fuzz_inputs.hpp"

namespace {

/// Parses `args` (in order) with the flags of simulate-scenario, then resolves them.
ftmr::io::ResolvedScenario resolve(const std::vector<std::string>& args) {
  CLI::App app{"test"};
  ftmr::io::ScenarioCli c;
  ftmr::io::add_scenario_flags(app, c, FTMR_DATA_DIR);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
  app.parse(reversed);
  return ftmr::io::resolve_scenario_cli(c, FTMR_DATA_DIR);
}

std::string bad_input_message(const std::vector<std::string>& args) {
  try {
    (void)resolve(args);
  } catch (const ftmr::io::BadInput& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("scenario CLI: flags override the shipped file in SI units", "[io][cli][scenario]") {
  // data/scenarios/II.toml flies 80 s after the failure at 1 ms; the flags give 20 s, 5 ms, PD.
  const auto r = resolve({"--scenario", "II", "--duration", "20", "--dt", "0.005", "--controller", "PD"});
  CHECK(r.spec.name == "II");
  CHECK(r.file == std::string(FTMR_DATA_DIR) + "/scenarios/II.toml");
  CHECK(r.spec.loop.duration == 20.0);
  CHECK(r.spec.loop.dt == 0.005);
  REQUIRE(r.spec.controllers.size() == 1);
  CHECK(r.spec.controllers[0] == ftmr::VirtualControl::kPD);
  // --phi-pe is typed in degrees: 30 deg = 0.5235987755982988 rad (pi / 6).
  CHECK(resolve({"--scenario", "II", "--phi-pe", "30"}).spec.planner.phi_pe == Approx(0.5235987755982988).epsilon(1e-15));
}

TEST_CASE("scenario CLI: bad values name the flag and the condition", "[io][cli][scenario]") {
  CHECK_THAT(bad_input_message({"--scenario", "IV"}), Catch::Contains("--scenario: expected I, I-2, II, II-rest, III"));
  CHECK_THAT(bad_input_message({"--threads", "0"}), Catch::Contains("--threads: expected 1..256, got 0"));
  CHECK_THAT(bad_input_message({"--record-every", "0"}), Catch::Contains("--record-every: expected >= 1"));
  CHECK_THAT(bad_input_message({"--scenario", "II", "--grid-step", "1"}), Catch::Contains("--grid-step"));
  // scenario/work.hpp: 80 s at 1e-9 s = 8e10 steps per run > 1e8.
  CHECK_THAT(bad_input_message({"--scenario", "II", "--dt", "1e-9"}), Catch::Contains("the limit is 1e+08 steps per run"));
  CHECK_THAT(bad_input_message({"--scenario-file", "/nonexistent/x.toml"}), Catch::Contains("--scenario-file: "));
}

TEST_CASE("fuzz corpus and regressions: the scenario command line gives a spec or a clean refusal",
          "[io][cli][scenario][fuzz]") {
  const auto inputs = ftmr::test::fuzz_inputs({"corpus/scenario_cli", "regressions/scenario_cli"});
  int resolved = 0;
  for (const ftmr::test::FuzzInput& in : inputs) {
    INFO(in.path);
    std::vector<std::string> args;  // one argument per line, as fuzz_scenario_cli splits them
    for (size_t b = 0; b <= in.text.size() && args.size() < 64;) {
      const size_t e = std::min(in.text.find('\n', b), in.text.size());
      args.push_back(in.text.substr(b, e - b));
      b = e + 1;
    }
    if (!args.empty() && args.back().empty()) args.pop_back();
    try {
      const auto r = resolve(args);
      std::string why;
      CHECK(r.spec.IsValid(&why));
      ++resolved;
    } catch (const CLI::Error&) {
    } catch (const std::invalid_argument&) {  // BadInput is one
    }
  }
  // The corpus holds 10 command lines of docs/cli.md's kind, every one valid.
  CHECK(inputs.size() >= 10);
  CHECK(resolved >= 10);
}
