#include "ftmr/planner/quad_fault_model.hpp"

#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/planner/periodic_equilibrium.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace ftmr {
namespace {

QuadFaultModelResult fail(QuadFaultModelStatus s, const std::string& msg) {
  QuadFaultModelResult r;
  r.status = s;
  r.message = msg;
  return r;
}

}  // namespace

QuadFaultModelResult quad_fault_model(const Airframe& a, int failed_rotor) {
  using S = QuadFaultModelStatus;
  std::string why;
  if (!IsValid(a, &why)) return fail(S::kNotSymmetricQuadrotor, "invalid airframe: " + why);
  if (a.num_rotors() != 4) {
    return fail(S::kNotSymmetricQuadrotor,
                "rotors: expected 4 rotors, got " + std::to_string(a.num_rotors()));
  }
  if (failed_rotor < 0 || failed_rotor >= 4) {
    return fail(S::kNoSuchRotor,
                "failed_rotor: expected 0 <= index < 4, got " + std::to_string(failed_rotor));
  }
  const auto& R = a.rotors;
  const Rotor& r0 = R[0];
  // Identical rotors, vertical axes, coplanar hubs, zero minimum thrust.
  double z_mean = 0, arm = 0;
  for (const Rotor& r : R) {
    z_mean += 0.25 * r.position_B.z();
    arm += 0.25 * std::hypot(r.position_B.x(), r.position_B.y());
  }
  if (!(arm > 0)) return fail(S::kNotSymmetricQuadrotor, "rotors: zero arm length");
  const double tol = 1e-6;
  for (int i = 0; i < 4; ++i) {
    const Rotor& r = R[static_cast<size_t>(i)];
    const std::string at = "rotors[" + std::to_string(i) + "].";
    if ((r.axis_B - Vec3::UnitZ()).norm() > tol)
      return fail(S::kNotSymmetricQuadrotor, at + "axis: expected vertical (0,0,1)");
    if (std::abs(r.position_B.z() - z_mean) > tol * arm)
      return fail(S::kNotSymmetricQuadrotor, at + "position: rotor hubs must be coplanar");
    if (std::abs(std::hypot(r.position_B.x(), r.position_B.y()) - arm) > tol * arm)
      return fail(S::kNotSymmetricQuadrotor, at + "position: arm lengths must be equal");
    if (std::abs(r.thrust_coefficient - r0.thrust_coefficient) > tol * r0.thrust_coefficient ||
        std::abs(r.command_max - r0.command_max) > tol * std::abs(r0.command_max) ||
        std::abs(r.moment_ratio - r0.moment_ratio) > tol * r0.moment_ratio)
      return fail(S::kNotSymmetricQuadrotor,
                  at + "thrust_coefficient/command_max/moment_ratio: must equal rotors[0]'s");
    if (std::abs(r.command_min) > tol * std::abs(r.command_max))
      return fail(S::kNotSymmetricQuadrotor, at + "command_min: expected 0 (zero minimum thrust)");
    if (!(r.command_max > 0)) return fail(S::kNotSymmetricQuadrotor, at + "command_max: expected > 0");
  }

  // Paper frame: R4 (failed) on -y_P, so y_P = -d_failed, x_P = y_P x z.
  const Vec3 d4 = arm_direction(R[static_cast<size_t>(failed_rotor)]);
  const Vec3 yP = -d4;
  const Vec3 xP = yP.cross(Vec3::UnitZ());
  const double yaw_offset = std::atan2(xP.y(), xP.x());
  // Expected paper-frame positions of R1..R4 (z ignored).
  const Vec3 want[4] = {arm * xP, arm * yP, -arm * xP, -arm * yP};
  std::array<int, 4> idx{{-1, -1, -1, -1}};
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 4; ++i) {
      Vec3 p = R[static_cast<size_t>(i)].position_B;
      p.z() = 0;
      if ((p - want[k]).norm() <= 1e-6 * arm) idx[static_cast<size_t>(k)] = i;
    }
    if (idx[static_cast<size_t>(k)] < 0)
      return fail(S::kNotSymmetricQuadrotor,
                  "rotors: positions are not at 90 deg spacing around the centre of mass (paper rotor R" +
                      std::to_string(k + 1) + " missing)");
  }
  const Rotor& R1 = R[static_cast<size_t>(idx[0])];
  const Rotor& R2 = R[static_cast<size_t>(idx[1])];
  const Rotor& R3 = R[static_cast<size_t>(idx[2])];
  const Rotor& R4 = R[static_cast<size_t>(idx[3])];
  if (R1.spin != R3.spin || R2.spin != R4.spin || R1.spin == R2.spin)
    return fail(S::kNotSymmetricQuadrotor, "rotors: spins must alternate (opposite rotors spin alike)");

  // Inertia in P: I_P = R_PB I_B R_BP with R_BP = Rz(yaw_offset). Must be diagonal.
  const Mat3 Rbp = Eigen::AngleAxisd(yaw_offset, Vec3::UnitZ()).toRotationMatrix();
  const Mat3 Ip = Rbp.transpose() * a.body.inertia * Rbp;
  const double off = std::max({std::abs(Ip(0, 1)), std::abs(Ip(0, 2)), std::abs(Ip(1, 2))});
  if (off > 1e-9 * Ip.trace()) {
    std::ostringstream s;
    s << "body.inertia: expected diagonal in the paper frame (yaw offset " << yaw_offset
      << " rad), largest product of inertia " << off << " kg m^2";
    return fail(S::kNotSymmetricQuadrotor, s.str());
  }

  QuadFaultModelResult out;
  QuadFaultModel& m = out.model;
  m.m = a.body.mass;
  m.g = a.body.gravity;
  m.l = arm;
  // Eq. (4): u_r = b (F1 - F2 + F3 - F4) with R1, R3 producing +z reaction torque. In ftmr's
  // convention (conventions.hpp) rotor i gives s_i c_i T_i about +z, so b = s_R1 * c (signed:
  // negative when the lost rotor spins CW; then r_PE < 0 and the PE orbit runs the other way).
  m.b = spin_sign(R1.spin) * R1.moment_ratio;
  m.Ix = Ip(0, 0);
  m.Iy = Ip(1, 1);
  m.Iz = Ip(2, 2);
  m.kt = a.body.drag_translational;
  m.kr = a.body.drag_yaw;
  if (a.has_rotor_drag()) {
    // Rotor drag linearised at the periodic equilibrium (docs/rotor-drag.md): the hubs of the three
    // healthy rotors, at distance l from the yaw axis, move at r l tangentially and with the body's
    // horizontal velocity v; each gives -c_d omega (v + r e_z x p_h). Rotor speeds at the equal
    // share of the weight, omega_h = sqrt(m g / (3 k_w)) (the PE thrusts differ by a few tens of %,
    // the speeds by their square roots). The roll/pitch parts (rolling moments, tilted v_perp) are
    // not in the paper's model; hover-after-failure solves the full balances.
    double kt_drag = 0, kr_drag = 0;
    for (int i = 0; i < 4; ++i) {
      if (i == failed_rotor) continue;
      const Rotor& r = R[static_cast<size_t>(i)];
      if (!r.has_drag()) continue;
      const double omega = std::sqrt(a.weight() / 3.0 / r.motor_constant);
      kt_drag += r.drag_coefficient * omega;
      kr_drag += r.drag_coefficient * omega * arm * arm;
    }
    m.kt += kt_drag;
    m.kr += kr_drag;
    std::ostringstream s;
    s.precision(4);
    s << "rotor drag linearised at the PE: k_t = " << a.body.drag_translational << " + " << kt_drag
      << " N s/m, k_r = " << a.body.drag_yaw << " + " << kr_drag << " N m s/rad (three healthy rotors at m g / 3 each)";
    out.drag_note = s.str();
  }
  m.Fmax = r0.thrust_coefficient * r0.command_max;
  m.airframe_rotor = idx;
  m.yaw_offset = yaw_offset;
  (void)R4;

  if (!(m.kr > 0)) {
    out.status = S::kCannotHover;
    out.message = "body.drag_yaw: expected > 0 (without yaw drag the spin never settles: no periodic equilibrium)";
  } else if (!(R1.moment_ratio > 0)) {
    out.status = S::kCannotHover;
    out.message = "rotors.moment_ratio: expected > 0 (the three-rotor periodic equilibrium needs a yaw torque)";
  } else if (const PeRange range = pe_phi_range(m); !range) {
    // Feasibility from the exact per-rotor bounds over phi_PE (pe_phi_range): 2 F_max < m g is
    // not enough to refuse (at phi_PE > 0 the opposite rotor carries part of the weight).
    static const char* const kWhich[] = {"", "F1 >= 0", "F2 >= 0", "F3 >= 0"};
    const int c = range.best_limiting_constraint;
    const std::string which = c > 10 ? "F" + std::to_string(c - 10) + " <= F_max" : (c >= 1 && c <= 3 ? kWhich[c] : "?");
    std::ostringstream s;
    s << "no periodic equilibrium keeps 0 <= F_i <= F_max = " << m.Fmax
      << " N at any phi_PE in [0, 90) deg (best saturation margin " << range.best_margin << " N at phi_PE = "
      << rad_to_deg(range.best_phi) << " deg, limited by " << which
      << "; at phi_PE = 0 the two neighbours of the lost rotor need m g / 2 = " << 0.5 * m.m * m.g << " N each)";
    out.status = S::kCannotHover;
    out.message = s.str();
  }
  return out;
}

}  // namespace ftmr
