// Replays the fuzzing corpus and every crash input ever found (tests/fuzz/regressions/airframe/,
// filled by scripts/fuzz.sh) through the airframe parser: each input is either a valid airframe
// or an AirframeError. Runs in every ordinary and sanitizer test build.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ftmr/core/airframe_io.hpp"

namespace fs = std::filesystem;

TEST_CASE("fuzz corpus and regressions: airframe parser gives an airframe or an AirframeError", "[airframe_io][fuzz]") {
  int inputs = 0;
  for (const char* sub : {"corpus/airframe", "regressions/airframe"}) {
    const fs::path dir = fs::path(FTMR_TEST_DIR) / ".." / "fuzz" / sub;
    REQUIRE(fs::is_directory(dir));
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file() || e.path().filename() == ".gitkeep") continue;
      std::ifstream f(e.path(), std::ios::binary);
      std::ostringstream s;
      s << f.rdbuf();
      INFO(e.path().string());
      try {
        const ftmr::Airframe a = ftmr::parse_airframe(s.str(), e.path().string());
        std::string why;
        CHECK(ftmr::IsValid(a, &why));
      } catch (const ftmr::AirframeError&) {
        // rejected with a message: fine
      }
      ++inputs;
    }
  }
  CHECK(inputs >= 30);  // 8 presets + 25 malformed files seed the corpus
}
