// Placeholder until the TOML loader lands (issue 2, in progress this session).
#include "ftmr/core/airframe_io.hpp"

#include <toml++/toml.h>

namespace ftmr {
Airframe parse_airframe(std::string_view, std::string_view source_name) {
  throw AirframeError(std::string(source_name) + ": loader not implemented yet");
}
Airframe load_airframe(const std::string& path) { return parse_airframe({}, path); }
}  // namespace ftmr
