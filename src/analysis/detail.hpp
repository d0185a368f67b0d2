#pragma once
// Internal helpers of ftmr_analysis (not installed).
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ftmr/core/airframe.hpp"

namespace ftmr::analysis::detail {

/// Throws std::invalid_argument "<where>: failed_rotor: expected 0 <= index < n, got j".
inline int checked_rotor(std::optional<int> failed_rotor, int n, const char* where) {
  if (!failed_rotor) return -1;
  if (*failed_rotor < 0 || *failed_rotor >= n) {
    std::ostringstream s;
    s << where << ": failed_rotor: expected 0 <= index < " << n << " (0-based), got " << *failed_rotor;
    throw std::invalid_argument(s.str());
  }
  return *failed_rotor;
}

inline void check_airframe(const Airframe& a, const char* where) {
  std::string why;
  if (!IsValid(a, &why)) throw std::invalid_argument(std::string(where) + ": airframe: " + why);
}

inline std::string bad(const std::string& key, const char* cond, double got) {
  std::ostringstream s;
  s << key << ": expected " << cond << ", got " << got;
  return s.str();
}

}  // namespace ftmr::analysis::detail
