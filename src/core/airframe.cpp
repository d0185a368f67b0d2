#include "ftmr/core/airframe.hpp"

#include <Eigen/SVD>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ftmr/core/effectiveness.hpp"

namespace ftmr {
namespace {

bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}

std::string got(double v, const char* what = "") {
  std::ostringstream s;
  s.precision(17);
  s << ", got " << what << v;
  return s.str();
}

}  // namespace

bool IsValid(const Airframe& a, std::string* why) {
  const Body& b = a.body;
  if (!std::isfinite(b.mass) || b.mass <= 0) return fail(why, "body.mass: must be finite and > 0" + got(b.mass));
  if (!std::isfinite(b.gravity) || b.gravity <= 0) return fail(why, "body.gravity: must be finite and > 0" + got(b.gravity));
  if (!std::isfinite(b.drag_translational) || b.drag_translational < 0)
    return fail(why, "body.drag_translational: must be finite and >= 0" + got(b.drag_translational));
  if (!std::isfinite(b.drag_yaw) || b.drag_yaw < 0) return fail(why, "body.drag_yaw: must be finite and >= 0" + got(b.drag_yaw));
  if (!b.inertia.allFinite()) return fail(why, "body.inertia: must be finite");
  if (!(b.inertia - b.inertia.transpose()).isZero(1e-12 * b.inertia.norm()))
    return fail(why, "body.inertia: must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> es(b.inertia);
  if (!(es.eigenvalues().minCoeff() > 0))
    return fail(why, "body.inertia: must be positive definite" + got(es.eigenvalues().minCoeff(), "smallest eigenvalue "));

  const int n = a.num_rotors();
  if (n < 4) return fail(why, "rotors: at least 4 rotors required, got " + std::to_string(n));
  if (n > kMaxRotors)
    return fail(why, "rotors: at most " + std::to_string(kMaxRotors) + " rotors supported, got " + std::to_string(n));
  for (int i = 0; i < n; ++i) {
    const Rotor& r = a.rotors[static_cast<size_t>(i)];
    const std::string at = "rotors[" + std::to_string(i) + "].";
    if (!r.position_B.allFinite()) return fail(why, at + "position: must be finite");
    if (!r.axis_B.allFinite()) return fail(why, at + "axis: must be finite");
    if (std::abs(r.axis_B.norm() - 1.0) > 1e-9) return fail(why, at + "axis: must be a unit vector" + got(r.axis_B.norm(), "norm "));
    if (!std::isfinite(r.thrust_coefficient) || r.thrust_coefficient <= 0)
      return fail(why, at + "thrust_coefficient: must be finite and > 0" + got(r.thrust_coefficient));
    if (!std::isfinite(r.moment_ratio) || r.moment_ratio < 0)
      return fail(why, at + "moment_ratio: must be finite and >= 0" + got(r.moment_ratio));
    if (!std::isfinite(r.command_min) || !std::isfinite(r.command_max))
      return fail(why, at + "command_min/command_max: must be finite");
    if (!std::isfinite(r.drag_coefficient) || r.drag_coefficient < 0)
      return fail(why, at + "drag_coefficient: must be finite and >= 0" + got(r.drag_coefficient));
    if (!std::isfinite(r.rolling_moment_coefficient) || r.rolling_moment_coefficient < 0)
      return fail(why, at + "rolling_moment_coefficient: must be finite and >= 0" + got(r.rolling_moment_coefficient));
    if (!std::isfinite(r.motor_constant) || r.motor_constant < 0)
      return fail(why, at + "motor_constant: must be finite and >= 0" + got(r.motor_constant));
    if (r.has_drag() && !(r.motor_constant > 0))
      return fail(why, at + "motor_constant: must be > 0 when drag_coefficient or rolling_moment_coefficient is set "
                            "(the rotor speed omega = sqrt(F / motor_constant) scales the drag)" + got(r.motor_constant));
    if (!(r.command_min < r.command_max)) {
      std::ostringstream s;
      s << at << "command_min < command_max required, got " << r.command_min << " >= " << r.command_max;
      return fail(why, s.str());
    }
  }
  return true;
}

Plausibility check_plausibility(const Airframe& a) {
  Plausibility p;
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
  };
  auto range = [&](const std::string& key, double v, double lo, double hi, const char* unit) {
    if (!(v >= lo && v <= hi))
      p.errors.push_back(key + ": " + num(v) + " " + unit + " is outside the plausible range [" + num(lo) + ", " +
                         num(hi) + "] " + unit + " for a multirotor");
  };
  const Body& b = a.body;
  range("body.mass", b.mass, 1e-3, 1e4, "kg");
  range("body.gravity", b.gravity, 0.1, 100.0, "m/s^2");
  range("body.drag_translational", b.drag_translational, 0.0, 1e3, "N s/m");
  range("body.drag_yaw", b.drag_yaw, 0.0, 1e3, "N m s/rad");
  Eigen::SelfAdjointEigenSolver<Mat3> es(b.inertia);
  const Vec3 I = es.eigenvalues();  // ascending
  for (int k = 0; k < 3; ++k) range("body.inertia", I[k], 1e-9, 1e5, "kg m^2 (principal moment)");
  if (I[0] + I[1] < I[2] * (1 - 1e-9))
    p.warnings.push_back("body.inertia: principal moments " + num(I[0]) + ", " + num(I[1]) + ", " + num(I[2]) +
                         " kg m^2 violate I_a + I_b >= I_c (no rigid body has them; kept as given)");
  double up = 0;
  // Thrust-weighted sum of the axes: near zero for an omnidirectional vehicle (axes in both
  // hemispheres by design), whose downward rotors are no sign of an unconverted FRD frame.
  Vec3 axis_sum = Vec3::Zero();
  double thrust_sum = 0;
  for (const Rotor& r : a.rotors) {
    const double f = std::abs(r.thrust_coefficient * r.command_max);
    axis_sum += f * r.axis_B.normalized();
    thrust_sum += f;
  }
  const bool omnidirectional = axis_sum.norm() < 0.1 * thrust_sum;
  for (int i = 0; i < a.num_rotors(); ++i) {
    const Rotor& r = a.rotors[static_cast<size_t>(i)];
    const std::string at = "rotors[" + std::to_string(i) + "].";
    range(at + "position", r.position_B.norm(), 0.0, 100.0, "m (distance from the centre of mass)");
    const double fmax = r.thrust_coefficient * r.command_max;
    range(at + "thrust_coefficient * command_max", fmax, 1e-5, 1e6, "N");
    range(at + "moment_ratio", r.moment_ratio, 0.0, 10.0, "m");
    range(at + "drag_coefficient", r.drag_coefficient, 0.0, 1.0, "N s/m per rad/s");
    range(at + "rolling_moment_coefficient", r.rolling_moment_coefficient, 0.0, 1.0, "N s per rad/s");
    if (r.has_drag()) {
      // omega at the thrust limit: a speed above 1e5 rad/s (or below 1 rad/s) means motor_constant
      // is in other units (e.g. per rpm^2 or per krpm^2).
      const double omega_max = std::sqrt(std::max(std::abs(fmax), std::abs(r.thrust_coefficient * r.command_min)) /
                                         r.motor_constant);
      if (!(omega_max >= 1.0 && omega_max <= 1e5))
        p.errors.push_back(at + "motor_constant: " + num(r.motor_constant) + " N s^2/rad^2 gives a rotor speed of " +
                           num(omega_max) + " rad/s at the thrust limit, outside [1, 1e5] rad/s (F = k_w omega^2, omega in rad/s)");
    }
    if (r.moment_ratio > 1.0)
      p.warnings.push_back(at + "moment_ratio: " + num(r.moment_ratio) + " m is unusually large (propellers: 0.005-0.07 m)");
    if (r.axis_B.z() < 0 && !(r.command_min < 0) && !omnidirectional)
      p.warnings.push_back(at + "axis: points down (z = " + num(r.axis_B.z()) +
                           ") in the z-up body frame; PX4 data are FRD and must be converted");
    // Upward thrust at the better end of the command range (a reversible rotor pointing down
    // lifts at command_min < 0).
    up += std::max({0.0, r.axis_B.z() * fmax, r.axis_B.z() * r.thrust_coefficient * r.command_min});
    for (int j = 0; j < i; ++j)
      if ((a.rotors[static_cast<size_t>(j)].position_B - r.position_B).norm() < 1e-3)
        p.errors.push_back(at + "position: same as rotors[" + std::to_string(j) + "] (within 1 mm): duplicated rotor");
  }
  if (p.errors.empty()) {
    // Conditioning of the hover allocation: the 4 x n map [tau_x; tau_y; tau_z; f_z] per command
    // unit (effectiveness.hpp), as in the airframe report (core/report.hpp).
    const WrenchMap W = effectiveness(a);
    Eigen::MatrixXd H(4, W.cols());
    H << W.topRows<3>(), W.row(5);
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(H).singularValues();
    const int k = static_cast<int>(sv.size()) - 1;
    if (sv.size() < 4 || !(sv[k] > kRankTolerance * sv[0]))
      p.warnings.push_back("rotors: the hover allocation [tau_x; tau_y; tau_z; f_z] has rank < 4 (singular values " +
                           num(sv[0]) + " ... " + num(sv[k]) +
                           "): thrust and the three torques are not independent (e.g. every moment_ratio 0, "
                           "or every rotor on one line)");
    else if (sv[0] / sv[k] > kNearSingularCondition)
      p.warnings.push_back("rotors: the hover allocation [tau_x; tau_y; tau_z; f_z] is near singular: condition number " +
                           num(sv[0] / sv[k]) + " > " + num(kNearSingularCondition) +
                           " (sigma_max / sigma_min); allocation and margins are sensitive to the parameters");
  }
  if (!(up > 0)) p.errors.push_back("rotors: no rotor has an upward thrust component");
  else if (up < a.weight())
    p.warnings.push_back("rotors: total upward thrust " + num(up) + " N is below the weight m g = " + num(a.weight()) +
                         " N: the vehicle cannot hover even with every rotor at full thrust");
  return p;
}

RotorMask all_rotors(int n) { return n >= 32 ? ~RotorMask{0} : (rotor_bit(n) - 1); }

}  // namespace ftmr
