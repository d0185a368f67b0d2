#pragma once
// 12-state rigid-body state, the ordering of eq. (3)/(8) of Nam et al.:
//   x = [x y z | v_x v_y v_z | phi theta psi | p q r]
// position and velocity of the CoM in W (m, m/s, z up), ZYX Euler angles of R_WB (rad),
// body rates w_WB_B (rad/s). See core/conventions.hpp.
#include <Eigen/Core>

namespace ftmr {

using State = Eigen::Matrix<double, 12, 1>;

enum StateIndex : int { kX = 0, kY, kZ, kVx, kVy, kVz, kPhi, kTheta, kPsi, kP, kQ, kR };

}  // namespace ftmr
