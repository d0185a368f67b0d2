#pragma once
// Airframes built in code for the sim tests (independent of the TOML loader).
#include <cmath>

#include "ftmr/core/airframe.hpp"

namespace ftmr::test {

/// Nam et al. Table 1 quadrotor, "+" layout: R1 (+l,0) cw, R2 (0,+l) ccw, R3 (-l,0) cw,
/// R4 (0,-l) ccw; commands are thrusts in N (thrust_coefficient 1), limits [0, m g].
inline Airframe paper_quadrotor() {
  Airframe a;
  a.name = "quadrotor_paper (test factory)";
  a.source = "Nam et al., Table 1";
  a.body.mass = 1.282;
  a.body.inertia = Vec3(4.856e-3, 4.856e-3, 8.801e-3).asDiagonal();
  a.body.gravity = 9.81;
  a.body.drag_translational = 0.5;
  a.body.drag_yaw = 0.02;
  const double l = 0.1, b = 6.6e-3, Fmax = a.body.mass * a.body.gravity;
  const Vec3 pos[4] = {Vec3(l, 0, 0), Vec3(0, l, 0), Vec3(-l, 0, 0), Vec3(0, -l, 0)};
  const Spin spin[4] = {Spin::kCW, Spin::kCCW, Spin::kCW, Spin::kCCW};
  for (int i = 0; i < 4; ++i) {
    Rotor r;
    r.position_B = pos[i];
    r.spin = spin[i];
    r.thrust_coefficient = 1.0;
    r.moment_ratio = b;
    r.command_min = 0.0;
    r.command_max = Fmax;
    a.rotors.push_back(r);
  }
  return a;
}

/// Hexacopter in the style of Giribet et al. Table I (m 1.4 kg, arm 0.275 m,
/// I = diag(0.06, 0.06, 0.12), k_f = 0.0667 N/%, torque/thrust 0.519 m, commands in % [0, 100]),
/// vertical rotors at angles 60 i deg, alternating spins, no drag.
inline Airframe paper_hexacopter() {
  Airframe a;
  a.name = "hexacopter (test factory)";
  a.body.mass = 1.4;
  a.body.inertia = Vec3(0.06, 0.06, 0.12).asDiagonal();
  a.body.gravity = 9.81;
  const double arm = 0.275;
  for (int i = 0; i < 6; ++i) {
    const double ang = M_PI / 3.0 * i;
    Rotor r;
    r.position_B = Vec3(arm * std::cos(ang), arm * std::sin(ang), 0.0);
    r.spin = (i % 2 == 0) ? Spin::kCW : Spin::kCCW;
    r.thrust_coefficient = 0.0667;
    r.moment_ratio = 0.519;
    r.command_min = 0.0;
    r.command_max = 100.0;
    a.rotors.push_back(r);
  }
  return a;
}

}  // namespace ftmr::test
