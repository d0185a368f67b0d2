#pragma once
// Number formatting for error and status messages ("expected ..., got <value>").
#include <cstdio>
#include <cstdlib>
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

/// `v` with the fewest significant digits that read back as `v` ("1e-06", not "9.9999999999999995e-07").
inline std::string format_shortest(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace ftmr
