#include "ftmr/analysis/symmetric_hexagon.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ftmr/core/effectiveness.hpp"
#include "ftmr/core/constants.hpp"
#include "ftmr/core/validation.hpp"

namespace ftmr::analysis {
namespace {

bool require_positive(const char* key, double v, std::string* why) {
  if (std::isfinite(v) && v > 0) return true;
  std::ostringstream s;
  s << key << ": expected finite and > 0, got " << v;
  return InvalidBecause(why, s.str());
}


}  // namespace

bool HexagonParams::IsValid(std::string* why) const {
  return require_positive("arm_length", arm_length, why) && require_positive("k_f", k_f, why) &&
         require_positive("k_t", k_t, why);
}

Airframe make_symmetric_hexagon(const HexagonParams& p, double theta) {
  ValidateOrThrow(p, "HexagonParams");
  Airframe a;
  a.name = "symmetric_hexagon";
  a.source = "Giribet et al. Sec. III-A geometry, Table I body";
  a.body.mass = 1.4;
  a.body.inertia = Vec3(0.06, 0.06, 0.12).asDiagonal();
  a.body.gravity = 9.8;  // paper Sec. IV
  for (int i = 0; i < 6; ++i) {
    Rotor r;
    const double al = i * kPi / 3.0;
    r.position_B = Vec3(p.arm_length * std::cos(al), p.arm_length * std::sin(al), 0.0);
    r.spin = (i % 2 == 0) ? Spin::kCW : Spin::kCCW;  // J = diag(+1,-1,...) of eq. (2)
    r.thrust_coefficient = p.k_f;
    r.moment_ratio = p.k_t / p.k_f;
    r.command_min = 0.0;
    r.command_max = 100.0;
    a.rotors.push_back(r);
  }
  return with_uniform_tilt(a, theta);
}

Eigen::Matrix<double, 3, 6> eq2_torque_map(const HexagonParams& p, double theta) {
  const double c = std::cos(theta), s = std::sin(theta), r3 = std::sqrt(3.0);
  const double kt = p.k_t, g = p.arm_length * p.k_f * s / kt;  // l k_f s / k_t
  Eigen::Matrix<double, 3, 6> A;
  A << -c, 0.5 * (c + r3 * g), 0.5 * (c + r3 * g), -c, 0.5 * (c - r3 * g), 0.5 * (c - r3 * g),
      -g, 0.5 * (r3 * c - g), 0.5 * (g - r3 * c), g, 0.5 * (r3 * c + g), 0.5 * (-r3 * c - g),
      s, -s, s, -s, s, -s;
  return kt * A;
}

double eq3_determinant(const HexagonParams& p, double theta) {
  const double s = std::sin(theta), lk = p.arm_length * p.k_f, kt = p.k_t;
  const double br = std::cos(2 * theta) * (kt * kt - lk * lk) + lk * lk + kt * kt;
  return 27.0 / 4.0 * kt * kt * s * s * br * br;
}

double eq5_alpha(const HexagonParams& p, double theta) {
  return p.k_t / (std::sqrt(3.0) * p.arm_length * p.k_f * std::tan(theta));
}

Eigen::Matrix<double, 5, 1> eq45_kernel_vector(const HexagonParams& p, double theta, double w4) {
  const double a = eq5_alpha(p, theta);
  Eigen::Matrix<double, 5, 1> w;
  w(0) = (1 - a) / (a + 1) - w4 * (1 - a) / (2 * a);
  w(1) = 1.0;
  w(2) = 1 - (1 - a) / (2 * a) * w4;
  w(3) = w4;
  w(4) = w4 + (1 - a) / (a + 1);
  return w;
}

double singular_angle(const HexagonParams& p) {
  return std::atan(p.k_t / (std::sqrt(3.0) * p.arm_length * p.k_f));
}

namespace {
double radicand(const HexagonParams& p, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double lk2 = p.arm_length * p.arm_length * p.k_f * p.k_f, kt2 = p.k_t * p.k_t;
  return (s * s * (lk2 + 4 * kt2) + kt2 * c * c) / (lk2 * kt2 * s * s + kt2 * kt2 * c * c);
}
}  // namespace

double remark1_row_norm(const HexagonParams& p, double theta) {
  return std::sqrt(radicand(p, theta)) / (6.0 * std::sin(theta));
}

double lemma3_min_thrust(const HexagonParams& p, double theta, double q_max) {
  return p.k_f * q_max * std::sqrt(radicand(p, theta));
}

Eigen::Matrix<double, 5, 1> lemma4_N(const HexagonParams& p, double theta) {
  const double c = std::cos(theta), s = std::sin(theta), r3 = std::sqrt(3.0);
  const double l = p.arm_length, kf = p.k_f, kt = p.k_t;
  const double D = std::cos(2 * theta) * (kt * kt - l * l * kf * kf) + l * l * kf * kf + kt * kt;
  const double P = s * s * l * l * kf * kf + kt * kt * c * c;
  Eigen::Matrix<double, 5, 1> N;
  N(0) = P * std::pow(s * r3 * l * kf - kt * c, 2) / (3 * kf * D * D);
  N(1) = 1.0 / (4 * kf);
  N(2) = 2 * kt * kt * c * c / (3 * kf * D);
  N(3) = 1.0 / (4 * kf);
  N(4) = P * std::pow(s * r3 * l * kf + kt * c, 2) / (3 * kf * D * D);
  return N / s;
}

}  // namespace ftmr::analysis
