#include "ftmr/planner/inverse_dynamics.hpp"

#include <cmath>

namespace ftmr {

ReferenceInverse reference_inverse_dynamics(const QuadFaultModel& m, const AttitudeReference& y,
                                            double r) noexcept {
  ReferenceInverse out;
  const double vals[10] = {y.phi, y.phi_dot, y.phi_ddot, y.theta, y.theta_dot,
                           y.theta_ddot, y.z_dot, y.z_ddot, r, m.b};
  for (double v : vals)
    if (!std::isfinite(v)) return out;
  constexpr double kHalfPi = 1.57079632679489661923;
  if (!(std::abs(y.phi) < kHalfPi) || !(std::abs(y.theta) < kHalfPi)) return out;
  const double s = std::sin(y.phi), c = std::cos(y.phi);
  const double t = std::tan(y.theta), C = std::cos(y.theta);
  const double dphi = y.phi_dot, dth = y.theta_dot;
  // Body rates from eq. (2).
  const double q = (dth + r * s) / c;
  const double p = dphi - (q * s + r * c) * t;
  const double uf = (m.m * (y.z_ddot + m.g) + m.kt * y.z_dot) / (c * C);
  const double k = -2.0 * m.b / (m.l * m.Iz);
  const double rd0 = ((m.Ix - m.Iy) * p * q - m.kr * r + m.b * uf) / m.Iz;
  const double E = (q * c - r * s) * dphi * t + (q * s + r * c) * dth / (C * C);
  const double w = q * s + r * c;
  const double den = 1.0 / m.Ix + k * t / c;
  if (!(std::abs(den) > 1e-12 / m.Ix)) {
    out.status = PlanStatus::kInfeasible;
    return out;
  }
  const double up =
      (y.phi_ddot - (m.Iy - m.Iz) * q * r / m.Ix - t * (s * (y.theta_ddot + dphi * w) + rd0) / c - E) /
      den;
  const double rd = rd0 + k * up;
  const double qd = (y.theta_ddot + dphi * w + rd * s) / c;
  const double uq = m.Iy * qd + (m.Ix - m.Iz) * p * r;
  const double F2 = up / m.l;
  out.u = {uf, up, uq};
  out.F = {0.5 * (uf - F2 - uq / m.l), F2, 0.5 * (uf - F2 + uq / m.l)};
  out.p = p;
  out.q = q;
  out.r_dot = rd;
  out.status = PlanStatus::kOk;
  return out;
}

}  // namespace ftmr
