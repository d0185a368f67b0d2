#include "ftmr/core/effectiveness.hpp"

#include <Eigen/Geometry>  // Vec3::cross (declared in Core, defined in Geometry)
#include <cmath>
#include <stdexcept>

namespace ftmr {

WrenchMap effectiveness(const Airframe& a) {
  const int n = a.num_rotors();
  WrenchMap W(6, n);
  for (int i = 0; i < n; ++i) {
    const Rotor& r = a.rotors[static_cast<size_t>(i)];
    const Vec3 f = r.thrust_coefficient * r.axis_B;
    W.col(i).head<3>() = r.position_B.cross(f) + spin_sign(r.spin) * r.moment_ratio * f;
    W.col(i).tail<3>() = f;
  }
  return W;
}

WrenchMap effectiveness(const Airframe& a, RotorMask failed, FailedColumns mode) {
  const WrenchMap full = effectiveness(a);
  const int n = a.num_rotors();
  if (mode == FailedColumns::kZeroed) {
    WrenchMap W = full;
    for (int i = 0; i < n; ++i)
      if (failed & rotor_bit(i)) W.col(i).setZero();
    return W;
  }
  int healthy = 0;
  for (int i = 0; i < n; ++i)
    if (!(failed & rotor_bit(i))) ++healthy;
  WrenchMap W(6, healthy);
  for (int i = 0, k = 0; i < n; ++i)
    if (!(failed & rotor_bit(i))) W.col(k++) = full.col(i);
  return W;
}

Vec3 arm_direction(const Rotor& r) {
  Vec3 d(r.position_B.x(), r.position_B.y(), 0.0);
  const double len = d.norm();
  if (!(len > 1e-12)) throw std::invalid_argument("arm_direction: rotor lies on the body z axis (no arm direction)");
  return d / len;
}

Airframe with_uniform_tilt(const Airframe& a, double theta) {
  Airframe out = a;
  const double c = std::cos(theta), s = std::sin(theta);
  for (Rotor& r : out.rotors) r.axis_B = (-c * arm_direction(r) + s * Vec3::UnitZ()).normalized();
  return out;
}

}  // namespace ftmr
