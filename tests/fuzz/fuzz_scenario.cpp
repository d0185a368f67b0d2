// libFuzzer target: the scenario-file loader (scenario/scenario_file.hpp). Any input must give a
// ScenarioSpec that passes ScenarioSpec::IsValid, or a ScenarioFileError; anything else (another
// exception, a crash, a sanitizer report) is a bug. The airframe path a file names is stored,
// never opened, by parse_scenario.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "ftmr/scenario/scenario_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ftmr::ScenarioSpec s = ftmr::parse_scenario(text, "fuzz/scenario.toml");
    std::string why;
    if (!s.IsValid(&why)) std::abort();  // the loader promised a valid spec
  } catch (const ftmr::ScenarioFileError&) {
  }
  return 0;
}
