#include "test_fixtures.hpp"

#include <cmath>

namespace ftmr::test {
namespace {

Airframe base(double g) {
  Airframe a;
  a.name = "table1";
  a.source = "Nam et al., Table 1";
  a.body.mass = 1.282;
  a.body.inertia = Vec3(4.856e-3, 4.856e-3, 8.801e-3).asDiagonal();
  a.body.gravity = g;
  a.body.drag_translational = 0.5;
  a.body.drag_yaw = 0.02;
  return a;
}

Rotor rotor(double x, double y, Spin s, double fmax) {
  Rotor r;
  r.position_B = Vec3(x, y, 0);
  r.axis_B = Vec3::UnitZ();
  r.spin = s;
  r.thrust_coefficient = 1.0;
  r.moment_ratio = 6.6e-3;
  r.command_min = 0;
  r.command_max = fmax;
  return r;
}

}  // namespace

Airframe paper_quadrotor(double g) {
  Airframe a = base(g);
  const double l = 0.1, F = a.body.mass * g;
  a.rotors = {rotor(l, 0, Spin::kCW, F), rotor(0, l, Spin::kCCW, F), rotor(-l, 0, Spin::kCW, F),
              rotor(0, -l, Spin::kCCW, F)};
  return a;
}

Airframe x_quadrotor(double g) {
  Airframe a = base(g);
  const double c = 0.1 / std::sqrt(2.0), F = a.body.mass * g;
  a.rotors = {rotor(c, c, Spin::kCW, F), rotor(-c, c, Spin::kCCW, F), rotor(-c, -c, Spin::kCW, F),
              rotor(c, -c, Spin::kCCW, F)};
  return a;
}

QuadFaultModel table1_model(double g) {
  QuadFaultModel q;
  q.m = 1.282;
  q.g = g;
  q.l = 0.1;
  q.b = 6.6e-3;
  q.Ix = q.Iy = 4.856e-3;
  q.Iz = 8.801e-3;
  q.kt = 0.5;
  q.kr = 0.02;
  q.Fmax = q.m * g;
  return q;
}

}  // namespace ftmr::test
