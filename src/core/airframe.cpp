#include "ftmr/core/airframe.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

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

bool is_valid(const Airframe& a, std::string* why) {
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
    if (!(r.command_min < r.command_max)) {
      std::ostringstream s;
      s << at << "command_min < command_max required, got " << r.command_min << " >= " << r.command_max;
      return fail(why, s.str());
    }
  }
  return true;
}

RotorMask all_rotors(int n) { return n >= 32 ? ~RotorMask{0} : (rotor_bit(n) - 1); }

}  // namespace ftmr
