#pragma once
// Number formatting for error and status messages ("expected ..., got <value>").
#include <sstream>
#include <string>

namespace ftmr {

/// `v` with 17 significant digits (round-trips a double exactly).
inline std::string format_number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace ftmr
