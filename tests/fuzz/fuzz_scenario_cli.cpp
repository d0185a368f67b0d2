// libFuzzer target: the command line of simulate-scenario (io/scenario_cli.hpp), from the flags
// CLI11 parses to the validated ScenarioSpec within the work limits. The input is the argument
// vector, one argument per line (at most 64). Any input must give a spec or a CLI11 parse error,
// a BadInput or a std::invalid_argument (exit 2 in the app); another exception, a crash or a
// sanitizer report is a bug. The airframe is not loaded (the airframe loader has fuzz_airframe).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ftmr/io/scenario_cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> args;
  for (size_t b = 0; b <= text.size() && args.size() < 64;) {
    const size_t e = std::min(text.find('\n', b), text.size());
    args.emplace_back(text.substr(b, e - b));
    b = e + 1;
  }
  if (!args.empty() && args.back().empty()) args.pop_back();
  CLI::App app{"fuzz"};
  ftmr::io::ScenarioCli c;
  ftmr::io::add_scenario_flags(app, c, FTMR_DATA_DIR);
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
    app.parse(reversed);
  } catch (const CLI::Error&) {
    return 0;  // parse error or --help: exit 2 / 0 in the app
  }
  try {
    const ftmr::io::ResolvedScenario r = ftmr::io::resolve_scenario_cli(c, FTMR_DATA_DIR);
    std::string why;
    if (!r.spec.IsValid(&why)) std::abort();  // resolve promised a valid spec
  } catch (const std::invalid_argument&) {  // BadInput is one
  }
  return 0;
}
