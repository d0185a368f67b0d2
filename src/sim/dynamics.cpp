#include "ftmr/sim/dynamics.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ftmr {
namespace {

void require(bool ok, const char* key, const char* condition, double got) {
  if (ok) return;
  std::ostringstream s;
  s << "PlantParams: body." << key << ": expected " << condition << ", got " << got;
  throw std::invalid_argument(s.str());
}

}  // namespace

PlantParams::PlantParams()
    : mass_(1.0),
      inertia_(Mat3::Identity()),
      inertia_inverse_(Mat3::Identity()),
      gravity_(9.81),
      drag_translational_(0.0),
      drag_yaw_(0.0) {}

PlantParams::PlantParams(const Body& body)
    : mass_(body.mass),
      inertia_(body.inertia),
      gravity_(body.gravity),
      drag_translational_(body.drag_translational),
      drag_yaw_(body.drag_yaw) {
  require(std::isfinite(mass_) && mass_ > 0, "mass", "finite and > 0", mass_);
  require(std::isfinite(gravity_) && gravity_ > 0, "gravity", "finite and > 0", gravity_);
  require(std::isfinite(drag_translational_) && drag_translational_ >= 0, "drag_translational",
          "finite and >= 0", drag_translational_);
  require(std::isfinite(drag_yaw_) && drag_yaw_ >= 0, "drag_yaw", "finite and >= 0", drag_yaw_);
  require(inertia_.allFinite(), "inertia", "finite entries", inertia_.cwiseAbs().maxCoeff());
  const double asym = (inertia_ - inertia_.transpose()).cwiseAbs().maxCoeff();
  require(asym <= 1e-12 * inertia_.norm(), "inertia", "symmetric matrix (max |I - I^T|)", asym);
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Mat3>(inertia_, Eigen::EigenvaluesOnly).eigenvalues()(0);
  require(lambda_min > 0, "inertia", "positive definite (smallest eigenvalue > 0)", lambda_min);
  inertia_inverse_ = inertia_.inverse();
}

namespace {

// Eq. (1) of Nam et al., entry by entry, from precomputed sines/cosines.
Mat3 rotation_from_trig(double cf, double sf, double ct, double st, double cp, double sp) noexcept {
  Mat3 R;
  R << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return R;
}

// Eq. (2) of Nam et al.
Mat3 euler_rate_from_trig(double cf, double sf, double ct, double st) noexcept {
  const double tt = st / ct;
  Mat3 E;
  E << 1.0, sf * tt, cf * tt,  //
      0.0, cf, -sf,            //
      0.0, sf / ct, cf / ct;
  return E;
}

}  // namespace

Mat3 rotation_WB(double phi, double theta, double psi) noexcept {
  return rotation_from_trig(std::cos(phi), std::sin(phi), std::cos(theta), std::sin(theta), std::cos(psi),
                            std::sin(psi));
}

Mat3 euler_rate_matrix(double phi, double theta) noexcept {
  return euler_rate_from_trig(std::cos(phi), std::sin(phi), std::cos(theta), std::sin(theta));
}

State derivative(const PlantParams& plant, const State& x, const Vec6& wrench_B) noexcept {
  const double cf = std::cos(x(kPhi)), sf = std::sin(x(kPhi));
  const double ct = std::cos(x(kTheta)), st = std::sin(x(kTheta));
  const double cp = std::cos(x(kPsi)), sp = std::sin(x(kPsi));
  const Vec3 v = x.segment<3>(kVx);
  const Vec3 w = x.segment<3>(kP);
  const Vec3 tau_B = wrench_B.head<3>();
  const Vec3 f_B = wrench_B.tail<3>();

  State dx;
  dx.segment<3>(kX) = v;
  // m dv/dt = R_WB f_B - m g e_z - k_t v   (eq. (3))
  Vec3 a = (rotation_from_trig(cf, sf, ct, st, cp, sp) * f_B - plant.drag_translational() * v) / plant.mass();
  a.z() -= plant.gravity();
  dx.segment<3>(kVx) = a;
  // Euler kinematics, eq. (2)
  dx.segment<3>(kPhi) = euler_rate_from_trig(cf, sf, ct, st) * w;
  // I dw/dt = tau - w x I w - [0 0 k_r r]
  const Mat3& I = plant.inertia();
  Vec3 rhs = tau_B - w.cross(I * w);
  rhs.z() -= plant.drag_yaw() * w.z();
  dx.segment<3>(kP) = plant.inertia_inverse() * rhs;
  return dx;
}

State derivative(const PlantParams& plant, const State& x, const Vec6& wrench_B, const RotorDragModel& drag,
                 const RotorSpeeds& omega) noexcept {
  if (!drag.any) return derivative(plant, x, wrench_B);
  const Mat3 R = rotation_WB(x(kPhi), x(kTheta), x(kPsi));
  const Vec3 v_B = R.transpose() * x.segment<3>(kVx);
  return derivative(plant, x, wrench_B + rotor_drag_wrench(drag, omega, v_B, x.segment<3>(kP)));
}

State rk4_step(const PlantParams& plant, const State& x, const Vec6& wrench_B, const RotorDragModel& drag,
               const RotorSpeeds& omega, double dt) noexcept {
  if (!drag.any) return rk4_step(plant, x, wrench_B, dt);
  const State k1 = derivative(plant, x, wrench_B, drag, omega);
  const State k2 = derivative(plant, x + (0.5 * dt) * k1, wrench_B, drag, omega);
  const State k3 = derivative(plant, x + (0.5 * dt) * k2, wrench_B, drag, omega);
  const State k4 = derivative(plant, x + dt * k3, wrench_B, drag, omega);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

State rk4_step(const PlantParams& plant, const State& x, const Vec6& wrench_B, double dt) noexcept {
  const State k1 = derivative(plant, x, wrench_B);
  const State k2 = derivative(plant, x + (0.5 * dt) * k1, wrench_B);
  const State k3 = derivative(plant, x + (0.5 * dt) * k2, wrench_B);
  const State k4 = derivative(plant, x + dt * k3, wrench_B);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace ftmr
