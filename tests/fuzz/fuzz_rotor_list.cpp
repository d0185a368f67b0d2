// libFuzzer target: the 1-based rotor list of the CLIs (io/cli.hpp rotors_from_cli). Any input
// gives sorted unique indices in [0, 6) or a BadInput; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "ftmr/io/cli.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto v = ftmr::io::rotors_from_cli(text, 6, "--failed");
    for (size_t k = 0; k < v.size(); ++k)
      if (v[k] < 0 || v[k] >= 6 || (k > 0 && v[k] <= v[k - 1])) std::abort();
  } catch (const ftmr::io::BadInput&) {
  }
  return 0;
}
