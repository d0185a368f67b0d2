// Replays the fuzzing corpus and every crash input ever found (tests/fuzz/regressions/airframe/,
// filled by scripts/fuzz.sh) through the airframe parser: each input is either a valid airframe
// or an AirframeError. Runs in every ordinary and sanitizer test build.
#include <catch2/catch.hpp>

#include "ftmr/core/airframe_io.hpp"
#include "fuzz_inputs.hpp"

TEST_CASE("fuzz corpus and regressions: airframe parser gives an airframe or an AirframeError", "[airframe_io][fuzz]") {
  const auto inputs = ftmr::test::fuzz_inputs({"corpus/airframe", "regressions/airframe"});
  for (const ftmr::test::FuzzInput& in : inputs) {
    INFO(in.path);
    try {
      const ftmr::Airframe a = ftmr::parse_airframe(in.text, in.path);
      std::string why;
      CHECK(ftmr::IsValid(a, &why));
    } catch (const ftmr::AirframeError&) {
      // rejected with a message: fine
    }
  }
  CHECK(inputs.size() >= 30);  // 8 presets + 25 malformed files seed the corpus
}
