#include "ftmr/control/healthy_flight.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "ftmr/core/constants.hpp"
#include "ftmr/core/validation.hpp"
#include "ftmr/sim/dynamics.hpp"
#include "ftmr/sim/simulator.hpp"

namespace ftmr {
namespace {

bool bad(std::string* why, const char* key, const char* cond, double got) {
  std::ostringstream s;
  s << key << ": expected " << cond << ", got " << got;
  return InvalidBecause(why, s.str());
}

bool pos(double v) { return std::isfinite(v) && v > 0; }

/// d/dt E(phi, theta) for the Euler rates (phi_dot, theta_dot) (derivative of eq. (2)'s E).
Mat3 euler_rate_matrix_dot(double phi, double theta, double phi_dot, double theta_dot) noexcept {
  const double sf = std::sin(phi), cf = std::cos(phi), ct = std::cos(theta), tt = std::tan(theta);
  const double sec2 = 1.0 / (ct * ct);
  Mat3 d_phi, d_theta;
  d_phi << 0, cf * tt, -sf * tt, 0, -sf, -cf, 0, cf / ct, -sf / ct;
  d_theta << 0, sf * sec2, cf * sec2, 0, 0, 0, 0, sf * tt / ct, cf * tt / ct;
  return d_phi * phi_dot + d_theta * theta_dot;
}

}  // namespace

bool HealthyFlightOptions::IsValid(std::string* why) const {
  if (!pos(duration)) return bad(why, "duration", "finite and > 0 (s)", duration);
  if (!(pos(dt) && dt <= duration)) return bad(why, "dt", "finite, > 0 and <= duration (s)", dt);
  if (!(std::isfinite(goal.x) && std::isfinite(goal.y))) return bad(why, "goal", "finite x, y (m)", goal.x + goal.y);
  if (z_ref && !std::isfinite(*z_ref)) return bad(why, "z_ref", "finite (m; unset = z(0))", *z_ref);
  if (!pos(position_gain)) return bad(why, "position_gain", "finite and > 0 (rad/m)", position_gain);
  if (!(std::isfinite(velocity_gain) && velocity_gain >= 0))
    return bad(why, "velocity_gain", "finite and >= 0 (rad/(m/s))", velocity_gain);
  if (!(pos(tilt_limit) && tilt_limit < kHalfPi))
    return bad(why, "tilt_limit", "in (0, pi/2) (rad)", tilt_limit);
  if (!pos(kp_attitude)) return bad(why, "kp_attitude", "finite and > 0 (1/s^2)", kp_attitude);
  if (!pos(kd_attitude)) return bad(why, "kd_attitude", "finite and > 0 (1/s)", kd_attitude);
  if (!pos(kp_altitude)) return bad(why, "kp_altitude", "finite and > 0 (1/s^2)", kp_altitude);
  if (!pos(kd_altitude)) return bad(why, "kd_altitude", "finite and > 0 (1/s)", kd_altitude);
  return true;
}

const char* to_string(HealthyFlightStatus s) noexcept {
  switch (s) {
    case HealthyFlightStatus::kCompleted: return "completed";
    case HealthyFlightStatus::kCrashed: return "crashed";
    case HealthyFlightStatus::kSimulatorRejected: return "simulator_rejected";
  }
  return "?";
}

HealthyFlightReport fly_healthy(const Airframe& airframe, const State& x0, const HealthyFlightOptions& o) {
  ValidateOrThrow(o, "HealthyFlightOptions");
  if (!x0.allFinite()) throw std::invalid_argument("x0: expected a finite state, got a non-finite entry");
  SimOptions so;
  so.dt = o.dt;
  Simulator sim(airframe, so);  // throws for an invalid airframe
  sim.reset(x0, 0.0);
  const int n = sim.num_rotors();
  // Rows tau_x, tau_y, tau_z, f_z of the effectiveness map and their pseudo-inverse.
  Eigen::MatrixXd W4(4, n);
  W4.topRows<3>() = sim.effectiveness().topRows<3>();
  W4.row(3) = sim.effectiveness().row(5);
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(W4);
  if (cod.rank() < 4)
    throw std::invalid_argument("airframe '" + airframe.name +
                                "': expected the rows tau_x, tau_y, tau_z, f_z of the effectiveness map to have rank 4 "
                                "(healthy flight needs four controlled axes), got rank " + std::to_string(cod.rank()));
  const Eigen::MatrixXd W4_pinv = cod.pseudoInverse();

  const PlantParams& P = sim.plant();
  const double m = P.mass(), g = P.gravity(), kt = P.drag_translational(), kr = P.drag_yaw();
  const Mat3& I = P.inertia();
  const double z_d = o.z_ref.value_or(x0(kZ));
  const double psi_d = x0(kPsi);
  HealthyFlightReport rep;
  const long n_steps = std::lround(o.duration / o.dt);
  RotorVec u(n);
  for (long k = 0;; ++k) {
    const State x = sim.state();
    rep.t_end_s = sim.time();
    if (!(std::abs(x(kPhi)) < kHalfPi && std::abs(x(kTheta)) < kHalfPi && x(kZ) > 0)) {
      rep.status = HealthyFlightStatus::kCrashed;
      break;
    }
    if (k == n_steps) break;
    // Outer loop (file comment).
    const double psi = x(kPsi), s = std::sin(psi), c = std::cos(psi);
    const double ex = o.goal.x - x(kX), ey = o.goal.y - x(kY);
    const double e_f = ex * c + ey * s, v_f = x(kVx) * c + x(kVy) * s;
    const double e_l = ex * s - ey * c, v_l = x(kVx) * s - x(kVy) * c;
    const double theta_d = std::clamp(o.position_gain * e_f - o.velocity_gain * v_f, -o.tilt_limit, o.tilt_limit);
    const double phi_d = std::clamp(o.position_gain * e_l - o.velocity_gain * v_l, -o.tilt_limit, o.tilt_limit);
    rep.max_tilt_command_rad = std::fmax(rep.max_tilt_command_rad, std::fmax(std::abs(phi_d), std::abs(theta_d)));
    // Inner loop.
    const double phi = x(kPhi), theta = x(kTheta);
    const Vec3 w(x(kP), x(kQ), x(kR));
    const Mat3 E = euler_rate_matrix(phi, theta);
    const Vec3 eta_dot = E * w;
    const Vec3 eta_err(phi_d - phi, theta_d - theta, std::remainder(psi_d - psi, 2 * kPi));
    const Vec3 eta_ddot_d = o.kp_attitude * eta_err - o.kd_attitude * eta_dot;
    const Mat3 E_dot = euler_rate_matrix_dot(phi, theta, eta_dot(0), eta_dot(1));
    const Vec3 w_dot_d = E.inverse() * (eta_ddot_d - E_dot * w);
    const Vec3 tau = I * w_dot_d + w.cross(I * w) + Vec3(0, 0, kr * w(2));
    const double nu_z = o.kp_altitude * (z_d - x(kZ)) - o.kd_altitude * x(kVz);
    const double f = (m * (g + nu_z) + kt * x(kVz)) / (std::cos(phi) * std::cos(theta));
    Eigen::Vector4d wrench(tau(0), tau(1), tau(2), f);
    u = W4_pinv * wrench;
    if (!sim.step(u)) {
      rep.status = HealthyFlightStatus::kSimulatorRejected;
      break;
    }
    ++rep.steps;
    if (sim.last_excess() > 0) rep.sat_time_s += o.dt;
  }
  rep.final_state = sim.state();
  std::ostringstream msg;
  msg << to_string(rep.status) << " at t = " << rep.t_end_s << " s";
  rep.message = msg.str();
  return rep;
}

}  // namespace ftmr
