#pragma once
// Internal helpers of the spinning / still hover searches (hover_after_failure.cpp and
// drag_hover.cpp; not installed): the seed scan's tilt directions, the choice of diverse seeds, and
// the text naming the rotor that sets a margin.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "ftmr/core/constants.hpp"
#include "ftmr/equilibrium/hover_after_failure.hpp"
#include "ftmr/equilibrium/hover_model.hpp"

namespace ftmr::equilibrium::detail {

/// 6 significant digits.
inline std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// Directions of the seed scan: tilt 0 plus scan_tilts rings of scan_azimuths azimuths up to
/// scan_max_tilt (odd rings offset by half an azimuth step).
inline std::vector<Vec3> scan_directions(const HoverAfterFailureOptions& o) {
  std::vector<Vec3> dirs{Vec3::UnitZ()};
  for (int i = 1; i <= o.scan_tilts; ++i) {
    const double t = o.scan_max_tilt * i / o.scan_tilts;
    for (int j = 0; j < o.scan_azimuths; ++j) {
      const double az = kTwoPi * (j + 0.5 * (i % 2)) / o.scan_azimuths;
      dirs.emplace_back(std::sin(t) * std::cos(az), std::sin(t) * std::sin(az), std::cos(t));
    }
  }
  return dirs;
}

/// Up to `k` seeds of decreasing score that differ from each other (direction angle plus scaled
/// rate difference > 0.2). Seed: any type with members n (Vec3), Omega and score.
template <class Seed>
std::vector<Seed> pick_diverse(std::vector<Seed> all, int k, double rate_scale) {
  std::sort(all.begin(), all.end(), [](const Seed& a, const Seed& b) { return a.score > b.score; });
  std::vector<Seed> out;
  for (const Seed& s : all) {
    bool far = true;
    for (const Seed& t : out) {
      const double ang = std::acos(std::clamp(s.n.dot(t.n), -1.0, 1.0));
      if (ang + 0.5 * std::abs(s.Omega - t.Omega) / rate_scale < 0.2) far = false;
    }
    if (far) out.push_back(s);
    if (static_cast<int>(out.size()) >= k) break;
  }
  return out;
}

/// "rotor 4 at 9.1 N (limits [0, 9] N)" for the rotor that sets the margin of F.
inline std::string binding_rotor(const HoverModel& m, const Eigen::VectorXd& F) {
  int best = 0;
  double v = 1e300;
  for (int i = 0; i < m.m(); ++i) {
    const double g = std::min(F[i] - m.F_lo[i], m.F_hi[i] - F[i]);
    if (g < v) {
      v = g;
      best = i;
    }
  }
  return "rotor " + std::to_string(m.healthy[static_cast<size_t>(best)] + 1) + " at " + num(F[best]) +
         " N (limits [" + num(m.F_lo[best]) + ", " + num(m.F_hi[best]) + "] N)";
}

}  // namespace ftmr::equilibrium::detail
