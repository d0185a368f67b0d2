// libFuzzer target: the SDF / URDF reader (import/sdf_model.hpp) on one file's text. Includes are
// not followed (max_include_depth 0: no file is read). Any input must give a model with rotors in
// motor-number order (and an airframe that passes IsValid, or an ImportError from the gate), or an
// ImportError; anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "ftmr/core/airframe.hpp"
#include "ftmr/import/convert.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ftmr::import::SdfOptions o;
  o.max_include_depth = 0;
  try {
    const ftmr::import::SdfModel m = ftmr::import::parse_sdf_model(text, "fuzz.sdf", o);
    if (m.rotors.empty()) std::abort();
    for (size_t k = 0; k < m.rotors.size(); ++k)
      if (m.rotors[k].motor_number != static_cast<int>(k) || !(std::abs(m.rotors[k].axis_B.norm() - 1.0) < 1e-9))
        std::abort();
    const ftmr::Airframe a = ftmr::import::airframe_from_sdf(m, {"fuzz", "fuzz", ""});
    std::string why;
    if (!ftmr::IsValid(a, &why)) std::abort();
  } catch (const ftmr::import::ImportError&) {
  }
  return 0;
}
