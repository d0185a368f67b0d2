// libFuzzer target: the TOML airframe loader (core/airframe_io.hpp). Any input must give an
// Airframe that passes IsValid, or an AirframeError; anything else (another exception, a crash,
// a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "ftmr/core/airframe_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ftmr::Airframe a = ftmr::parse_airframe(text, "fuzz.toml");
    std::string why;
    if (!ftmr::IsValid(a, &why)) std::abort();  // the loader promised a valid airframe
  } catch (const ftmr::AirframeError&) {
  }
  return 0;
}
