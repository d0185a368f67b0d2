#include "ftmr/sim/rotor_drag.hpp"

#include <Eigen/Geometry>

namespace ftmr {

RotorDragModel make_rotor_drag_model(const Airframe& airframe) {
  RotorDragModel m;
  m.num_rotors = airframe.num_rotors();
  for (int i = 0; i < m.num_rotors; ++i) {
    const Rotor& r = airframe.rotors[static_cast<std::size_t>(i)];
    const auto k = static_cast<std::size_t>(i);
    m.position_B[k] = r.position_B;
    m.perpendicular[k] = Mat3::Identity() - r.axis_B * r.axis_B.transpose();
    m.drag_coefficient[k] = r.drag_coefficient;
    m.rolling_coefficient[k] = r.rolling_moment_coefficient;
    m.inverse_motor_constant[k] = r.has_drag() ? 1.0 / r.motor_constant : 0.0;
    m.thrust_coefficient[k] = r.thrust_coefficient;
    m.any = m.any || r.has_drag();
  }
  return m;
}

RotorSpeeds rotor_speeds_from_commands(const RotorDragModel& m, const RotorVec& applied) noexcept {
  RotorSpeeds omega{};
  const int n = static_cast<int>(applied.size()) < m.num_rotors ? static_cast<int>(applied.size()) : m.num_rotors;
  for (int i = 0; i < n; ++i)
    omega[static_cast<std::size_t>(i)] = rotor_speed(m, i, m.thrust_coefficient[static_cast<std::size_t>(i)] * applied(i));
  return omega;
}

Vec6 rotor_drag_wrench(const RotorDragModel& m, const RotorSpeeds& omega, const Vec3& v_B, const Vec3& w_B) noexcept {
  Vec6 out = Vec6::Zero();
  if (!m.any) return out;
  for (int i = 0; i < m.num_rotors; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (omega[k] == 0.0) continue;
    const Vec3 v_perp = m.perpendicular[k] * (v_B + w_B.cross(m.position_B[k]));
    const Vec3 D = (-m.drag_coefficient[k] * omega[k]) * v_perp;
    out.head<3>() += m.position_B[k].cross(D) - (m.rolling_coefficient[k] * omega[k]) * v_perp;
    out.tail<3>() += D;
  }
  return out;
}

}  // namespace ftmr
