#pragma once
// Attitude/altitude reference handed from a planner to a fault-tolerant controller:
// the outputs (phi, theta, z) of the reduced subsystem (9) of Nam et al. with two derivatives.
// Angles rad (ZYX Euler, conventions.hpp), z in m (world, up).

namespace ftmr {

struct AttitudeReference {
  double phi = 0, phi_dot = 0, phi_ddot = 0;        ///< rad, rad/s, rad/s^2
  double theta = 0, theta_dot = 0, theta_ddot = 0;  ///< rad, rad/s, rad/s^2
  double z = 0, z_dot = 0, z_ddot = 0;              ///< m, m/s, m/s^2
};

}  // namespace ftmr
