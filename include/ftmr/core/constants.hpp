#pragma once
// Mathematical constants and the degree/radian conversion used at the CLI boundary
// (the library works in radians; conventions.hpp).

namespace ftmr {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kHalfPi = kPi / 2;
inline constexpr double kTwoPi = 2 * kPi;

/// rad per degree: angle_rad = angle_deg * kRadPerDeg.
inline constexpr double kRadPerDeg = kPi / 180.0;

inline constexpr double deg_to_rad(double deg) { return deg * kRadPerDeg; }
inline constexpr double rad_to_deg(double rad) { return rad / kRadPerDeg; }

}  // namespace ftmr
