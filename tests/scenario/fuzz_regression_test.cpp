// Replays the scenario fuzzing corpus and every crash input ever found (tests/fuzz/corpus/scenario/,
// tests/fuzz/regressions/scenario/, filled by scripts/fuzz.sh) through the scenario-file parser:
// each input is either a spec that passes ScenarioSpec::IsValid or a ScenarioFileError (the
// contract fuzz_scenario checks). Runs in every ordinary and sanitizer test build.
#include <catch2/catch.hpp>

#include "ftmr/scenario/scenario_file.hpp"
#include "fuzz_inputs.hpp"

TEST_CASE("fuzz corpus and regressions: scenario parser gives a valid spec or a ScenarioFileError",
          "[scenario][file][fuzz]") {
  const auto inputs = ftmr::test::fuzz_inputs({"corpus/scenario", "regressions/scenario"});
  int parsed = 0;
  for (const ftmr::test::FuzzInput& in : inputs) {
    INFO(in.path);
    try {
      const ftmr::ScenarioSpec s = ftmr::parse_scenario(in.text, "fuzz/scenario.toml");
      std::string why;
      CHECK(s.IsValid(&why));
      ++parsed;
    } catch (const ftmr::ScenarioFileError&) {
      // rejected with a message: fine
    }
  }
  // The corpus is seeded with the four shipped scenario files (data/scenarios/*.toml), all valid.
  CHECK(inputs.size() >= 4);
  CHECK(parsed >= 4);
}
