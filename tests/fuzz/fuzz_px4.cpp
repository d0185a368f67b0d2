// libFuzzer target: the PX4 parameter parser and the FRD -> FLU conversion (import/px4_params.hpp,
// import/convert.hpp). Any input must give rotors with unit axes (and an airframe that passes
// IsValid, or an ImportError from the gate), or an ImportError; anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "ftmr/core/airframe.hpp"
#include "ftmr/import/convert.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const ftmr::import::Px4Geometry g = ftmr::import::parse_px4_params(text, "fuzz.params");
    if (g.rotors.empty()) std::abort();
    for (const auto& r : ftmr::import::rotors_from_px4(g))
      if (!(std::abs(r.axis_B.norm() - 1.0) < 1e-12) || !(r.relative_thrust > 0 && r.relative_thrust <= 1)) std::abort();
    ftmr::import::VehicleOverlay o;
    o.mass = 1.0;
    o.inertia = ftmr::Mat3::Identity() * 0.01;
    o.max_thrust_per_rotor = 10.0;
    const ftmr::Airframe a = ftmr::import::airframe_from_px4(g, o, {"fuzz", "fuzz", ""});
    std::string why;
    if (!ftmr::IsValid(a, &why)) std::abort();
  } catch (const ftmr::import::ImportError&) {
  }
  return 0;
}
